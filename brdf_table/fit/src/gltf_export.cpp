#include "folio/fit/gltf_export.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "folio/error.h"

namespace folio::fit {
namespace {

// Shape block: roughness, specularFactor, ior. Amplitude block per channel: base colour.
constexpr int kShape = 3;

struct GltfResidual {
    Vec3 wi, wo;
    double cos_o, target, weight;

    template <class T> bool operator()(const T* shape, const T* base, T* r) const {
        using std::log;
        const lobes::V3<T> i{T(wi.x), T(wi.y), T(wi.z)}, o{T(wo.x), T(wo.y), T(wo.z)};
        const T rough = shape[0], specular = shape[1], ior = shape[2];
        const T q = (ior - T(1)) / (ior + T(1));
        const T f = lobes::gltf_dielectric_value(base[0], q * q * specular, specular, rough * rough, i, o);
        r[0] = T(weight) * (log(T(1) + T(cos_o) * f) - T(target));
        return true;
    }
};

/// A spectral Bsdf seen in linear sRGB (negative channels at 0, as the table's values are).
class LinearSrgbView final : public Bsdf {
  public:
    LinearSrgbView(const Bsdf& b, const std::vector<double>& wavelengths_nm)
        : m_b(b), m_w(spectral_weights(wavelengths_nm)) {}
    int wavelength_count() const override { return 3; }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override {
        const Spectrum s = m_b.f(wi, wo);
        const Rgb3 c = spectrum_to_linear_srgb(m_w, s.data());
        Spectrum out(3);
        for (int k = 0; k < 3; ++k)
            out[k] = std::max(0.0, c[static_cast<size_t>(k)]);
        return out;
    }
    double pdf(const Vec3& wi, const Vec3& wo) const override { return m_b.pdf(wi, wo); }
    std::optional<BsdfSample> sample(const Vec3&, double, double, double) const override {
        return std::nullopt;
    }

  private:
    const Bsdf& m_b;
    SpectralWeights m_w;
};

}  // namespace

GltfFit fit_gltf_material(const BrdfTable& table, const Bsdf& lobes, const std::string& name, int threads) {
    const auto t0 = std::chrono::steady_clock::now();
    const TableData& d = table.data();
    const std::vector<FitSample> samples = to_linear_srgb(collect_samples(table), d.wavelengths_nm);
    if (samples.empty()) throw Error(d.name + ": the table has no facet values above the horizon to fit");
    // Start the base colour at the albedo of the most normal incidence.
    size_t k0 = 0;
    for (size_t k = 0; k < d.incidences.size(); ++k)
        if (d.incidences[k].theta_deg < d.incidences[k0].theta_deg) k0 = k;
    const Rgb3 albedo =
        spectrum_to_linear_srgb(spectral_weights(d.wavelengths_nm), d.incidences[k0].albedo.data());
    GltfFit best;
    double best_cost = 1e300;
    for (double rough0 : {0.3, 0.6, 0.9}) {
        double shape[kShape] = {rough0, 0.5, 1.5};
        std::array<double, 3> base{};
        for (size_t c = 0; c < 3; ++c)
            base[c] = std::clamp(albedo[c], 0.02, 0.98);
        ceres::Problem problem;
        const double tau = 0.01;
        for (const FitSample& s : samples) {
            const double cos_o = s.wo.z;
            for (size_t c = 0; c < 3; ++c) {
                const double sigma_log = cos_o * s.stderr_[c] / (1 + cos_o * s.value[c]);
                const double w = std::sqrt(s.solid_angle_sr / (sigma_log * sigma_log + tau * tau));
                problem.AddResidualBlock(
                    new ceres::AutoDiffCostFunction<GltfResidual, 1, kShape, 1>(
                        new GltfResidual{s.wi, s.wo, cos_o, std::log1p(cos_o * s.value[c]), w}),
                    nullptr, shape, &base[c]);
            }
        }
        const double lo[kShape] = {0.02, 0.0, 1.0}, hi[kShape] = {1.0, 1.0, 5.0};
        for (int k = 0; k < kShape; ++k) {
            problem.SetParameterLowerBound(shape, k, lo[k]);
            problem.SetParameterUpperBound(shape, k, hi[k]);
        }
        for (size_t c = 0; c < 3; ++c) {
            problem.SetParameterLowerBound(&base[c], 0, 0.0);
            problem.SetParameterUpperBound(&base[c], 0, 1.0);
        }
        ceres::Solver::Options so;
        so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
        so.max_num_iterations = 200;
        so.num_threads = threads;
        so.function_tolerance = 1e-10;
        so.logging_type = ceres::SILENT;
        ceres::Solver::Summary summary;
        ceres::Solve(so, &problem, &summary);
        if (!(summary.final_cost < best_cost)) continue;
        best_cost = summary.final_cost;
        best.material.name = name;
        best.material.base_color = {base[0], base[1], base[2]};
        best.material.roughness = shape[0];
        best.material.specular = shape[1];
        best.material.ior = shape[2];
    }
    best.errors = evaluate_errors(gltf_bsdf(best.material), samples);
    best.lobe_errors = evaluate_errors(LinearSrgbView(lobes, d.wavelengths_nm), samples);
    best.samples = samples.size() * 3;
    best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return best;
}

}  // namespace folio::fit
