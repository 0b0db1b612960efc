#include "folio/material/spectral_curve.h"

#include <gtest/gtest.h>

#include "folio/error.h"
#include "folio/material/material.h"

namespace folio {
namespace {

TEST(SpectralCurve, ConstantAndInterpolated) {
    EXPECT_EQ(SpectralCurve(1.5).at(123, "x"), 1.5);
    const SpectralCurve s({400, 700}, {1.384, 1.376}, "mgf2.ior");
    EXPECT_NEAR(s.at(550, "mgf2.ior"), 1.380, 1e-15);
    EXPECT_EQ(s.at(400, "mgf2.ior"), 1.384);
    EXPECT_EQ(s.at(700, "mgf2.ior"), 1.376);
}

TEST(SpectralCurve, RefusesWavelengthsOutsideItsTable) {
    const SpectralCurve s({400, 700}, {1.384, 1.376}, "m.json: materials.mgf2.ior");
    try {
        s.at(800, "m.json: materials.mgf2.ior");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("800 nm is outside the table's range [400, 700]"),
                  std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("materials.mgf2.ior"), std::string::npos);
    }
    EXPECT_THROW(SpectralCurve({500, 400}, {1, 2}, "x"), Error);
    EXPECT_THROW(SpectralCurve({400, 500}, {1}, "x"), Error);
}

TEST(Material, ImaginaryIndexGivesAbsorption) {
    Material ink;
    ink.ior = SpectralCurve(1.5);
    ink.k = SpectralCurve(0.08);
    const Medium m = evaluate_material(ink, {670}, "ink");
    // alpha = 4 pi k / lambda, lambda = 0.67 um.
    EXPECT_NEAR(m.absorption_per_um[0], 4 * 3.14159265358979 * 0.08 / 0.67, 1e-9);
    EXPECT_EQ(m.eta[0], std::complex<double>(1.5, 0.08));
    EXPECT_TRUE(m.absorbing);
}

}  // namespace
}  // namespace folio
