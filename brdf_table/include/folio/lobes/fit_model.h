#pragma once
// A handful of analytic lobes with spectral amplitudes: what folio-fit fits to a table, and what
// the renderer (--fit) and the viewer evaluate instead of it. Formulas in lobe_math.h.
//   f = kd Diffuse + ks GGX(ax, ay) + kr Retro(ar) + kl Lafortune(C, n)     (per wavelength)
// Diffuse is Lambert (1/pi) or Oren-Nayar(sigma). sample_f picks a lobe with probability in
// proportion to its mean amplitude and samples it (cosine; GGX's D cos; GGX mirrored; the
// cos^n lobe around C * wi); pdf is the exact mixture.
#include <string>
#include <vector>

#include "folio/bxdf.h"

namespace folio {

enum class Lobe { Diffuse = 0, Specular = 1, Retro = 2, Lafortune = 3 };
inline constexpr int kLobeCount = 4;

struct LobeParams {
    std::vector<double> wavelengths_nm;
    bool oren_nayar = false;  ///< diffuse lobe: Oren-Nayar instead of Lambert
    double sigma = 0;         ///< Oren-Nayar roughness (radians)
    bool has[kLobeCount] = {true, true, false, false};
    std::vector<double> kd, ks, kr, kl;       ///< amplitudes per wavelength
    double alpha_x = 0.2, alpha_y = 0.2;      ///< GGX roughness along MD, CD
    double alpha_r = 0.3;                     ///< retro lobe roughness
    double cx = -1, cy = -1, cz = 1, n = 10;  ///< Lafortune lobe

    /// The lobes a model name stands for: "lambert+ggx", "lambert+ggx+retro",
    /// "oren-nayar+ggx+retro", "lambert+ggx+retro+lafortune". Throws folio::Error otherwise.
    static LobeParams of_model(const std::string& model, const std::vector<double>& wavelengths_nm);
    std::string model_name() const;
    const std::vector<double>& amplitude(Lobe l) const;
    std::vector<double>& amplitude(Lobe l);
};

class FitModel final : public BxDF {
  public:
    explicit FitModel(LobeParams params);
    int wavelength_count() const override { return static_cast<int>(m_p.wavelengths_nm.size()); }
    void f(const Vec3& wi, const Vec3& wo, double* out) const override;
    bool sample_f(const Vec3& wi, double uc, double u1, double u2, BxdfSample& out) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override;

    /// One lobe's value without its amplitude.
    double lobe_shape(Lobe l, const Vec3& wi, const Vec3& wo) const;
    /// Switches a lobe off (or on again) for evaluation and sampling.
    void set_enabled(Lobe l, bool on);
    bool enabled(Lobe l) const { return m_on[static_cast<int>(l)]; }
    const LobeParams& params() const { return m_p; }

  private:
    void update_weights();
    double lobe_pdf(Lobe l, const Vec3& wi, const Vec3& wo) const;
    LobeParams m_p;
    bool m_on[kLobeCount];
    double m_weight[kLobeCount] = {0, 0, 0, 0};  // sampling probabilities
};

}  // namespace folio
