#pragma once
// A spectral quantity of a model file: a number, or a table {"nm": [...], "<value_key>": [...]}
// (docs/model-file.md, materials), its values checked against the range the key allows.
#include <string>

#include "folio/material/spectral_curve.h"
#include "folio/model/json_reader.h"

namespace folio {

enum class SpectrumValues { Positive, NonNegative, Any };

/// Reads reader's key as a SpectralCurve; an error names the key and what it allows.
SpectralCurve parse_spectrum(JsonReader& reader, const std::string& key, const std::string& value_key,
                             SpectrumValues allowed);

}  // namespace folio
