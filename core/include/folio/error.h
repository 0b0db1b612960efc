#pragma once
// Folio's one error type. Messages name the file, the key and what was expected, e.g.
//   models/coated.model.json: sample.components[2] (coating): volume_fraction 0.62 is above ...
// Tools print them as "folio-<tool>: error: <message>" and exit 1.
#include <stdexcept>
#include <string>

namespace folio {

class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace folio
