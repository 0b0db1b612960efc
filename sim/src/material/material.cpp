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
        if (m.scattering_per_um) {
            const double mu_s = m.scattering_per_um->at(nm, where + ".scattering_per_um");
            const double g = m.hg_g ? m.hg_g->at(nm, where + ".g") : 0.0;
            if (!(mu_s >= 0) || !std::isfinite(mu_s))
                throw Error(where + ".scattering_per_um: must be finite and >= 0");
            if (!(g > -1 && g < 1))
                throw Error(where + ".g: must lie in (-1, 1) at " + std::to_string(nm) + " nm");
            medium.scattering_per_um.push_back(mu_s);
            medium.hg_g.push_back(g);
            medium.scattering = medium.scattering || mu_s > 0;
        }
    }
    return medium;
}

Material air_material() {
    Material air;
    air.name = "air";
    return air;
}

}  // namespace folio
