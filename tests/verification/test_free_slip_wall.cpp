// Free-slip walls: a viscous block (mu = 10 Pa s, 0.2 m x 0.08 m x 0.2 m) falls from rest
// between two vertical walls 4 h apart, with nothing below it. With `slip = true` the walls
// take no tangential traction: the velocity stays uniform and the block is in free fall, its
// mean vertical velocity -g t. With no-slip walls the same block is held by the shear of the
// wall layer (2 mu v / h per unit wall area against rho g W per unit area: the terminal speed
// rho g W h / (2 mu) = 0.78 m/s is reached in about rho W h / (2 mu) = 0.08 s), which the test
// shows as the contrast: it falls at under half the free-fall speed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "common/case_runner.hpp"

namespace {
using frana::index_t;
using frana::real;
namespace ft = frana::test;

constexpr real g = 9.81, T = 0.15;

std::string falling_block(bool slip) {
    const std::string s = slip ? "true" : "false";
    return R"(gravity = [0.0, 0.0, -9.81]
[case]
name = "falling_block"
[time]
end = 0.15
dt = 1e-3
[output]
every = 0.15
[numerics]
spacing = 0.02
[[material]]
name = "syrup"
model = "newtonian"
density = 1000
viscosity = 10
[[block]]
material = "syrup"
box = [[0.0, -0.04, 0.0], [0.2, 0.04, 0.2]]
[[wall]]
plane = {point = [0, -0.04, 0], normal = [0, 1, 0]}
extent = [[-0.2, -1.0], [0.4, 0.4]]
slip = )" + s +
           R"(
[[wall]]
plane = {point = [0, 0.04, 0], normal = [0, -1, 0]}
extent = [[-0.2, -1.0], [0.4, 0.4]]
slip = )" + s +
           "\n";
}

struct Fall {
    real mean_vz = 0; ///< volume-weighted mean vertical velocity of the block
    real spread = 0;  ///< largest |v - mean| over its nodes
    real max_vy = 0;  ///< largest |v.y|: the flow through the walls' direction
    real volume = 0;  ///< relative change of the kept volume
};

Fall fall(bool slip) {
    const std::string name = slip ? "free_slip_fall" : "no_slip_fall";
    auto run = ft::run_case(ft::write_case(name, falling_block(slip)), name);
    const auto& c = run.cloud();
    frana::Vec3 sum = frana::Vec3::Zero();
    real volume = 0;
    for (index_t i = 0; i < c.size(); ++i)
        if (!c.is_fixed(i) && !c.has(i, frana::model::NodeFlag::isolated)) {
            sum += c.volume()[i] * c.velocity()[i];
            volume += c.volume()[i];
        }
    const frana::Vec3 mean = sum / volume;
    Fall f;
    f.mean_vz = mean.z();
    for (index_t i = 0; i < c.size(); ++i)
        if (!c.is_fixed(i) && !c.has(i, frana::model::NodeFlag::isolated)) {
            f.spread = std::max(f.spread, (c.velocity()[i] - mean).norm());
            f.max_vy = std::max(f.max_vy, std::abs(c.velocity()[i].y()));
        }
    f.volume = run.volume_change();
    std::printf("%s: mean v_z %.5f m/s (free fall %.5f), spread %.2e, max |v_y| %.2e, "
                "volume %+.2f %%\n",
                name.c_str(), f.mean_vz, -g * T, f.spread, f.max_vy, 100 * f.volume);
    return f;
}

TEST(FreeSlipWall, ViscousBlockFallsFreelyBetweenSlipWalls) {
    const Fall f = fall(true);
    // A uniform field in free fall is exact in the scheme (v = -g n dt after n steps); 1 %
    // leaves room for the nodes added during the fall, which take interpolated velocities.
    EXPECT_NEAR(f.mean_vz, -g * T, 0.01 * g * T);
}

TEST(FreeSlipWall, NoSlipWallsHoldTheSameBlock) {
    const Fall f = fall(false);
    EXPECT_GT(f.mean_vz, -0.5 * g * T);
}

} // namespace
