// folio_table_accuracy: how faithful a table is between its samples, measured against closed
// forms at the query itself (never against the table's own neighbours):
//  1. a clear slab (n 1.5) on the white backing (theory/clear_slab.h), captured at theta_i
//     0/30/60/80 deg: the diffuse BRDF at sampled and interpolated incidences, exits 0-85 deg in
//     the plane of incidence (both sides) and across it, against the closed form at the query;
//  2. the largest step of an in-plane slice at 0.5 deg beyond the closed form's own change;
//  3. the RMS relative error at random direction pairs below 80 deg of a quick capture;
//  4. a Lambert + GGX capture against the analytic BRDF at 10^4 random pairs below 80 deg, for
//     3, 5, 7 and 10 sampled incidences and two ray counts.
// The mirror spike's facet is left out of 1-3 (the closed form there is a delta). Each capture is
// looked up the four ways a table can reconstruct (TableLookup): the stored leaf averages
// ("facets"), continuous over them ("continuous"), noise-aware smoothed and continuous
// ("smooth", the default), and that blended with the reciprocal pair ("reciprocal") -- before
// and after, from the same rays -- and the default and reciprocal lookups baked onto the grid a
// renderer looks up (baked_table.h; "smooth-baked", "reciprocal-baked").
//   folio_table_accuracy [--quick] [--outliers] [--slab-only] [--lambert-ggx-csv FILE]
//     (--quick: 10x fewer rays, for the smoke test; --outliers: 1. lists each value beyond
//     4 sigma + 3 %; --slab-only: 1.-3. alone; the CSV holds 4.'s rows, one per lookup:
//     incidences,rays,lookup,rms_rel,capture_seconds -- assets/experiments/table-accuracy plots it)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "folio/baked_table.h"
#include "folio/brdf_table.h"
#include "folio/conventions.h"
#include "folio/model/model_spec.h"
#include "folio/rng.h"
#include "folio/run/simulate.h"
#include "folio/theory/clear_slab.h"
#include "support/analytic_table.h"
#include "support/slab_slice.h"

