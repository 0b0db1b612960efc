#pragma once
// A handful of analytic lobes with spectral amplitudes: what folio-fit fits to a table, and what
// the renderer (--fit) and the viewer evaluate instead of it. Formulas in lobe_math.h.
//   f = kd Diffuse + ks GGX(ax, ay) + kr Retro(ar) + kl Lafortune(C, n)     (per wavelength)
// Diffuse is Lambert (1/pi) or Oren-Nayar(sigma). sample picks a lobe with probability in
// proportion to its mean amplitude and samples wi for wo (cosine; GGX's D cos; GGX mirrored;
// the cos^n lobe around C * wo -- every lobe is symmetric in wi and wo); pdf is the exact
// mixture.
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "folio/bsdf.h"

namespace folio {

enum class Lobe { Diffuse = 0, Specular = 1, Retro = 2, Lafortune = 3 };
inline constexpr int kLobeCount = 4;
constexpr int index(Lobe l) {
    return static_cast<int>(l);
}

/// Which lobes a model has.
class LobeSet {
  public:
    constexpr LobeSet(std::initializer_list<Lobe> lobes) {
        for (Lobe l : lobes)
            m_bits |= 1u << index(l);
    }
    constexpr bool contains(Lobe l) const { return (m_bits >> index(l)) & 1u; }
    constexpr void insert(Lobe l) { m_bits |= 1u << index(l); }

  private:
    unsigned m_bits = 0;
};

struct LobeParams {
    std::vector<double> wavelengths_nm;
    bool oren_nayar = false;  ///< diffuse lobe: Oren-Nayar instead of Lambert
    double sigma = 0;         ///< Oren-Nayar roughness (radians)
    LobeSet lobes{Lobe::Diffuse, Lobe::Specular};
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

class FitModel final : public Bsdf {
  public:
    explicit FitModel(LobeParams params);
    int wavelength_count() const override { return static_cast<int>(m_p.wavelengths_nm.size()); }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override;
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override;

    /// One lobe's value without its amplitude.
    double lobe_shape(Lobe l, const Vec3& wi, const Vec3& wo) const;
    /// Switches a lobe off (or on again) for evaluation and sampling.
    void set_enabled(Lobe l, bool on);
    bool enabled(Lobe l) const { return m_on[index(l)]; }
    const LobeParams& params() const { return m_p; }

  private:
    void update_weights();
    /// Density of wi given wo under lobe l's own sampling.
    double lobe_pdf(Lobe l, const Vec3& wi, const Vec3& wo) const;
    /// The direction lobe l draws for wo, if any.
    std::optional<Vec3> sample_lobe(Lobe l, const Vec3& wo, double u1, double u2) const;
    std::optional<Vec3> lafortune_axis(const Vec3& w) const;
    LobeParams m_p;
    bool m_on[kLobeCount];
    double m_weight[kLobeCount] = {0, 0, 0, 0};  // sampling probabilities
};

}  // namespace folio
