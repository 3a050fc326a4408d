// Viscous flow and yield: Couette flow with a moving lid (cases/lab/couette), sand in a tilted
// open box below and above its yield angle, a Bingham layer in a tilted channel below and
// above its yield stress. Each case also bounds its volume change.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "common/case_runner.hpp"

namespace {
using frana::index_t;
using frana::real;
using frana::Vec3;
namespace ft = frana::test;

/// The volume bound of these slow, compact flows: the kept mesh of a body at rest or in
/// creeping flow changes only by the re-tessellation of its surface, well below 1 %.
constexpr real compact_volume = 0.01;
/// The bound of the flowing ones: the surface is re-tessellated as it moves, and the contact
/// line with the walls shifts by up to a spacing; a few per cent at 5 to 20 nodes across.
constexpr real flowing_volume = 0.05;

/// The head of a case with gravity tilted by `tilt_deg` about y (an inclined lab floor):
/// dt = 2 ms, spacing h, output every 0.1 s.
std::string tilted_case_head(const std::string& name, real tilt_deg, real end, real h) {
    const real t = tilt_deg * M_PI / 180;
    return fmt::format(R"(gravity = [{gx}, 0.0, {gz}]
[case]
name = "{name}"
[time]
end = {end}
dt = 2e-3
[output]
every = 0.1
[numerics]
spacing = {h}
)",
                       fmt::arg("gx", 9.81 * std::sin(t)), fmt::arg("gz", -9.81 * std::cos(t)),
                       fmt::arg("name", name), fmt::arg("end", end), fmt::arg("h", h));
}

} // namespace

TEST(Couette, MovingLidGivesTheLinearProfile) {
    const auto run = ft::run_case(
        std::filesystem::path(FRANA_SOURCE_DIR) / "cases/lab/couette/case.toml", "couette");
    const real U = 0.01, H = 0.05;
    // Away from the layer's free ends (where the flow turns), u(z) = U z / H within 2 % of U.
    real worst = 0;
    int checked = 0;
    for (index_t i = 0; i < run.cloud().size(); ++i) {
        const Vec3& x = run.cloud().position()[i];
        if (run.cloud().is_fixed(i) || x.x() < 0.04 || x.x() > 0.07) continue;
        worst = std::max(worst, std::abs(run.cloud().velocity()[i].x() - U * x.z() / H));
        ++checked;
    }
    std::printf("Couette: %d nodes checked, max |u - U z/H| = %.3g U, volume %+.4f %%\n", checked,
                worst / U, 100 * run.volume_change());
    EXPECT_GT(checked, 50);
    EXPECT_LT(worst, 0.02 * U);
    EXPECT_LT(std::abs(run.volume_change()), compact_volume);
}

namespace {
const char* sand = R"(name = "soil"
model = "frictional"
density = 1430
viscosity = 1.0
friction_angle = 35
yield_alpha = 1)";

/// Sand filling an open box 0.2 x 0.1 m to 0.05 m deep, on the box's no-slip floor, gravity
/// tilted by `tilt_deg` about y; the box is `box_height` high. A cohesionless block with free
/// vertical faces cannot stand at any tilt: p = 0 on its faces, and so is its strength there,
/// and the faces slump to the angle of repose. The box holds the sides, and the tilt acts on
/// the free top surface as on an infinite slope: with the thesis' alpha = 1 it yields at
/// tan(theta) = tan(phi) / sqrt(3), theta ~ 22 deg.
std::string sand_box_case(const std::string& name, real tilt_deg, real box_height, real end) {
    return tilted_case_head(name, tilt_deg, end, 0.01) + fmt::format(R"([[material]]
{}
[[block]]
material = "soil"
box = [[0.0, 0.0, 0.0], [0.2, 0.1, 0.05]]
[[wall]]
box = [[0.0, 0.0, 0.0], [0.2, 0.1, {}]]
open_top = true
)",
                                                                     sand, box_height);
}
} // namespace