namespace folio {
namespace {

const theory::ClearSlabOnWhite kSlab(1.5);
bool g_list_outliers = false;  // --outliers: section 1 lists each value beyond 4 sigma + 3 %

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const TableLookup kLookups[] = {TableLookup::Facets, TableLookup::Continuous, TableLookup::Smooth,
                                TableLookup::Reciprocal};

const char* name_of(TableLookup l) {
    return l == TableLookup::Facets       ? "facets"
           : l == TableLookup::Continuous ? "continuous"
           : l == TableLookup::Smooth     ? "smooth"
                                          : "reciprocal";
}

TableData slab_capture(int64_t rays) {
    ModelSpec m = load_model(std::string(FOLIO_SOURCE_DIR) + "/assets/models/slab-on-white.model.json");
    m.theta_deg = {0, 30, 60, 80};
    SimOptions o;
    o.rays = rays;
    o.capture_table = true;
    const auto t0 = std::chrono::steady_clock::now();
    const Report r = simulate(m, o);
    std::printf("slab capture: 4 incidences x %lld rays, %.1f s\n", static_cast<long long>(rays),
                seconds_since(t0));
    return *r.table;
}

double closed_form(const Vec3& wi, const Vec3& wo) {
    return kSlab.diffuse_brdf(theta_of(wi), theta_of(wo), Polarization::Unpolarized);
}

using test::in_mirror_facet;

/// The lookup measured: the table's own, or (baked not null) its bake for renderers.
struct Lookup {
    const BrdfTable& t;
    const BakedTable* baked = nullptr;
    double f(const Vec3& wi, const Vec3& wo) const { return baked ? baked->f(wi, wo)[0] : t.f(wi, wo)[0]; }
    std::string name() const { return std::string(name_of(t.lookup())) + (baked ? ", baked" : ""); }
};

void slab_at_incidences(const Lookup& L) {
    const BrdfTable& t = L.t;
    std::printf("\n1. slab diffuse against the closed form at the query (exits 0-85 deg, 5 deg steps), %s\n",
                L.name().c_str());
    std::printf("   theta_i   kind          points  RMS rel   max rel   outside 4sigma+3%%\n");
    for (double theta_i : {0.0, 30.0, 60.0, 80.0, 15.0, 45.0, 70.0}) {
        const bool sampled = theta_i == 0 || theta_i == 30 || theta_i == 60 || theta_i == 80;
        const auto list = [&](const Vec3& wo, double f, double sigma, double truth) {
            if (g_list_outliers)
                std::printf(
                    "     outside: theta_i %.0f exit (%.0f, %.0f): %.5f, closed form %.5f (%+.1f %%), "
                    "sigma %.2f %%\n",
                    theta_i, degrees(theta_of(wo)), degrees(phi_of(wo)), f, truth, 100 * (f - truth) / truth,
                    100 * sigma / truth);
        };
        const test::ClosedFormErrors e = test::exit_grid(t, theta_i, kSlab, L.baked, list);
        std::printf("   %5.1f     %-12s  %4d    %6.2f %%  %6.2f %%  %2d      worst at exit (%.0f, %.0f)\n",
                    theta_i, sampled ? "sampled" : "interpolated", e.n, 100 * e.rms(), 100 * e.max_rel,
                    e.outside, degrees(theta_of(e.worst)), degrees(phi_of(e.worst)));
    }
}

void slab_slice_steps(const Lookup& L) {
    std::printf("\n2. in-plane slice at theta_i 45 deg, 0.5 deg steps, %s: largest step beyond the closed "
                "form's\n",
                L.name().c_str());
    const test::SliceStep s = test::largest_slice_step(L.t, 45, kSlab, L.baked);
    std::printf("   %.1f %% (between exits %.1f and %.1f deg)", 100 * s.step, s.at_deg, s.at_deg + 0.5);
    // A continuous slice's steps shrink with the spacing, a jump's do not.
    const test::SliceStep fine = test::largest_slice_step(L.t, 45, kSlab, L.baked, 0.05);
    std::printf("; at 0.05 deg spacing %.2f %% (at %.2f deg)\n", 100 * fine.step, fine.at_deg);
}

void slab_random_pairs(const Lookup& L, int64_t rays) {
    const BrdfTable& t = L.t;
    Rng rng(5, 1);
    test::ClosedFormErrors e;
    for (int i = 0; i < 10000; ++i) {
        const Vec3 wi = direction_deg(80 * rng.uniform(), 360 * rng.uniform());
        const double cos_o = std::cos(radians(80.0)) + (1 - std::cos(radians(80.0))) * rng.uniform();
        const Vec3 wo = spherical_direction(std::acos(cos_o), 2 * kPi * rng.uniform());
        if (in_mirror_facet(t, wi, wo)) continue;
        e.add(L.f(wi, wo), t.f_stderr(wi, wo)[0], closed_form(wi, wo));
    }
    std::printf(
        "\n3. slab at %lld rays per incidence, %d random pairs below 80 deg, %s: RMS rel %.2f %%, max "
        "%.1f %%, outside 4sigma+3%% %d\n",
        static_cast<long long>(rays), e.n, L.name().c_str(), 100 * e.rms(), 100 * e.max_rel, e.outside);
}

void lambert_ggx(bool quick, std::FILE* csv) {
    std::printf("\n4. Lambert + GGX capture against the analytic BRDF, 10^4 random pairs below 80 deg\n");
    std::printf("   incidences  rays/incidence  RMS rel: facets  continuous  smooth  reciprocal  smooth "
                "baked  reciprocal baked  capture s\n");
    const test::AnalyticBrdf brdf;
    for (int count : {3, 5, 7, 10}) {
        std::vector<double> thetas;
        for (int k = 0; k < count; ++k)
            thetas.push_back(80.0 * k / (count - 1));
        for (int64_t rays : {int64_t(30000), int64_t(100000), int64_t(300000), int64_t(1000000)}) {
            const int64_t r = quick ? rays / 10 : rays;
            const auto t0 = std::chrono::steady_clock::now();
            const TableData data = test::capture_analytic(brdf, thetas, {0}, r, 11);
            const double secs = seconds_since(t0);
            std::printf("   %2d           %7lld        ", count, static_cast<long long>(r));
            for (int column = 0; column < 6; ++column) {
                // The four lookups, then the default and the reciprocal one baked (baked_table.h).
                const TableLookup lookup = column < 4 ? kLookups[column] : kLookups[column - 2];
                const auto t = std::make_shared<const BrdfTable>(data, "lambert-ggx", lookup);
                std::unique_ptr<BakedTable> baked;
                if (column >= 4) baked = std::make_unique<BakedTable>(t);
                const Lookup L{*t, baked.get()};
                Rng rng(9, 2);
                double sum = 0;
                int n = 0;
                for (int i = 0; i < 10000; ++i) {
                    const double ci = std::cos(radians(80.0)) + (1 - std::cos(radians(80.0))) * rng.uniform();
                    const double co = std::cos(radians(80.0)) + (1 - std::cos(radians(80.0))) * rng.uniform();
                    const Vec3 wi = spherical_direction(std::acos(ci), 2 * kPi * rng.uniform());
                    const Vec3 wo = spherical_direction(std::acos(co), 2 * kPi * rng.uniform());
                    const double truth = brdf.f(wi, wo);
                    const double rel = (L.f(wi, wo) - truth) / truth;
                    sum += rel * rel;
                    ++n;
                }
                std::printf("  %6.2f %%  ", 100 * std::sqrt(sum / n));
                if (csv)
                    std::fprintf(csv, "%d,%lld,%s%s,%.6f,%.4f\n", count, static_cast<long long>(r),
                                 name_of(lookup), baked ? "-baked" : "", std::sqrt(sum / n), secs);
            }
            std::printf("  %.2f\n", secs);
        }
    }
}

}  // namespace
}  // namespace folio

