// Polarisation through turning planes of incidence: opaque dielectric spheres on the black
// backing, one per periodic tile, against the single-scattering closed form
// (theory/sphere_scattering.h). Every sphere point has its own plane of incidence (the plane of
// wi and wo), turned by chi from the sheet's, so s and p light reflect as cos^2 chi R_s +
// sin^2 chi R_p and its mirror; a tracer that kept the sheet's s/p labels must fail.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "folio/conventions.h"
#include "folio/geometry/scene_builder.h"
#include "folio/geometry/spheres.h"
#include "folio/running_stats.h"
#include "folio/theory/sphere_scattering.h"
#include "folio/transport/path_tracer.h"
#include "support/models.h"

namespace folio {
namespace {

constexpr double kRadius = 5, kTile = 70, kIndex = 2.5;  // 1.6 % of the tile covered
constexpr double kThetaIn = 50;
constexpr int kThetaCells = 3, kPhiCells = 8;
constexpr double kThetaMaxDeg = 72;  // exits above elevation 18 deg: no copy of the sphere in their way

struct Cell {
    double theta0, theta1, phi0, phi1;
};

std::vector<Cell> cells() {
    std::vector<Cell> out;
    for (int i = 0; i < kThetaCells; ++i)
        for (int j = 0; j < kPhiCells; ++j)
            out.push_back({radians(kThetaMaxDeg * i / kThetaCells),
                           radians(kThetaMaxDeg * (i + 1) / kThetaCells), 2 * kPi * j / kPhiCells,
                           2 * kPi * (j + 1) / kPhiCells});
    return out;
}

int cell_of(const Vec3& w) {
    const double theta = std::acos(std::clamp(w.z, -1.0, 1.0));
    if (theta >= radians(kThetaMaxDeg)) return -1;
    double phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += 2 * kPi;
    const int i = static_cast<int>(theta / radians(kThetaMaxDeg) * kThetaCells);
    const int j = std::min(kPhiCells - 1, static_cast<int>(phi / (2 * kPi) * kPhiCells));
    return i * kPhiCells + j;
}

struct Scene {
    ModelSpec model;
    std::unique_ptr<SampleScene> scene;
};

// One sphere touching the black floor in the middle of the tile (and its periodic copies).
Scene sphere_scene() {
    Json j = test::layers_json({});
    j["materials"]["opaque"] = {{"ior", kIndex}, {"absorption_per_um", 1e3}};
    Scene s{test::model_from(j), nullptr};
    SceneBuilder b(s.model.materials, {550}, kTile, kTile, Backing::Black, "sphere-test");
    SphereMedia media;
    media.inside = b.medium("opaque");
    b.add_geometry(sphere_geometry(
        with_periodic_copies({{{kTile / 2, kTile / 2, kRadius}, kRadius}}, kTile, kTile), media));
    s.scene = b.commit(2 * kRadius);
    return s;
}

struct Measured {
    std::vector<Estimate> cells;
    double seconds = 0;
};

Measured trace(const SampleScene& scene, Polarization pol, bool rotate, int64_t rays, uint64_t seed) {
    PathSetup setup;
    setup.wi = direction_deg(kThetaIn, 0);
    setup.s_axis = {0, 1, 0};
    setup.incident_stokes = pol == Polarization::S   ? optics::kSPolarized
                            : pol == Polarization::P ? optics::kPPolarized
                                                     : optics::kUnpolarized;
    setup.mode = PolarizationMode::Stokes;
    setup.rotate_stokes = rotate;
    std::vector<RunningStats> stats(cells().size());
    Rng rng(seed, 77);
    PathOutcome o;
    for (int64_t r = 0; r < rays; ++r) {
        trace_path(scene, setup, r, rng, o);
        if (o.kind != ExitKind::Top) continue;
        const int c = cell_of(o.direction);
        if (c >= 0 && o.weight[0] != 0) stats[static_cast<size_t>(c)].add(o.weight[0]);
    }
    Measured m;
    for (const RunningStats& s : stats)
        m.cells.push_back(estimate(s, rays, rays));
    return m;
}

TEST(ValidationStokes, OpaqueSpheresFollowTheirLocalPlanesOfIncidence) {
    const Scene s = sphere_scene();
    const double spheres_per_um2 = 1 / (kTile * kTile);
    const int64_t rays = 3'000'000;
    for (Polarization pol : {Polarization::S, Polarization::P, Polarization::Unpolarized}) {
        int agree = 0, ablated_beyond = 0;
        double worst = 0, ablated_worst = 0;
        const Measured m = trace(*s.scene, pol, true, rays, 3);
        const Measured ablated = trace(*s.scene, pol, false, rays, 3);
        const std::vector<Cell> cs = cells();
        for (size_t c = 0; c < cs.size(); ++c) {
            const double expected = theory::sphere_layer_reflectance(
                direction_deg(kThetaIn, 0), {0, 1, 0}, kRadius, kIndex, spheres_per_um2, pol, cs[c].theta0,
                cs[c].theta1, cs[c].phi0, cs[c].phi1);
            const Estimate& e = m.cells[c];
            const double z = std::fabs(e.mean - expected) / e.stderr_;
            worst = std::max(worst, z);
            EXPECT_TRUE(test::within(e.mean, expected, e.stderr_, 2e-5))
                << to_string(pol) << " cell " << c << ": " << e.mean << " +- " << e.stderr_ << " vs "
                << expected;
            agree += test::within(e.mean, expected, e.stderr_, 2e-5);
            const Estimate& a = ablated.cells[c];
            const double za = std::fabs(a.mean - expected) / a.stderr_;
            ablated_worst = std::max(ablated_worst, za);
            ablated_beyond += !test::within(a.mean, expected, a.stderr_, 2e-5);
        }
        std::printf(
            "%s: %d of %zu cells within 4 sigma (worst %.1f sigma); ignoring the rotation: %d cells beyond "
            "(worst %.1f sigma)\n",
            to_string(pol), agree, cs.size(), worst, ablated_beyond, ablated_worst);
        // Single scattering from unpolarised light is blind to the rotation; s and p are not: the
        // tracer that ignores it fails the same 4-sigma test, by far.
        if (pol != Polarization::Unpolarized) {
            EXPECT_GE(ablated_beyond, 2) << to_string(pol);
            EXPECT_GT(ablated_worst, 8.0) << to_string(pol);
        }
    }
}

}  // namespace
}  // namespace folio
