#include "folio/fit/lobe_fit.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "folio/error.h"
#include "folio/lobes/lobe_math.h"

namespace folio::fit {
namespace {

// Shape block: log ax, log ay, log ar, sigma, cx, cy, cz, log n. Amplitude block per
// wavelength: kd, ks, kr, kl.
constexpr int kShape = 8, kAmp = 4;

struct LogResidual {
    Vec3 wi, wo;
    double cos_o, target, weight;
    bool oren_nayar, isotropic;

    template <class T> bool operator()(const T* shape, const T* amp, T* r) const {
        using std::exp;
        using std::log;
        const lobes::V3<T> i{T(wi.x), T(wi.y), T(wi.z)}, o{T(wo.x), T(wo.y), T(wo.z)};
        const T ax = exp(shape[0]);
        const T ay = isotropic ? ax : exp(shape[1]);
        const T ar = exp(shape[2]);
        const T diffuse = oren_nayar ? lobes::oren_nayar_value(shape[3], i, o) : T(kInvPi);
        const T f = amp[0] * diffuse + amp[1] * lobes::ggx_value(ax, ay, i, o) +
                    amp[2] * lobes::retro_value(ar, ar, i, o) +
                    amp[3] * lobes::lafortune_value(shape[4], shape[5], shape[6], exp(shape[7]), i, o);
        r[0] = T(weight) * (log(T(1) + T(cos_o) * f) - T(target));
        return true;
    }
};

struct Solved {
    LobeParams params;
    double cost;
    int iterations;
};

Solved solve(const std::vector<FitSample>& samples, const TableData& d, const std::string& model,
             double alpha0, const FitOptions& o) {
    const size_t W = d.wavelength_count();
    LobeParams p = LobeParams::of_model(model, d.wavelengths_nm);
    double shape[kShape] = {std::log(alpha0), std::log(alpha0), std::log(0.3), 0.3, -0.9, -0.9, 0.9,
                            std::log(10.0)};
    std::vector<std::array<double, kAmp>> amp(W);
    // Start the diffuse amplitude at the albedo of the most normal incidence.
    size_t k0 = 0;
    for (size_t k = 0; k < d.incidences.size(); ++k)
        if (d.incidences[k].theta_deg < d.incidences[k0].theta_deg) k0 = k;
    for (size_t l = 0; l < W; ++l)
        amp[l] = {std::clamp(0.8 * d.incidences[k0].albedo[l], 0.0, 1.0), 0.1,
                  p.lobes.contains(Lobe::Retro) ? 0.03 : 0.0, p.lobes.contains(Lobe::Lafortune) ? 0.03 : 0.0};

    ceres::Problem::Options po;
    ceres::Problem problem(po);
    const double tau = 0.01;
    for (const FitSample& s : samples) {
        const double c = s.wo.z;
        for (size_t l = 0; l < W; ++l) {
            const double sigma_log = c * s.stderr_[l] / (1 + c * s.value[l]);
            const double w = std::sqrt(s.solid_angle_sr / (sigma_log * sigma_log + tau * tau));
            auto* cost = new ceres::AutoDiffCostFunction<LogResidual, 1, kShape, kAmp>(
                new LogResidual{s.wi, s.wo, c, std::log1p(c * s.value[l]), w, p.oren_nayar, d.isotropic});
            problem.AddResidualBlock(cost, o.robust ? new ceres::CauchyLoss(o.robust_scale) : nullptr, shape,
                                     amp[l].data());
        }
    }
    // What the model does not have stays fixed.
    std::vector<int> fixed_shape;
    if (d.isotropic) fixed_shape.push_back(1);
    if (!p.lobes.contains(Lobe::Retro)) fixed_shape.push_back(2);
    if (!p.oren_nayar) fixed_shape.push_back(3);
    if (!p.lobes.contains(Lobe::Lafortune)) fixed_shape.insert(fixed_shape.end(), {4, 5, 6, 7});
    if (!fixed_shape.empty()) problem.SetManifold(shape, new ceres::SubsetManifold(kShape, fixed_shape));
    std::vector<int> fixed_amp;
    if (!p.lobes.contains(Lobe::Retro)) fixed_amp.push_back(2);
    if (!p.lobes.contains(Lobe::Lafortune)) fixed_amp.push_back(3);
    for (size_t l = 0; l < W; ++l) {
        if (!fixed_amp.empty())
            problem.SetManifold(amp[l].data(), new ceres::SubsetManifold(kAmp, fixed_amp));
        for (int a = 0; a < kAmp; ++a) {
            problem.SetParameterLowerBound(amp[l].data(), a, 0.0);
            problem.SetParameterUpperBound(amp[l].data(), a, 1.0);
        }
    }
    for (int i : {0, 1, 2}) {
        problem.SetParameterLowerBound(shape, i, std::log(0.003));
        problem.SetParameterUpperBound(shape, i, std::log(3.0));
    }
    problem.SetParameterLowerBound(shape, 3, 0.0);
    problem.SetParameterUpperBound(shape, 3, 1.5);
    for (int i : {4, 5, 6}) {
        problem.SetParameterLowerBound(shape, i, -1.0);
        problem.SetParameterUpperBound(shape, i, 1.0);
    }
    problem.SetParameterLowerBound(shape, 7, 0.0);
    problem.SetParameterUpperBound(shape, 7, std::log(1000.0));

    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    so.max_num_iterations = o.max_iterations;
    so.num_threads = o.threads;
    so.function_tolerance = 1e-10;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);