int main(int argc, char** argv) {
    bool quick = false, slab_only = false;
    std::FILE* csv = nullptr;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--quick") == 0) {
            quick = true;
        } else if (std::strcmp(argv[i], "--outliers") == 0) {
            folio::g_list_outliers = true;
        } else if (std::strcmp(argv[i], "--slab-only") == 0) {
            slab_only = true;
        } else if (std::strcmp(argv[i], "--lambert-ggx-csv") == 0 && i + 1 < argc) {
            csv = std::fopen(argv[++i], "w");
            if (!csv) {
                std::fprintf(stderr, "folio_table_accuracy: cannot write %s\n", argv[i]);
                return 1;
            }
            std::fprintf(csv, "incidences,rays,lookup,rms_rel,capture_seconds\n");
        } else {
            std::fprintf(stderr, "usage: folio_table_accuracy [--quick] [--outliers] [--slab-only] "
                                 "[--lambert-ggx-csv FILE]\n");
            return 2;
        }
    }
    const int64_t rays = quick ? 100000 : 1000000, quick_rays = quick ? 3000 : 30000;
    const folio::TableData slab = folio::slab_capture(rays), quick_slab = folio::slab_capture(quick_rays);
    for (folio::TableLookup lookup : folio::kLookups) {
        const folio::BrdfTable t(slab, "slab", lookup);
        folio::slab_at_incidences({t});
        folio::slab_slice_steps({t});
        folio::slab_random_pairs({folio::BrdfTable(quick_slab, "slab", lookup)}, quick_rays);
    }
    // What a renderer looks up: the default and the reciprocal lookup baked (baked_table.h).
    for (folio::TableLookup lookup : {folio::TableLookup::Smooth, folio::TableLookup::Reciprocal}) {
        const auto t = std::make_shared<const folio::BrdfTable>(slab, "slab", lookup);
        const auto q = std::make_shared<const folio::BrdfTable>(quick_slab, "slab", lookup);
        const folio::BakedTable bt(t), bq(q);
        std::printf("\nbaked: %.1f MB, %.2f s, %.2f %% of the cells answered by the table\n",
                    static_cast<double>(bt.bytes()) / 1e6, bt.bake_seconds(), 100 * bt.table_share());
        folio::slab_at_incidences({*t, &bt});
        folio::slab_slice_steps({*t, &bt});
        folio::slab_random_pairs({*q, &bq}, quick_rays);
    }
    if (!slab_only) folio::lambert_ggx(quick, csv);
    if (csv) std::fclose(csv);
    return 0;
}
