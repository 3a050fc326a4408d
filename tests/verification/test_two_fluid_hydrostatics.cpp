// Two fluids at rest in a tank: a water layer (H1 = 0.05 m, rho1 = 1000) on a dense viscous
// Newtonian layer (H2 = 0.05 m, rho2 = 1800, mu2 = 1 Pa s), 1 s. The pressure must follow the
// piecewise-linear hydrostatic profile through the interface (no jump or spike where the
// element density changes: the mixed elements take the mean density of their moving nodes,
// docs/design.md section 4), reach the weight of both layers at the bottom within 3 %, and the
// interface must stay flat, each material's nodes keeping their level within h. Remeshed every
// step, from the initial pressure solve, as `frana run` does.
//
// The layers are those of the discrete materials: the nodes on the blocks' shared face belong
// to the dense block, so the mixed elements above them carry dense mass up to about H2 + h/2.
// The reference profile puts the interface at the dense material's mesh volume over the tank's
// cross-section (the volume each material's elements carry, as their density counts it), not
// at the block face: at h = 0.01 the two differ by 2.9 % of the bottom pressure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "common/case_builder.hpp"
#include "common/tank_driver.hpp"

namespace {
using frana::index_t;
using frana::real;
using frana::Vec3;
namespace fmo = frana::model;
namespace ft = frana::test;

constexpr real h = 0.01, W = 0.1, H1 = 0.05, H2 = 0.05, g = 9.81;
constexpr real rho1 = 1000, rho2 = 1800;
constexpr real jitter = 0.1; ///< the blocks' lattice jitter, in h (CaseSpec's default)

/// Hydrostatic pressure of the two layers as the mesh carries them: the interface at
/// `interface`, the water surface at `surface`.
struct Profile {
    real interface = H2, surface = H1 + H2;
    [[nodiscard]] real operator()(real z) const {
        return z >= interface ? rho1 * g * (surface - z)
                              : rho1 * g * (surface - interface) + rho2 * g * (interface - z);
    }
};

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

/// The fastest moving node: anywhere, and below `z_max`.
std::pair<real, real> max_moving_speed(const fmo::ParticleCloud& cloud, real z_max) {
    real anywhere = 0, below = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (cloud.is_fixed(i)) continue;
        const real v = cloud.velocity()[i].norm();
        anywhere = std::max(anywhere, v);
        if (cloud.position()[i].z() < z_max) below = std::max(below, v);
    }
    return {anywhere, below};
}
} // namespace

TEST(TwoFluidHydrostatics, PressureFollowsBothLayersAndTheInterfaceStaysFlat) {
    // The dense block first: the water block is clipped by it on the shared face.
    fmo::CaseSpec spec =
        ft::CaseBuilder(h)
            .material({.name = "water", .density = rho1, .viscosity = 1e-3, .water = true})
            .material({.name = "mud", .density = rho2, .viscosity = 1.0})
            .tank(Vec3::Zero(), Vec3(W, W, 1.5 * (H1 + H2)))
            .box(Vec3::Zero(), Vec3(W, W, H2), fmo::Lattice::jittered, 1)
            .box(Vec3(0, 0, H2), Vec3(W, W, H1 + H2), fmo::Lattice::jittered, 0)
            .spec();
    for (auto& b : spec.blocks) b.jitter = jitter;
    ft::TankDriver tank(std::move(spec), 2e-3);
    const auto& cloud = tank.cloud();
    const auto v0 = tank.start_volume();
    const Levels start = levels(cloud);
    tank.initial_pressure();
    real max_speed = 0, max_inner = 0, late_inner = 0;
    constexpr int steps = 500; // 1 s
    tank.run(steps, [&](int s) {
        const auto [anywhere, inner] = max_moving_speed(cloud, H2 + 0.5 * H1);
        max_speed = std::max(max_speed, anywhere);
        max_inner = std::max(max_inner, inner);
        if (s >= steps - 100) late_inner = std::max(late_inner, inner);
    });
    const auto v1 = tank.kept_volume();
    const Levels end = levels(cloud);

    // The reference: each material's mesh volume as a layer over the tank's cross-section.
    const Profile profile{.interface = v1[1] / (W * W), .surface = (v1[0] + v1[1]) / (W * W)};
    const Profile blocks; // the layers as the blocks draw them, for the printout only

    // Pressure along the tank's middle, away from the side walls: every node there against the
    // reference profile, the worst error in units of the bottom pressure.
    const real p_bottom = profile(0);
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
        const real e = std::abs(cloud.pressure()[i] - profile(x.z())) / p_bottom;
        if (e > worst) {
            worst = e;
            worst_z = x.z();
        }
    }
    ASSERT_GT(floor_count, 4);
    const real bottom = floor_sum / floor_count / p_bottom;
    // Reduced gravity of the interface, and the speed at which the seeded roughness of the
    // interface (amplitude jitter h, wavelength about 2 h) would relax as an internal wave.
    const real reduced_g = g * (rho2 - rho1) / (rho2 + rho1);
    const real roughness_speed = jitter * h * std::sqrt(reduced_g * M_PI / h);
    std::printf("two fluids after 1 s: interface at %.4f m (blocks %.4f), bottom pressure %.4f of "
                "the layers' weight (%.4f of the blocks'), worst nodal error %.4f of it at z = "
                "%.3f m; max |v| over the run %.2e m/s, %.2e m/s below the water layer's upper "
                "half (%.2e in "
                "the last 0.2 s; roughness relaxation speed %.2e m/s); dense top %+.4f h, water "
                "bottom %+.4f h; volume water %+.3f %%, dense %+.3f %%\n",
                profile.interface, blocks.interface, bottom, floor_sum / floor_count / blocks(0),
                worst, worst_z, max_speed, max_inner, late_inner, roughness_speed,
                (end.dense_top - start.dense_top) / h, (end.water_bottom - start.water_bottom) / h,
                100 * (v1[0] / v0[0] - 1), 100 * (v1[1] / v0[1] - 1));
    // 3 %: the acceptance bound of the hydrostatic tests. The pressure is continuous (P1) by
    // construction; the nodal check says it also has no spike where the density changes.
    EXPECT_NEAR(bottom, 1.0, 0.03);
    EXPECT_LT(worst, 0.03);
    // The interface stays flat: each material's boundary level moves less than one spacing.
    EXPECT_LT(std::abs(end.dense_top - start.dense_top), h);
    EXPECT_LT(std::abs(end.water_bottom - start.water_bottom), h);
    // Currents: a continuous P1 pressure cannot balance a density that jumps inside the mixed
    // elements of a jittered interface (docs/solver.md, "Two fluids at rest"), and each
    // remesh draws that layer anew, so they do not die out. They must stay at the scale of the
    // physical relaxation of the seeded roughness: twice it bounds them, where a mis-weighted
    // load moves nodes at a good fraction of sqrt(g h) (0.1-0.3 m/s). Bounded below the upper
    // half of the water layer: at the water line a surface node next to a side wall can be
    // roofed over by contact wedges and sink (a one-fluid defect, the same notes), which the
    // printout's first speed shows.
    EXPECT_LT(max_inner, 2 * roughness_speed);
    EXPECT_NEAR(v1[0] / v0[0], 1.0, 0.005);
    EXPECT_NEAR(v1[1] / v0[1], 1.0, 0.005);
}
