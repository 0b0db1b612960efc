#pragma once
// The fit file (docs/reports.md): {"model", "params", "error", "seconds", ...}. Read
// by the renderer (--fit) and the viewer; written by folio-fit.
#include <string>

#include <nlohmann/json.hpp>

#include "folio/lobes/fit_model.h"

namespace folio::fit {

nlohmann::json params_to_json(const LobeParams& p);
/// Throws folio::Error naming the file and key on anything missing or malformed.
LobeParams params_from_json(const nlohmann::json& j, const std::string& where);
/// A fit file's whole document (model, params and the fit's errors); throws folio::Error when
/// the file is missing or not JSON.
nlohmann::json read_fit_json(const std::string& path);
/// Reads a fit file's model and parameters.
LobeParams read_fit(const std::string& path);

}  // namespace folio::fit
