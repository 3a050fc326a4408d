// The basal slip law (model/slip_law.hpp): the regularised friction threshold, the normal
// stress under a free-surface node and the table of laws per surface and material.
//
// Tolerances: closed forms evaluated in double precision, so relative 1e-12 (a few eps on
// O(1) inputs); the regularisation's limit is checked where N_s u is small enough that its
// series term (N_s u / 2) is below that.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/slip_law.hpp"

namespace fm = frana::model;
using frana::real;

TEST(SlipLaw, FrictionFactorTendsToNsAtRestAndToOneOverUFarFromIt) {
    const real ns = 1000;
    EXPECT_EQ(fm::friction_factor(ns, 0.0), ns);
    EXPECT_NEAR(fm::friction_factor(ns, 1e-16), ns, 1e-12 * ns);
    // Far above 1/N_s the threshold is reached: sigma tan(phi) / u.
    const real u = 1.0;
    EXPECT_NEAR(fm::friction_factor(ns, u) * u, 1.0, 1e-12);
    // In between: (1 - exp(-x)) / u.
    const real v = 1e-3;
    EXPECT_NEAR(fm::friction_factor(ns, v), (1 - std::exp(-ns * v)) / v, 1e-12 / v);
}

TEST(SlipLaw, SlipCoefficientIsViscousPlusFriction) {
    // Traction at u = 2 m/s with sigma_n = 1e4 Pa, tan(phi_b) = 0.5, mu_b / h_slip = 3 Pa s/m:
    // 1/beta~ u = 3 u + 1e4 * 0.5 * (1 - exp(-N u)).
    const real u = 2, ns = 1000;
    const real traction = fm::slip_coefficient(3.0, 1e4, 0.5, ns, u) * u;
    EXPECT_NEAR(traction, 3.0 * u + 1e4 * 0.5 * -std::expm1(-ns * u), 1e-12 * traction);
}

TEST(SlipLaw, NormalStressIsThePressurePlusTheNoFluxReaction) {
    // The pressure and the penalty's reaction add up; a node the mass pulls on carries none.
    EXPECT_EQ(fm::basal_normal_stress(250.0, 0.0), 250.0);
    EXPECT_EQ(fm::basal_normal_stress(250.0, 400.0), 650.0);
    EXPECT_EQ(fm::basal_normal_stress(-300.0, 400.0), 100.0);
    EXPECT_EQ(fm::basal_normal_stress(-5.0, 0.0), 0.0);
    EXPECT_EQ(fm::basal_normal_stress(100.0, -400.0), 0.0);
}

TEST(SlipLaw, TableHoldsEachMaterialsLawOnEachSurface) {
    fm::MaterialTable materials;
    fm::Material sand;
    sand.name = "sand";
    sand.model = fm::Rheology::frictional;
    sand.density = 1600;
    sand.viscosity = 1;
    sand.friction_angle = 34;
    materials.add(sand);
    fm::Material water;
    water.name = "water";
    water.density = 1000;
    water.viscosity = 1e-3;
    materials.add(water);
    fm::SlidingSurface surface;
    surface.slip.push_back({0, 0.05, 28.0});
    const auto table = fm::basal_slip_table({surface}, materials);
    ASSERT_EQ(table.size(), 1u);
    ASSERT_EQ(table[0].size(), 2u);
    EXPECT_TRUE(table[0][0].defined);
    EXPECT_FALSE(table[0][1].defined);
    EXPECT_EQ(table[0][0].h_slip, 0.05);
    EXPECT_NEAR(table[0][0].tan_phi, std::tan(28.0 * std::numbers::pi / 180), 1e-15);
    // mu_b: the material with its friction angle replaced by phi_b.
    EXPECT_EQ(table[0][0].basal_material.friction_angle, 28.0);
    EXPECT_EQ(table[0][0].basal_material.density, 1600);
}