TEST(FrictionalBlock, StaysAtRestBelowItsYieldAngle) {
    // 15 deg < 22 deg: the sand holds; its centroid moves less than h in 1 s.
    const real h = 0.01;
    const auto run =
        ft::run_case(ft::write_case("sand15", sand_box_case("sand15", 15, 0.05, 1.0)), "sand15");
    const real moved = (ft::centroid(run.cloud()) - ft::centroid(run.initial)).norm();
    std::printf("sand box at 15 deg: centroid moved %.3g h in 1 s, volume %+.3f %%\n", moved / h,
                100 * run.volume_change());
    EXPECT_LT(moved, h);
    EXPECT_LT(std::abs(run.volume_change()), compact_volume);
}

TEST(FrictionalBlock, FlowsAboveItsYieldAngle) {
    // 50 deg > 22 deg: the top surface slides down the slope and piles against the lower wall
    // of a box 0.12 m high (room for the pile at the repose angle), so nothing leaves the box.
    const real h = 0.01;
    const auto run =
        ft::run_case(ft::write_case("sand50", sand_box_case("sand50", 50, 0.12, 0.2)), "sand50");
    const Vec3 moved = ft::centroid(run.cloud()) - ft::centroid(run.initial);
    std::printf("sand box at 50 deg: centroid moved %.3g h downslope in 0.2 s, volume %+.3f %%\n",
                moved.x() / h, 100 * run.volume_change());
    EXPECT_GT(moved.x(), 2 * h);
    EXPECT_LT(std::abs(run.volume_change()), flowing_volume);
}

namespace {
/// The sand box with the default yield_alpha (sqrt 3): phi = 35 deg is then the Mohr-Coulomb
/// angle in simple shear, and the free top surface, an infinite slope, yields at
/// tan(theta) = tan(phi).
std::string mohr_coulomb_sand_box_case(const std::string& name, real tilt_deg, real end,
                                       const std::string& alpha = "") {
    return tilted_case_head(name, tilt_deg, end, 0.01) + R"([[material]]
name = "soil"
model = "frictional"
density = 1430
viscosity = 1.0
friction_angle = 35
)" + alpha +
           R"(
[[block]]
material = "soil"
box = [[0.0, 0.0, 0.0], [0.2, 0.1, 0.05]]
[[wall]]
box = [[0.0, 0.0, 0.0], [0.2, 0.1, 0.12]]
open_top = true
)";
}

/// Downslope centroid displacement over h of the default sand box tilted `tilt_deg` for `end`.
real mohr_coulomb_sand_box_moves(real tilt_deg, real end, const std::string& alpha = "") {
    const real h = 0.01;
    const std::string name =
        fmt::format("sand_mc{}{}", std::lround(tilt_deg), alpha.empty() ? "" : "_a1");
    const auto run = ft::run_case(
        ft::write_case(name, mohr_coulomb_sand_box_case(name, tilt_deg, end, alpha)), name);
    const Vec3 moved = ft::centroid(run.cloud()) - ft::centroid(run.initial);
    std::printf("sand box (phi 35, %s) at %.0f deg: centroid moved %.3g h downslope in %.1f s, "
                "volume %+.3f %%\n",
                alpha.empty() ? "default alpha" : alpha.c_str(), tilt_deg, moved.x() / h, end,
                100 * run.volume_change());
    return moved.x() / h;
}
} // namespace

/// The friction angle is the Mohr-Coulomb one by default: 3 deg below phi = 35 deg the sand
/// holds (measured 0.005 h in 1 s), where with the thesis' alpha = 1 (threshold 22 deg) the same
/// box flows (1.1 h in 0.5 s). Above phi the box's end walls hold the layer: 10 deg above it
/// moved 0.1 h in 0.5 s, 20 deg above 3 h, so this box does not bound the threshold from above.
TEST(FrictionalBlock, DefaultHoldsBelowItsFrictionAngleWhereTheThesisFormFlows) {
    EXPECT_LT(mohr_coulomb_sand_box_moves(32, 1.0), 1.0);
    EXPECT_GT(mohr_coulomb_sand_box_moves(32, 0.5, "yield_alpha = 1"), 0.5);
}

