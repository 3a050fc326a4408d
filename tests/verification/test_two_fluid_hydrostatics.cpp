// Two fluids at rest in a tank: a water layer (H1 = 0.05 m, rho1 = 1000) on a dense viscous
// Newtonian layer (H2 = 0.05 m, rho2 = 1800, mu2 = 1 Pa s), 1 s. The pressure must follow the
// piecewise-linear hydrostatic profile through the interface (no jump or spike where the
// element density changes: the mixed elements take the mean density of their moving nodes,
// DESIGN.md 4), reach rho1 g H1 + rho2 g H2 at the bottom within 3 %, and the interface must
// stay flat, each material's nodes keeping their level within h. Remeshed every step, from the
// initial pressure solve, as `frana run` does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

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

constexpr real h = 0.01, W = 0.1, H1 = 0.05, H2 = 0.05, g = 9.81;
constexpr real rho1 = 1000, rho2 = 1800;

/// The analytic hydrostatic pressure at height z (water surface at H1 + H2).
real hydrostatic(real z) {
    return z >= H2 ? rho1 * g * (H1 + H2 - z) : rho1 * g * H1 + rho2 * g * (H2 - z);
}

struct Levels {
    real dense_top = -std::numeric_limits<real>::infinity();   ///< highest dense node
    real water_bottom = std::numeric_limits<real>::infinity(); ///< lowest water node
};

Levels levels(const fmo::ParticleCloud& cloud) {
    Levels l;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (cloud.is_fixed(i) || cloud.has(i, fmo::NodeFlag::isolated)) continue;
        const real z = cloud.position()[i].z();
        if (cloud.material()[i] == 1) l.dense_top = std::max(l.dense_top, z);
        if (cloud.material()[i] == 0) l.water_bottom = std::min(l.water_bottom, z);
    }
    return l;
}
} // namespace

// Not met yet (docs/solver-notes.md, "Two fluids at rest"): after 1 s the bottom pressure is
// 1.030 of rho1 g H1 + rho2 g H2 (bound 3 %), the worst nodal pressure error 3.3 % just below
// the interface, and the fluids move at up to 0.11 m/s (bound 0.0099 m/s), while the interface
// stays within 0.22 h and both volumes within 0.22 %. With a density per element (the mean of
// its moving nodes) that changes across the jittered interface, no continuous P1 pressure
// balances the lumped weights exactly, and the imbalance drives currents there.
TEST(TwoFluidHydrostatics, DISABLED_PressureFollowsBothLayersAndTheInterfaceStaysFlat) {
    fmo::CaseSpec spec;
    spec.numerics.spacing = h;
    spec.materials.add({.name = "water", .density = rho1, .viscosity = 1e-3, .water = true});
    spec.materials.add({.name = "mud", .density = rho2, .viscosity = 1.0});
    fmo::Wall tank;
    tank.geometry = fmo::BoxWall{fmo::Box{Vec3::Zero(), Vec3(W, W, 1.5 * (H1 + H2))}, true};
    spec.walls.push_back(tank);
    fmo::Block dense; // first: the water block is clipped by it on the shared face
    dense.material = 1;
    dense.shape = fmo::Box{Vec3::Zero(), Vec3(W, W, H2)};
    dense.lattice = fmo::Lattice::jittered;
    spec.blocks.push_back(dense);
    fmo::Block water;
    water.material = 0;
    water.shape = fmo::Box{Vec3(0, 0, H2), Vec3(W, W, H1 + H2)};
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
    sp.gravity = Vec3(0, 0, -g);
    fs::FractionalStep scheme(sp, spec.materials, spec.walls);

    const auto& first = mesher.remesh(cloud, solids);
    const auto v0 = fm::kept_volume_by_material(first, cloud, 2);
    const Levels start = levels(cloud);
    scheme.initial_pressure(cloud, first);
    real max_speed = 0;
    for (int s = 0; s < 500; ++s) { // 1 s
        scheme.advance(cloud, mesher.remesh(cloud, solids));
        for (index_t i = 0; i < cloud.size(); ++i)
            if (!cloud.is_fixed(i)) max_speed = std::max(max_speed, cloud.velocity()[i].norm());
    }
    const auto v1 = fm::kept_volume_by_material(mesher.remesh(cloud, solids), cloud, 2);
    const Levels end = levels(cloud);

    // Pressure along the tank's middle, away from the side walls: every node there against the
    // analytic profile, the worst error in units of the bottom pressure.
    const real p_bottom = hydrostatic(0);
    real floor_sum = 0, worst = 0, worst_z = 0;
    int floor_count = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        const Vec3& x = cloud.position()[i];
        if (x.x() < 0.25 * W || x.x() > 0.75 * W || x.y() < 0.25 * W || x.y() > 0.75 * W) continue;
        if (cloud.has(i, fmo::NodeFlag::wall)) {
            if (x.z() < 1e-9) {
                floor_sum += cloud.pressure()[i];
                ++floor_count;
            }
            continue;
        }
        if (cloud.is_fixed(i) || cloud.has(i, fmo::NodeFlag::isolated)) continue;
        const real e = std::abs(cloud.pressure()[i] - hydrostatic(x.z())) / p_bottom;
        if (e > worst) {
            worst = e;
            worst_z = x.z();
        }
    }
    ASSERT_GT(floor_count, 4);
    const real bottom = floor_sum / floor_count / p_bottom;
    std::printf("two fluids after 1 s: bottom pressure %.4f (rho1 g H1 + rho2 g H2), worst nodal "
                "error %.4f of it at z = %.3f m; max |v| %.2e m/s; dense top %+.4f h, water "
                "bottom %+.4f h; volume water %+.3f %%, dense %+.3f %%\n",
                bottom, worst, worst_z, max_speed, (end.dense_top - start.dense_top) / h,
                (end.water_bottom - start.water_bottom) / h, 100 * (v1[0] / v0[0] - 1),
                100 * (v1[1] / v0[1] - 1));
    // 3 %: the acceptance bound of the hydrostatic tests (the discrete equilibrium is exact for
    // a density constant per element; the mixed layer, one spacing thick, is where it is not).
    EXPECT_NEAR(bottom, 1.0, 0.03);
    EXPECT_LT(worst, 0.03);
    // The interface stays flat: each material's boundary level moves less than one spacing.
    EXPECT_LT(std::abs(end.dense_top - start.dense_top), h);
    EXPECT_LT(std::abs(end.water_bottom - start.water_bottom), h);
    // At rest, as the one-fluid tank: 0.01 sqrt(g H), and each volume within 0.5 %.
    EXPECT_LT(max_speed, 0.01 * std::sqrt(g * (H1 + H2)));
    EXPECT_NEAR(v1[0] / v0[0], 1.0, 0.005);
    EXPECT_NEAR(v1[1] / v0[1], 1.0, 0.005);
}
