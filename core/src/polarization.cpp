#include "folio/polarization.h"

#include "folio/error.h"

namespace folio {

Polarization parse_polarization(const std::string& text, const std::string& where) {
    if (text == "s") return Polarization::S;
    if (text == "p") return Polarization::P;
    if (text == "unpolarized") return Polarization::Unpolarized;
    throw Error(where + ": polarization '" + text + "' is not one of \"s\", \"p\", \"unpolarized\"");
}

const char* to_string(Polarization p) {
    switch (p) {
    case Polarization::S:
        return "s";
    case Polarization::P:
        return "p";
    default:
        return "unpolarized";
    }
}

}  // namespace folio