namespace {
/// A Bingham layer 0.2 m long, 0.1 m wide and H = 0.05 m deep in a channel of no-slip side
/// walls and floor tilted by 30 deg, with free faces up- and downslope. On the whole layer,
/// the driving force rho g sin(30 deg) A (A = 0.1 x 0.05 m2 the cross-section) meets the yield
/// stress on the wetted perimeter P = 0.2 m: it flows when tau_y < rho g sin(30 deg) A / P =
/// 221 Pa (rho = 1800); its free faces stand while tau_y > rho g cos(30 deg) H / 2 = 382 Pa.
std::string mud_channel_case(const std::string& name, real yield_stress, real end, real h = 0.01) {
    return tilted_case_head(name, 30, end, h) + fmt::format(R"([[material]]
name = "soil"
model = "bingham"
density = 1800
viscosity = 10
yield_stress = {}
[[block]]
material = "soil"
box = [[0.0, 0.0, 0.0], [0.2, 0.1, 0.05]]
[[wall]]
box = [[-0.2, 0.0, 0.0], [0.6, 0.1, 0.08]]
open_top = true
)",
                                                            yield_stress);
}
} // namespace

TEST(BinghamLayer, StaysAtRestBelowItsYieldStress) {
    // tau_y = 660 Pa: three times the flow threshold, and the free faces stand.
    const real h = 0.01;
    const auto run = ft::run_case(
        ft::write_case("bingham_rest", mud_channel_case("bingham_rest", 660, 0.5)), "bingham_rest");
    const real moved = (ft::centroid(run.cloud()) - ft::centroid(run.initial)).norm();
    std::printf("Bingham layer, tau_y = 660 Pa: centroid moved %.3g h in 0.5 s, volume %+.3f %%\n",
                moved / h, 100 * run.volume_change());
    EXPECT_LT(moved, h);
    EXPECT_LT(std::abs(run.volume_change()), compact_volume);
}

/// The flowing layer gains volume at its moving contact lines (the alpha shape keeps the
/// wedges between a slumping face and the floor nodes ahead of it), an error of the order of
/// h / H: +8.1 % at H = 5 h and +4.6 % at H = 10 h in 0.3 s, measured, the convergence test
/// below checks that it falls with h. The bound is that first-order error at H = 5 h with a
/// quarter of margin for the run-to-run scatter of the splash-free flow.
constexpr real bingham_flow_volume = 0.10;

TEST(BinghamLayer, FlowsAboveItsYieldStress) {
    // tau_y = 110 Pa: half the flow threshold.
    const real h = 0.01;
    const auto run = ft::run_case(
        ft::write_case("bingham_flow", mud_channel_case("bingham_flow", 110, 0.3)), "bingham_flow");
    const Vec3 moved = ft::centroid(run.cloud()) - ft::centroid(run.initial);
    std::printf("Bingham layer, tau_y = 110 Pa: centroid moved %.3g h downslope in 0.3 s, volume "
                "%+.3f %%\n",
                moved.x() / h, 100 * run.volume_change());
    EXPECT_GT(moved.x(), 2 * h);
    EXPECT_LT(std::abs(run.volume_change()), bingham_flow_volume);
}

// The flowing layer at H = 5 h and H = 10 h: about 5 min, in the nightly suite.
TEST(BinghamLayerNightly, FlowVolumeErrorFallsWithTheSpacing) {
    const auto coarse = ft::run_case(
        ft::write_case("bingham_flow_h", mud_channel_case("bingham_flow_h", 110, 0.3, 0.01)),
        "bingham_flow_h");
    const auto fine = ft::run_case(
        ft::write_case("bingham_flow_h2", mud_channel_case("bingham_flow_h2", 110, 0.3, 0.005)),
        "bingham_flow_h2");
    const real dx_coarse = (ft::centroid(coarse.cloud()) - ft::centroid(coarse.initial)).x();
    const real dx_fine = (ft::centroid(fine.cloud()) - ft::centroid(fine.initial)).x();
    std::printf("Bingham layer flowing 0.3 s: h = 0.01 m: %.4g m, volume %+.3f %%; h = 0.005 m: "
                "%.4g m, volume %+.3f %%\n",
                dx_coarse, 100 * coarse.volume_change(), dx_fine, 100 * fine.volume_change());
    // First order halves the error; 0.75 leaves room for the scatter of one run each.
    EXPECT_LT(std::abs(fine.volume_change()), 0.75 * std::abs(coarse.volume_change()));
    // The flow itself is resolved at both spacings: the distances agree within 10 %.
    EXPECT_NEAR(dx_fine, dx_coarse, 0.1 * dx_coarse);
}
