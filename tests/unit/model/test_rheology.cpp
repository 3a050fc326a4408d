#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/error_message.hpp"
#include "core/error.hpp"
#include "model/rheology.hpp"

namespace fmo = frana::model;
using frana::real;

namespace {
constexpr real N = 1000; // regularisation, s

/// Shear stress tau = 2 mu_e d_xy of simple shear u = (gdot y, 0, 0): d_xy = gdot / 2 and
/// d:d = gdot^2 / 2.
real simple_shear_stress(const fmo::Material& m, real gdot, real p) {
    return 2 * fmo::effective_viscosity(m, N, 0.5 * gdot * gdot, p) * 0.5 * gdot;
}
fmo::Material material(fmo::Rheology r) {
    return {.name = "test material",
            .model = r,
            .density = 1500,
            .viscosity = 1.0,
            .yield_stress = 100,
            .friction_angle = 35};
}
} // namespace

TEST(Rheology, NewtonianStressIsTwoMuD) {
    const auto m = material(fmo::Rheology::newtonian);
    for (real gdot : {1e-6, 1.0, 1e3})
        EXPECT_DOUBLE_EQ(simple_shear_stress(m, gdot, 5e4), m.viscosity * gdot);
}

TEST(Rheology, BinghamShearStressIsMuGdotPlusRegularisedYield) {
    const auto m = material(fmo::Rheology::bingham);
    for (real gdot : {1e-3, 1e-2, 1.0, 10.0}) {
        const real expected = m.viscosity * gdot + m.yield_stress * (1 - std::exp(-N * gdot));
        EXPECT_NEAR(simple_shear_stress(m, gdot, 0), expected, 1e-12 * expected) << gdot;
    }
    // At rest the apparent viscosity is finite: mu + tau0 N (Papanastasiou's limit).
    EXPECT_NEAR(fmo::effective_viscosity(m, N, 0.0, 0), m.viscosity + m.yield_stress * N, 1e-9);
    EXPECT_NEAR(fmo::effective_viscosity(m, N, 1e-30, 0), m.viscosity + m.yield_stress * N, 1e-6);
}

TEST(Rheology, FrictionalYieldInSimpleShearIsAlphaPTanPhiOverRootThree) {
    auto m = material(fmo::Rheology::frictional);
    const real p = 2e4, tan_phi = std::tan(35 * std::numbers::pi / 180);
    for (real alpha : {1.0, std::sqrt(3.0)}) {
        m.yield_alpha = alpha;
        // Fast shear: the regularisation has saturated (exp(-N g) ~ 0); the viscous part
        // mu_f d adds mu gdot / 3.
        const real gdot = 10.0;
        const real yield = alpha * p * tan_phi / std::sqrt(3.0);
        EXPECT_NEAR(simple_shear_stress(m, gdot, p), yield + m.viscosity * gdot / 3, 1e-9 * yield);
    }
    // Tension carries no friction: p+ = max(p, 0).
    m.yield_alpha = 1;
    EXPECT_NEAR(simple_shear_stress(m, 10.0, -p), m.viscosity * 10.0 / 3, 1e-12);
    // At rest: mu_f -> 2/3 (mu + alpha p tan(phi) N), mu_e = mu_f / 2.
    EXPECT_NEAR(fmo::effective_viscosity(m, N, 0.0, p), (m.viscosity + p * tan_phi * N) / 3,
                1e-9 * p * tan_phi * N);
}

TEST(Rheology, CheckNamesTheMaterialAndTheKey) {
    auto m = material(fmo::Rheology::frictional);
    m.friction_angle = 95;
    const std::string what =
        frana::test::input_error_of([&] { fmo::check_material(m, N, "material[2]"); });
    EXPECT_NE(what.find("material[2].friction_angle"), std::string::npos) << what;
    auto b = material(fmo::Rheology::bingham);
    b.yield_stress = -1;
    EXPECT_THROW(fmo::check_material(b, N, "material[1]"), frana::InputError);
    auto w = material(fmo::Rheology::newtonian);
    w.viscosity = 0;
    EXPECT_THROW(fmo::check_material(w, N, "material[1]"), frana::InputError);
    EXPECT_NO_THROW(fmo::check_material(material(fmo::Rheology::bingham), N, "material[1]"));
}

TEST(Rheology, FrictionalDefaultShearsAtTheMohrCoulombAngle) {
    // The default alpha: in simple shear tau / sigma_n = tan(phi), sigma_n = p on the shear
    // plane, at any normal load (here two), once the viscous part mu gdot / 3 is taken off.
    auto m = material(fmo::Rheology::frictional);
    m.yield_alpha = fmo::Material{}.yield_alpha;
    const real tan_phi = std::tan(35 * std::numbers::pi / 180), gdot = 10.0;
    for (real p : {2e3, 5e4}) {
        const real tau = simple_shear_stress(m, gdot, p) - m.viscosity * gdot / 3;
        EXPECT_NEAR(tau / p, tan_phi, 1e-12) << p;
    }
}
