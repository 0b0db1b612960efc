// Both sides of a sheet (capture.sides "both"): the back is lit from below, through the floor,
// and told in the frame of the sheet turned over. Validated against the adding equations for an
// unsymmetric pair of walls -- a grey wall over a clear one reflects less from its grey side
// than from its clear side, and transmits the same from both -- within 4 sigma + 1e-3.
#include <gtest/gtest.h>

#include "folio/brdf_table.h"
#include "folio/error.h"
#include "folio/table_check.h"
#include "folio/theory/scallan_borch.h"
#include "folio/theory/stack_of_plates.h"
#include "support/models.h"

namespace folio {
namespace {

constexpr double kIor = 1.56, kThickness = 5, kGreyAbsorption = 0.05;

Json two_walls(double theta_deg) {
    Json j;
    j["name"] = "grey-over-clear";
    j["light"] = {{"wavelengths_nm", {550}}, {"polarization", "unpolarized"}};
    j["incidence"] = {{"theta_deg", {theta_deg}}, {"phi_deg", {0}}};
    j["rays_per_incidence"] = 10000;
    j["seed"] = 3;
    j["materials"] = {{"clear", {{"ior", kIor}, {"absorption_per_um", 0}}},
                      {"grey", {{"ior", kIor}, {"absorption_per_um", kGreyAbsorption}}}};
    j["sample"] = {{"tile_um", {100, 100}},
                   {"backing", "none"},
                   {"components", Json::array({{{"type", "layers"},
                                                {"materials", {"clear", "grey"}},
                                                {"thickness_um", kThickness},
                                                {"gap_um", 5}}})}};
    j["capture"] = {{"sides", "both"}};
    return j;
}

/// The walls' R and T for unpolarised light lit on the grey (front) or the clear (back) side:
/// each polarisation through the adding equations, then their mean.
theory::LayerRT expected(double theta_deg, bool grey_lit) {
    theory::LayerRT sum{0, 0, 0};
    for (Polarization pol : {Polarization::S, Polarization::P}) {
        theory::SheetSpec grey{1, kIor, kThickness, kGreyAbsorption, theta_deg};
        theory::SheetSpec clear{1, kIor, kThickness, 0, theta_deg};
        const theory::LayerRT g = theory::sheet_layer(grey, pol), c = theory::sheet_layer(clear, pol);
        const theory::LayerRT both = grey_lit ? theory::add_layers(g, c) : theory::add_layers(c, g);
        sum.reflectance += 0.5 * both.reflectance;
        sum.transmittance += 0.5 * both.transmittance;
    }
    return sum;
}

TEST(ValidationTwoSided, UnsymmetricWallsFromEachSide) {
    for (double theta : {0.0, 50.0, 80.0}) {
        const Report r = test::run(two_walls(theta), 40000, 5);
        ASSERT_EQ(r.incidences.size(), 1u);
        ASSERT_EQ(r.back_incidences.size(), 1u);
        for (bool front : {true, false}) {
            const IncidenceResult& inc = front ? r.incidences[0] : r.back_incidences[0];
            const theory::LayerRT e = expected(theta, front);
            const char* side = front ? "front (grey)" : "back (clear)";
            EXPECT_TRUE(test::within(inc.reflectance[0].mean, e.reflectance, inc.reflectance[0].stderr_))
                << side << " " << theta << " deg: R " << inc.reflectance[0].mean << " +- "
                << inc.reflectance[0].stderr_ << " vs " << e.reflectance;
            EXPECT_TRUE(
                test::within(inc.transmittance[0].mean, e.transmittance, inc.transmittance[0].stderr_))
                << side << " " << theta << " deg: T " << inc.transmittance[0].mean << " vs "
                << e.transmittance;
        }
        // The claim has teeth: the two sides' reflectances differ by far more than their errors.
        const double rf = r.incidences[0].reflectance[0].mean, rb = r.back_incidences[0].reflectance[0].mean;
        EXPECT_GT(rb - rf,
                  10 * (r.incidences[0].reflectance[0].stderr_ + r.back_incidences[0].reflectance[0].stderr_))
            << theta << " deg";
    }
}

/// Two clear walls under a calcite coating: diffuse, and unsymmetric (coated on one side).
Json coated_walls(std::vector<double> thetas) {
    Json j;
    j["name"] = "coated-walls";
    j["light"] = {{"wavelengths_nm", {550}}, {"polarization", "unpolarized"}};
    j["incidence"] = {{"theta_deg", thetas}, {"phi_deg", {0}}};
    j["rays_per_incidence"] = 10000;
    j["seed"] = 4;
    j["materials"] = {{"cellulose", {{"ior", 1.56}, {"absorption_per_um", 0.002}}},
                      {"calcite", {{"ior", 1.6}}},
                      {"binder", {{"ior", 1.5}}}};
    j["sample"] = {{"tile_um", {30, 30}},
                   {"backing", "none"},
                   {"components", Json::array({{{"type", "layers"},
                                                {"count", 2},
                                                {"material", "cellulose"},
                                                {"thickness_um", 5},
                                                {"gap_um", 5}},
                                               {{"type", "coating"},
                                                {"radius_um", 0.5},
                                                {"volume_fraction", 0.3},
                                                {"thickness_um", 8},
                                                {"pigment", "calcite"},
                                                {"binder", "binder"},
                                                {"binder_fill", 0.6}}})}};
    j["capture"] = {{"sides", "both"}, {"max_depth", 4}};
    return j;
}

TableData capture_table(const Json& model, int64_t rays, uint64_t seed) {
    SimOptions o;
    o.rays = rays;
    o.seed = static_cast<int64_t>(seed);
    o.threads = 2;
    o.capture_table = true;
    Report r = simulate(test::model_from(model), o);
    return std::move(*r.table);
}

// Transmission runs both ways: light from a above leaving towards w below equals light from w
// leaving towards a, which the back's capture sees from the other side of the sheet. The two
// captures are independent simulations (their own rays, domes and frames), so their agreement
// tests the back's incidence, its exits and the frame they are told in. The check has teeth: a
// back whose transmission is 25 % too strong fails it.
TEST(ValidationTwoSided, TransmissionIsReciprocalBetweenTheSides) {
    const TableData data = capture_table(coated_walls({0, 40, 70}), 100000, 21);
    ASSERT_TRUE(data.back);
    const BrdfTable table(data);
    const EnergyCheck energy = check_energy(table);
    EXPECT_TRUE(energy.passed()) << (energy.failures.empty() ? "" : energy.failures[0]);
    EXPECT_LE(energy.largest_reflected_and_transmitted, 1.0);
    EXPECT_GT(energy.largest_reflected_and_transmitted, 0.9);  // a weakly absorbing sheet
    EXPECT_TRUE(check_reciprocity(table).passed());
    EXPECT_TRUE(check_reciprocity(*table.back()).passed());
    const ReciprocityCheck t = check_transmission_reciprocity(table);
    EXPECT_GE(t.pairs, 15u);
    EXPECT_TRUE(t.passed()) << t.beyond_4_sigma << " of " << t.pairs << " beyond 4 sigma, largest "
                            << t.largest_z;
    std::printf("transmission reciprocity: %zu pairs, largest %.2f sigma, pooled %.2f sigma, median relative "
                "deviation %.3f\n",
                t.pairs, t.largest_z, t.pooled_z, t.median_relative_deviation);

    TableData tampered = data;
    TableData back = *data.back;
    for (double& v : back.transmission.value)
        v *= 1.25;
    tampered.back = std::make_shared<const TableData>(std::move(back));
    const ReciprocityCheck bad = check_transmission_reciprocity(BrdfTable(tampered));
    EXPECT_FALSE(bad.passed()) << bad.beyond_4_sigma << " of " << bad.pairs << ", largest " << bad.largest_z
                               << ", pooled " << bad.pooled_z;
    EXPECT_LT(bad.pooled_z, -4);  // the back reads high: front minus back is negative
}

// Stiff sheets: no sheet at all (R = 0, everything passes straight through, from either side),
// a black wall (T = 0: the light that enters is absorbed; R is the bare Fresnel reflection), and
// light from below at 89 deg.
TEST(ValidationTwoSided, StiffSheetsFromBothSides) {
    {
        Json j = two_walls(0);
        j["incidence"]["theta_deg"] = {0, 60, 89};
        j["sample"]["components"] = Json::array();
        const Report r = test::run(j, 4000, 2);
        for (const auto* side : {&r.incidences, &r.back_incidences})
            for (const IncidenceResult& inc : *side) {
                EXPECT_EQ(inc.reflectance[0].mean, 0.0);
                EXPECT_NEAR(inc.transmittance[0].mean, 1.0, 1e-12);
            }
    }
    {
        Json j = two_walls(0);
        j["incidence"]["theta_deg"] = {0, 60, 89};
        j["materials"]["grey"]["absorption_per_um"] = 1e6;
        j["sample"]["components"][0]["materials"] = {"grey"};
        const Report r = test::run(j, 20000, 2);
        for (size_t k = 0; k < 3; ++k)
            for (const auto* side : {&r.incidences, &r.back_incidences}) {
                const IncidenceResult& inc = (*side)[k];
                const double theta = inc.incidence.theta_deg;
                const double fresnel =
                    0.5 *
                    (theory::sheet_layer({1, kIor, kThickness, 1e6, theta}, Polarization::S).reflectance +
                     theory::sheet_layer({1, kIor, kThickness, 1e6, theta}, Polarization::P).reflectance);
                EXPECT_EQ(inc.transmittance[0].mean, 0.0) << theta;
                EXPECT_TRUE(test::within(inc.reflectance[0].mean, fresnel, inc.reflectance[0].stderr_))
                    << theta << ": " << inc.reflectance[0].mean << " vs " << fresnel;
                for (const Estimate* e : {&inc.reflectance[0], &inc.transmittance[0], &inc.absorptance[0]})
                    EXPECT_TRUE(std::isfinite(e->mean) && std::isfinite(e->stderr_));
            }
    }
}

TEST(ValidationTwoSided, BothSidesNeedTheSheetOpenBelow) {
    Json j = two_walls(0);
    j["sample"]["backing"] = "black";
    try {
        test::model_from(j);
        FAIL() << "a backed sheet was accepted for sides both";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("capture.sides"), std::string::npos) << e.what();
    }
    j = two_walls(0);
    j["capture"]["sides"] = "left";
    EXPECT_THROW(test::model_from(j), Error);
    j = two_walls(0);
    j["capture"]["transmission"] = false;
    EXPECT_THROW(test::model_from(j), Error);
}

}  // namespace
}  // namespace folio
