#pragma once
// A quantity that is constant or tabulated against wavelength (nm), linearly interpolated and
// refused outside its table (docs/model-file.md, materials).
#include <string>
#include <vector>

namespace folio {

class SpectralCurve {
  public:
    SpectralCurve() = default;
    explicit SpectralCurve(double constant) : m_values{constant} {}
    /// A table; nm strictly increasing, one value per wavelength. `where` names it in errors.
    SpectralCurve(std::vector<double> nm, std::vector<double> values, const std::string& where);

    bool is_constant() const { return m_nm.empty(); }
    /// Value at wavelength_nm; throws folio::Error naming `where` outside the table's range.
    double at(double wavelength_nm, const std::string& where) const;
    double min_value() const;
    double max_value() const;
    /// The curve times a constant (e.g. a coefficient per mm as per um).
    SpectralCurve scaled(double factor) const;

  private:
    std::vector<double> m_nm, m_values;
};

}  // namespace folio
