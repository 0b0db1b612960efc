#pragma once
// Polarisation of the incident light, relative to its plane of incidence at the sample: one
// type for the model, the transport and the table's header.
#include <string>

namespace folio {

enum class Polarization { S, P, Unpolarized };

/// "s", "p" or "unpolarized"; throws folio::Error naming `where` otherwise.
Polarization parse_polarization(const std::string& text, const std::string& where);
const char* to_string(Polarization p);

}  // namespace folio
