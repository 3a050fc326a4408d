// Water at rest in a tank (the solver's first acceptance case): after 1 s the bottom pressure
// is rho g H within 3 %, the water stays at rest (max |v| < 0.01 sqrt(g H)) and its volume
// changes by less than 0.5 %. The run starts from p = 0 and the initial pressure solve, as
// `frana run` does, and remeshes every step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/tolerances.hpp"
#include "mesh/Mesher.hpp"
#include "mesh/boundary.hpp"
#include "model/seeding.hpp"
#include "solve/FractionalStep.hpp"

namespace {
using frana::index_t;
using frana::real;
using frana::Vec3;
namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace fs = frana::solve;

struct TankRun {
    real bottom_pressure = 0;
    real max_speed = 0;
    real volume_ratio = 0;
};

/// `closed`: the tank has a lid at the water's top, so no node is on a free surface and the
/// pressure is fixed only up to a constant (FractionalStep::pin_floating_pressures).
TankRun run_tank(bool incremental, real end_time, bool closed = false) {
    const real h = 0.01, H = 0.1, W = 0.1, g = 9.81, rho = 1000;
    fmo::CaseSpec spec;
    spec.numerics.spacing = h;
    spec.materials.add({.name = "water", .density = rho, .viscosity = 1e-3});
    fmo::Wall tank;
    tank.geometry = closed ? fmo::BoxWall{fmo::Box{Vec3::Zero(), Vec3(W, W, H)}, false}
                           : fmo::BoxWall{fmo::Box{Vec3::Zero(), Vec3(W, W, 1.5 * H)}, true};
    spec.walls.push_back(tank);
    fmo::Block water;
    water.material = 0;
    water.shape = fmo::Box{Vec3::Zero(), Vec3(W, W, H)};
    water.lattice = fmo::Lattice::jittered;
    spec.blocks.push_back(water);
    auto cloud = fmo::seed_particles(spec);
    const auto solids = fmo::case_solids(spec);

    fm::MesherParams mp;
    mp.spacing = h;
    mp.alpha_shape.alpha = 1.4;
    fm::Mesher mesher(mp);
    fs::FractionalStepParams sp;
    sp.dt = 2e-3;
    sp.incremental = incremental;
    sp.gravity = Vec3(0, 0, -g);
    fs::FractionalStep scheme(sp, spec.materials, spec.walls);

    const auto& first = mesher.remesh(cloud, solids);
    const real v0 = fm::kept_volume_by_material(first, cloud, 1)[0];
    scheme.initial_pressure(cloud, first);
    TankRun out;
    const int steps = static_cast<int>(std::lround(end_time / sp.dt));
    for (int s = 0; s < steps; ++s) {
        scheme.advance(cloud, mesher.remesh(cloud, solids));
        for (index_t i = 0; i < cloud.size(); ++i)
            if (!cloud.is_fixed(i))
                out.max_speed = std::max(out.max_speed, cloud.velocity()[i].norm());
    }
    out.volume_ratio = fm::kept_volume_by_material(mesher.remesh(cloud, solids), cloud, 1)[0] / v0;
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
                closed        ? "closed"
                : incremental ? "incremental, stabilised"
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

// A tank full to its lid: no free surface, so the pressure equation has no Dirichlet row and
// fixes the pressure only up to a constant; one row holds the level (pin_floating_pressures).
// The water stays at rest with the hydrostatic difference between the floor and the lid, to
// the open tank's bounds. (Here the right-hand side is consistent, no-slip walls all round,
// and the solve converges with or without the pin; the group the pin is for is driven by
// slipping basal nodes or the volume relaxation, as on the impulse wave's ramp.)
TEST(HydrostaticTank, ClosedFullTankStaysAtRest) {
    const real g = 9.81, H = 0.1;
    const TankRun r = run_tank(true, 0.2, true);
    EXPECT_NEAR(r.bottom_pressure, 1.0, 0.03);
    EXPECT_LT(r.max_speed, 0.01 * std::sqrt(g * H));
    EXPECT_NEAR(r.volume_ratio, 1.0, 0.005);
}
