// glTF's metallic-roughness BRDF (lobes/gltf_pbr.h) against the specification's formulas written
// out here in the spec's own form (Appendix B: the visibility V_GGX, not Smith's Lambda), its
// limits (specular 0: Lambert; metallic 1: a conductor), reciprocity, energy and sampling.
#include "folio/lobes/gltf_pbr.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "support/bsdf_checks.h"

namespace folio {
namespace {

GltfPbrBsdf material(double base, double f0, double f90, double metallic, double roughness) {
    GltfPbrBsdf::Params p;
    p.base = Spectrum(1, base);
    p.dielectric_f0 = Spectrum(1, f0);
    p.dielectric_f90 = f90;
    p.metallic = metallic;
    p.alpha = roughness * roughness;
    p.specular_probability = 0.5;
    return GltfPbrBsdf(p);
}

/// glTF 2.0 Appendix B, for one channel: D_GGX, V_GGX (height-correlated), Schlick with F90.
double spec_formula(double base, double f0d, double f90d, double metallic, double alpha, const Vec3& l,
                    const Vec3& v) {
    const Vec3 h = normalize(l + v);
    const double nh = h.z, nl = l.z, nv = v.z, vh = dot(v, h), a2 = alpha * alpha;
    const double d = a2 / (kPi * std::pow(nh * nh * (a2 - 1) + 1, 2));
    const double vis =
        0.5 / (nl * std::sqrt(nv * nv * (1 - a2) + a2) + nv * std::sqrt(nl * nl * (1 - a2) + a2));
    const double w = std::pow(1 - vh, 5);
    const double Fd = f0d + (f90d - f0d) * w;
    const double dielectric = (1 - Fd) * base / kPi + Fd * d * vis;
    const double Fm = base + (1 - base) * w;
    const double metal = Fm * d * vis;
    return (1 - metallic) * dielectric + metallic * metal;
}

TEST(GltfPbr, MatchesTheSpecificationsFormulas) {
    const Vec3 dirs[] = {direction_deg(30, 0), direction_deg(45, 180), direction_deg(70, 40),
                         direction_deg(5, 300), direction_deg(85, 170)};
    for (double rough : {0.1, 0.5, 1.0})
        for (double metallic : {0.0, 0.3, 1.0})
            for (const Vec3& l : dirs)
                for (const Vec3& v : dirs) {
                    const GltfPbrBsdf b = material(0.6, 0.04, 0.8, metallic, rough);
                    const double want = spec_formula(0.6, 0.04, 0.8, metallic, rough * rough, l, v);
                    EXPECT_NEAR(b.f(l, v)[0], want, 1e-10 * want + 1e-14) << rough << " " << metallic;
                }
}

TEST(GltfPbr, SpecularZeroIsLambertAndTheDirectionsSwapFreely) {
    const GltfPbrBsdf lambert = material(0.7, 0.0, 0.0, 0.0, 0.5);
    const GltfPbrBsdf b = material(0.7, 0.04, 1.0, 0.2, 0.4);
    const Vec3 a = direction_deg(20, 10), c = direction_deg(65, 200);
    EXPECT_NEAR(lambert.f(a, c)[0], 0.7 / kPi, 1e-15);
    EXPECT_NEAR(b.f(a, c)[0], b.f(c, a)[0], 1e-14);
    EXPECT_EQ(b.f(a, Vec3{0.6, 0, -0.8})[0], 0.0);
    EXPECT_EQ(b.pdf(a, Vec3{0.6, 0, -0.8}), 0.0);
}

// The sampler draws its own density, and its albedo estimate agrees with a quadrature of f cos.
// The specification's BRDF is not energy-conserving towards grazing: the diffuse is weighted by
// 1 - F at the specular half vector, which stays small for most light directions while the
// specular lobe already takes F at grazing, so a smooth white dielectric returns more than it
// receives at 80 deg (1.3 at roughness 0.2); below 45 deg it stays within 1.
TEST(GltfPbr, SamplingDrawsItsDensityAndTheAlbedoIsTheSpecs) {
    for (double rough : {0.2, 0.5, 1.0}) {
        const GltfPbrBsdf b = material(1.0, 0.04, 1.0, 0.0, rough);
        for (double theta : {0.0, 45.0, 80.0}) {
            const Vec3 wo = direction_deg(theta, 30);
            const test::SampledAlbedo a = test::sampled_albedo(b, wo, 100000, 3, 1);
            const double quad = test::quadrature_albedo(b, wo, 1000, 2000);  // the lobe at 0.2 is 2 deg wide
            std::printf("roughness %.1f, theta %2.0f: albedo sampled %.4f +- %.4f, quadrature %.4f\n", rough,
                        theta, a.mean, a.stderr_, quad);
            EXPECT_NEAR(a.mean, quad, 4 * a.stderr_ + 2e-3 * quad) << rough << " " << theta;
            if (theta <= 45) EXPECT_LT(a.mean, 1 + 4 * a.stderr_) << rough << " " << theta;
            if (rough >= 0.5) {  // a sharper lobe than the chi-square cells resolve at the pole
                const test::Chi2Result r = test::bsdf_sampling_chi2(b, wo, 100000, 4);
                EXPECT_GT(r.p_value, test::sidak(0.01, 6)) << rough << " " << theta;
            }
        }
    }
}

TEST(GltfPbr, IorGivesTheCoreSpecsF0) {
    EXPECT_NEAR(gltf_f0_of_ior(1.5), 0.04, 1e-15);
    EXPECT_EQ(gltf_f0_of_ior(1.0), 0.0);
    EXPECT_EQ(gltf_f0_of_ior(0.0), 1.0);  // KHR_materials_ior's 0: a mirror
}

}  // namespace
}  // namespace folio
