// Water at rest in a tank (the solver's first acceptance case): after 1 s the bottom pressure
// is rho g H within 3 %, the water stays at rest (max |v| < 0.01 sqrt(g H)) and its volume
// changes by less than 0.5 %. The run starts from p = 0 and the initial pressure solve, as
// `frana run` does, and remeshes every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/case_builder.hpp"
#include "common/tank_driver.hpp"

namespace {
using frana::index_t;
using frana::real;
using frana::Vec3;
namespace fmo = frana::model;
namespace ft = frana::test;

struct TankRun {
    real bottom_pressure = 0;
    real max_speed = 0;
    real volume_ratio = 0;
};

/// `closed`: the tank has a lid at the water's top, so no node is on a free surface and the
/// pressure is fixed only up to a constant (solve/PressureConstraints.hpp).
TankRun run_tank(bool incremental, real end_time, bool closed = false,
                 const char* surface_condition = "strong") {
    const real h = 0.01, H = 0.1, W = 0.1, g = 9.81, rho = 1000;
    fmo::CaseSpec spec =
        ft::CaseBuilder(h)
            .material({.name = "water", .density = rho, .viscosity = 1e-3})
            .tank(Vec3::Zero(), closed ? Vec3(W, W, H) : Vec3(W, W, 1.5 * H), !closed)
            .box(Vec3::Zero(), Vec3(W, W, H), fmo::Lattice::jittered)
            .spec();
    spec.numerics.free_surface = surface_condition;
    ft::TankDriver tank(std::move(spec), 2e-3, incremental);
    const real v0 = tank.start_volume()[0];
    tank.initial_pressure();
    TankRun out;
    const auto& cloud = tank.cloud();
    const int steps = static_cast<int>(std::lround(end_time / tank.dt()));
    tank.run(steps, [&](int) {
        for (index_t i = 0; i < cloud.size(); ++i)
            if (!cloud.is_fixed(i))
                out.max_speed = std::max(out.max_speed, cloud.velocity()[i].norm());
    });
    out.volume_ratio = tank.kept_volume()[0] / v0;
    // Bottom pressure: the floor nodes away from the side walls.
    real sum = 0;
    int count = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        const Vec3& x = cloud.position()[i];
        if (cloud.has(i, fmo::NodeFlag::wall) && x.z() < 1e-9 && x.x() > 0.25 * W &&
            x.x() < 0.75 * W && x.y() > 0.25 * W && x.y() < 0.75 * W) {
            sum += cloud.pressure()[i];
            ++count;
        }
    }
    out.bottom_pressure = count > 0 ? sum / count / (rho * g * H) : 0;
    if (closed) {
        // No free surface fixes the level: the lid's pressure (the same interior patch) is
        // the reference, and the bottom is rho g H above it.
        real top = 0;
        int ntop = 0;
        for (index_t i = 0; i < cloud.size(); ++i) {
            const Vec3& x = cloud.position()[i];
            if (cloud.has(i, fmo::NodeFlag::wall) && x.z() > H - 1e-9 && x.x() > 0.25 * W &&
                x.x() < 0.75 * W && x.y() > 0.25 * W && x.y() < 0.75 * W) {
                top += cloud.pressure()[i];
                ++ntop;
            }
        }
        out.bottom_pressure =
            count > 0 && ntop > 0 ? (sum / count - top / ntop) / (rho * g * H) : 0;
        int free_surface = 0;
        for (index_t i = 0; i < cloud.size(); ++i)
            free_surface += cloud.has(i, fmo::NodeFlag::free_surface) ? 1 : 0;
        std::printf("closed tank: %d free-surface nodes\n", free_surface);
    }
    std::printf("%s: bottom pressure %.4f rho g H, max |v| over the run %.2e m/s, volume ratio "
                "%.5f\n",
                closed                                     ? "closed"
                : std::string(surface_condition) == "weak" ? "incremental, weak free surface"
                : incremental                              ? "incremental, stabilised"
                                                           : "non-incremental",
                out.bottom_pressure, out.max_speed, out.volume_ratio);
    return out;
}
} // namespace

TEST(HydrostaticTank, WaterAtRestKeepsHydrostaticPressureAndVolume) {
    const real g = 9.81, H = 0.1;
    const TankRun r = run_tank(true, 1.0);
    // Acceptance bounds of the solver (issue): 3 %, 0.01 sqrt(g H), 0.5 %. The discrete
    // hydrostatic state is an exact equilibrium of the scheme, so the run sits far inside them.
    EXPECT_NEAR(r.bottom_pressure, 1.0, 0.03);
    EXPECT_LT(r.max_speed, 0.01 * std::sqrt(g * H));
    EXPECT_NEAR(r.volume_ratio, 1.0, 0.005);
}

// The weak free-surface condition (solve/weak_surface.hpp): the surface nodes keep their
// continuity rows, and the pressure reaches zero h/2 above them, where the particles' volume
// ends. The same bounds as the strong rows.
TEST(HydrostaticTank, WeakFreeSurfaceKeepsHydrostaticPressureAndVolume) {
    const real g = 9.81, H = 0.1;
    const TankRun r = run_tank(true, 1.0, false, "weak");
    EXPECT_NEAR(r.bottom_pressure, 1.0, 0.03);
    EXPECT_LT(r.max_speed, 0.01 * std::sqrt(g * H));
    EXPECT_NEAR(r.volume_ratio, 1.0, 0.005);
}

// A tank full to its lid: no free surface, so the pressure equation has no Dirichlet row and
// fixes the pressure only up to a constant; one row holds the level
// (solve/PressureConstraints.hpp). The water stays at rest with the hydrostatic difference between
// the floor and the lid, to the open tank's bounds. (Here the right-hand side is consistent,
// no-slip walls all round, and the solve converges with or without the pin; the group the pin is
// for is driven by slipping basal nodes or the volume relaxation, as on the impulse wave's ramp.)
TEST(HydrostaticTank, ClosedFullTankStaysAtRest) {
    const real g = 9.81, H = 0.1;
    const TankRun r = run_tank(true, 0.2, true);
    EXPECT_NEAR(r.bottom_pressure, 1.0, 0.03);
    EXPECT_LT(r.max_speed, 0.01 * std::sqrt(g * H));
    EXPECT_NEAR(r.volume_ratio, 1.0, 0.005);
}
