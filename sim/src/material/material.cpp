#include "folio/material/material.h"

#include <cmath>

#include "folio/conventions.h"
#include "folio/error.h"

namespace folio {

Medium evaluate_material(const Material& m, const std::vector<double>& wavelengths_nm,
                         const std::string& where) {
    Medium medium;
    medium.name = m.name;
    for (double nm : wavelengths_nm) {
        const double n = m.ior.at(nm, where + ".ior");
        const double k = m.k ? m.k->at(nm, where + ".k") : 0.0;
        double alpha = m.absorption_per_um ? m.absorption_per_um->at(nm, where + ".absorption_per_um") : 0.0;
        if (!(n > 0)) throw Error(where + ".ior: must be > 0 at " + std::to_string(nm) + " nm");
        if (k < 0) throw Error(where + ".k: must be >= 0");
        if (alpha < 0) throw Error(where + ".absorption_per_um: must be >= 0");
        // Absorption coefficient of a medium of imaginary index k: alpha = 4 pi k / lambda.
        alpha += 4.0 * kPi * k / (nm * 1e-3);
        medium.eta.emplace_back(n, k);
        medium.absorption_per_um.push_back(alpha);
        medium.absorbing = medium.absorbing || alpha > 0;
    }
    return medium;
}

Material air_material() {
    Material air;
    air.name = "air";
    return air;
}

}  // namespace folio
