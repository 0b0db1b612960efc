#include "folio/material/spectral_curve.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "folio/error.h"

namespace folio {

SpectralCurve::SpectralCurve(std::vector<double> nm, std::vector<double> values, const std::string& where)
    : m_nm(std::move(nm)), m_values(std::move(values)) {
    if (m_nm.empty() || m_nm.size() != m_values.size())
        throw Error(where + ": a spectral table needs as many values as wavelengths, and at least one");
    for (size_t i = 0; i < m_nm.size(); ++i) {
        if (!std::isfinite(m_nm[i]) || !std::isfinite(m_values[i]))
            throw Error(where + ": spectral table entries must be finite numbers");
        if (i > 0 && !(m_nm[i] > m_nm[i - 1]))
            throw Error(where + ": wavelengths (nm) must be strictly increasing");
    }
}

double SpectralCurve::at(double wavelength_nm, const std::string& where) const {
    if (m_nm.empty()) return m_values.empty() ? 0.0 : m_values[0];
    if (wavelength_nm < m_nm.front() || wavelength_nm > m_nm.back()) {
        std::ostringstream os;
        os << where << ": wavelength " << wavelength_nm << " nm is outside the table's range ["
           << m_nm.front() << ", " << m_nm.back() << "] nm";
        throw Error(os.str());
    }
    const auto it = std::lower_bound(m_nm.begin(), m_nm.end(), wavelength_nm);
    const size_t hi = static_cast<size_t>(it - m_nm.begin());
    if (m_nm[hi] == wavelength_nm) return m_values[hi];
    const size_t lo = hi - 1;
    const double u = (wavelength_nm - m_nm[lo]) / (m_nm[hi] - m_nm[lo]);
    return m_values[lo] + u * (m_values[hi] - m_values[lo]);
}

double SpectralCurve::min_value() const {
    return m_values.empty() ? 0.0 : *std::min_element(m_values.begin(), m_values.end());
}

double SpectralCurve::max_value() const {
    return m_values.empty() ? 0.0 : *std::max_element(m_values.begin(), m_values.end());
}

SpectralCurve SpectralCurve::scaled(double factor) const {
    SpectralCurve out = *this;
    for (double& v : out.m_values)
        v *= factor;
    return out;
}

}  // namespace folio