    p.alpha_x = std::exp(shape[0]);
    p.alpha_y = d.isotropic ? p.alpha_x : std::exp(shape[1]);
    p.alpha_r = std::exp(shape[2]);
    p.sigma = shape[3];
    p.cx = shape[4];
    p.cy = shape[5];
    p.cz = shape[6];
    p.n = std::exp(shape[7]);
    for (size_t l = 0; l < W; ++l) {
        p.kd[l] = amp[l][0];
        p.ks[l] = amp[l][1];
        p.kr[l] = amp[l][2];
        p.kl[l] = amp[l][3];
    }
    const double cost = std::isfinite(summary.final_cost) ? summary.final_cost : 1e300;
    return {p, cost, static_cast<int>(summary.iterations.size())};
}

}  // namespace

FitResult fit_table(const BrdfTable& table, const FitOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    const TableData& d = table.data();
    const std::vector<FitSample> samples = collect_samples(table);
    if (samples.empty()) throw Error(d.name + ": the table has no facet values above the horizon to fit");
    std::vector<std::string> models;
    if (o.model == "auto")
        models = {"lambert+ggx", "lambert+ggx+retro", "oren-nayar+ggx+retro", "lambert+ggx+retro+lafortune"};
    else {
        LobeParams::of_model(o.model, d.wavelengths_nm);  // the name is valid
        models = {o.model};
    }
    if (o.initial_roughness.empty()) throw Error("folio-fit: at least one initial roughness");
    FitResult result;
    // The best start per model; across models ("auto"), the simplest one within 2 % of the
    // lowest cost (more lobes always fit a little better).
    std::vector<Solved> best_per_model;
    for (const std::string& m : models) {
        Solved best{LobeParams{}, 1e301, 0};
        for (double a0 : o.initial_roughness) {
            Solved s = solve(samples, d, m, a0, o);
            result.starts.push_back({m, a0, s.cost, s.iterations});
            if (s.cost < best.cost) best = std::move(s);
        }
        best_per_model.push_back(std::move(best));
    }
    double lowest = 1e301;
    for (const Solved& s : best_per_model)
        lowest = std::min(lowest, s.cost);
    for (const Solved& s : best_per_model)
        if (s.cost <= 1.02 * lowest) {
            result.params = s.params;
            break;
        }
    const FitModel model(result.params);
    result.errors = evaluate_errors(model, samples);
    for (size_t k = 0; k < d.incidences.size(); ++k)
        result.per_incidence.push_back(evaluate_errors(model, samples, static_cast<int>(k)));
    result.samples = samples.size() * d.wavelength_count();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

}  // namespace folio::fit
