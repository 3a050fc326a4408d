// The postprocessor's lines, outlines and scores on the synthetic envelope of synthetic.hpp,
// against their closed forms.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "postprocess/fields.hpp"
#include "postprocess/geometry.hpp"
#include "postprocess/metrics.hpp"
#include "unit/post/synthetic.hpp"

namespace fp = frana::post;
namespace syn = frana::test::synthetic;

namespace {

/// A circle (or an arc from angle a0 to a1) as a line of `count` segments.
fp::Line arc(double cx, double cy, double r, double a0, double a1, int count) {
    fp::Line l;
    for (int k = 0; k <= count; ++k) {
        const double a = a0 + (a1 - a0) * k / count;
        l.push_back({cx + r * std::cos(a), cy + r * std::sin(a), std::nan("")});
    }
    return l;
}

fp::Polygons disc(double cx, double cy, double r) {
    return {fp::Polygon{arc(cx, cy, r, 0, 2 * std::numbers::pi, 720), {}}};
}

/// The IoU of two discs of radius r whose centres are d apart.
double disc_iou(double r, double d) {
    const double lens = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
    return lens / (2 * std::numbers::pi * r * r - lens);
}

} // namespace

TEST(PostRunup, LiesOnTheAnalyticCircleWithinHalfASpacing) {
    const auto env = syn::envelope();
    const fp::NodeRaster nr = fp::node_raster(env);
    ASSERT_TRUE(nr.case_grid);
    const fp::Raster ground = fp::surface_elevation(env, nr);
    const fp::RunupLines lines = fp::runup_lines(env, nr, ground);
    ASSERT_FALSE(lines.runup.empty());

    const double cx = syn::runup_centre_x(), cy = syn::wave_y, r = syn::runup_radius();
    const double shore_x = syn::level / syn::slope;
    // Where the run-up circle meets the still-water line the wetted area has a corner that the
    // grid resolves to within h; away from it (1.5 h from the shoreline) the line follows the
    // circle.
    double worst = 0, worst_corner = 0, max_z = -1e9, min_x = 1e9;
    std::size_t vertices = 0;
    for (const fp::Line& l : lines.runup)
        for (const fp::Point& p : l) {
            const double off = std::abs(std::hypot(p.x - cx, p.y - cy) - r);
            if (p.x > shore_x + 1.5 * syn::h)
                worst = std::max(worst, off);
            else
                worst_corner = std::max(worst_corner, std::min(off, p.x - shore_x));
            max_z = std::max(max_z, p.z);
            min_x = std::min(min_x, p.x);
            EXPECT_NEAR(p.z, syn::slope * p.x, 1e-9); // the ground under the vertex
            ++vertices;
        }
    std::printf("run-up: %zu vertices in %zu lines, largest distance to the analytic circle "
                "%.3f m (h = %.0f m; %.3f m within 1.5 h of the shoreline), highest %.3f m "
                "(analytic %.3f m)\n",
                vertices, lines.runup.size(), worst, syn::h, worst_corner, max_z,
                syn::slope * (cx + r));
    EXPECT_LT(worst, syn::h / 2);
    EXPECT_LT(worst_corner, syn::h);
    // The still-water shoreline (x = 500 m) and h around it are not part of the run-up line.
    EXPECT_GE(min_x, shore_x + 0.9 * syn::h);
    // The highest run-up: on the circle's eastern end, z = s (cx + r) = 133.97 m.
    EXPECT_NEAR(max_z, syn::slope * (cx + r), syn::slope * syn::h / 2);
    // One line covering the arc east of x = shore + h.
    EXPECT_EQ(lines.runup.size(), 1u);
    const double half_angle = std::acos((shore_x + syn::h - cx) / r);
    EXPECT_NEAR(fp::length(lines.runup), 2 * half_angle * r, 2 * syn::h);
    // The initial shoreline is the straight line x = 500 m.
    ASSERT_FALSE(lines.shoreline.empty());
    for (const fp::Line& l : lines.shoreline)
        for (const fp::Point& p : l) EXPECT_NEAR(p.x, shore_x, 1e-3);
}

TEST(PostRunup, TrimlineShiftedBy20mGivesA20mMeanDistance) {
    const auto env = syn::envelope();
    const fp::NodeRaster nr = fp::node_raster(env);
    const fp::Raster ground = fp::surface_elevation(env, nr);
    const fp::Lines runup = fp::runup_lines(env, nr, ground).runup;
    // The analytic run-up circle pushed 20 m outwards (normal to itself), over +-50 degrees,
    // inside the simulated arc (+-57 degrees), so that every trimline point has its nearest
    // simulated point on the arc.
    const double cx = syn::runup_centre_x(), cy = syn::wave_y, r = syn::runup_radius();
    const double span = 50 * std::numbers::pi / 180;
    const fp::Lines trimline = {arc(cx, cy, r + 20, -span, span, 200)};
    const fp::LineMetrics m = fp::compare_lines(runup, trimline, syn::h / 2, ground);
    std::printf("trimline + 20 m: mean %.3f m, max %.3f m (trimline -> simulated); mean %.3f m "
                "(simulated -> trimline); symmetric %.3f m; elevation error %.3f m\n",
                m.mean_observed_to_simulated, m.max_observed_to_simulated,
                m.mean_simulated_to_observed, m.symmetric_mean, m.elevation_error_mean);
    EXPECT_NEAR(m.mean_observed_to_simulated, 20, 1);
    EXPECT_NEAR(m.max_observed_to_simulated, 20, 1);
    EXPECT_EQ(m.observed_samples,
              static_cast<std::size_t>(std::ceil(2 * span * (r + 20) / (syn::h / 2))) + 1);
    // The simulated arc reaches beyond the trimline's ends: the reverse distance is larger.
    EXPECT_GT(m.mean_simulated_to_observed, 20);
    // The trimline is 20 m further out, so 20 cos(theta) m further east on the plane: the
    // simulated run-up is lower by s 20 cos(theta), on average s 20 sin(span) / span.
    EXPECT_NEAR(m.elevation_error_mean, -syn::slope * 20 * std::sin(span) / span, 0.2);
}

TEST(PostDeposit, OutlineAndIoUOfAnOffsetDisc) {
    const auto env = syn::envelope();
    const fp::NodeRaster nr = fp::node_raster(env);
    const fp::Raster t = fp::deposit_thickness(env, nr);
    const double threshold = 0.5 * syn::h;
    const fp::Polygons outline = fp::threshold_polygons(t, threshold);
    ASSERT_EQ(outline.size(), 1u);
    const double r = syn::deposit_outline_radius(threshold);
    double worst = 0;
    for (const fp::Point& p : outline[0].outer)
        worst =
            std::max(worst, std::abs(std::hypot(p.x - syn::deposit_x, p.y - syn::deposit_y) - r));
    // Linear interpolation of the quadratic profile along grid edges: at most
    // h^2 t'' / (8 t') = 0.07 m off the circle.
    EXPECT_LT(worst, 0.1);
    EXPECT_NEAR(fp::area(outline), std::numbers::pi * r * r, 0.005 * std::numbers::pi * r * r);

    // An observed disc of the same radius 100 m further east: IoU of two discs.
    const double offset = 100;
    const fp::Polygons observed = disc(syn::deposit_x + offset, syn::deposit_y, r);
    const fp::DepositMetrics m = fp::compare_deposits(outline, observed, {});
    const double analytic = disc_iou(r, offset);
    std::printf("deposit: outline within %.3f m of the circle, IoU %.5f (analytic %.5f), area "
                "ratio %.5f\n",
                worst, m.iou, analytic, m.area_ratio);
    // A radius error of h/5 = 2 m changes the IoU of these discs by 0.0045; the outline is
    // within 0.1 m, the 720-gon within 0.0002 m: 0.005 is a bound with margin.
    EXPECT_NEAR(m.iou, analytic, 0.005);
    EXPECT_NEAR(m.area_ratio, 1, 0.005);
    // Against the true disc itself, and against it shifted by one radius (the lens).
    const fp::DepositMetrics same =
        fp::compare_deposits(outline, disc(syn::deposit_x, syn::deposit_y, r), {});
    const fp::DepositMetrics lens =
        fp::compare_deposits(outline, disc(syn::deposit_x + r, syn::deposit_y, r), {});
    std::printf("deposit: IoU with the true disc %.5f, shifted by one radius %.5f (analytic "
                "%.5f)\n",
                same.iou, lens.iou, disc_iou(r, r));
    EXPECT_GT(same.iou, 0.97);
    EXPECT_NEAR(lens.iou, disc_iou(r, r), 0.02);
    // Without a release, runout is the extent along the principal axis: a diameter each.
    EXPECT_NEAR(m.simulated.length, 2 * r, 0.5);
    EXPECT_NEAR(m.observed.length, 2 * r, 0.5);
    EXPECT_NEAR(m.lateral_error, 0, 0.5);

    // Cell scores: the node masks of the two discs. Counting cells of a 17-cell radius disc is
    // exact to about sqrt(perimeter / h) = 10 cells of ~940: 0.03 on the CSI.
    fp::Raster sim_mask = t;
    for (double& v : sim_mask.v) v = v >= threshold ? 1 : 0;
    const fp::Raster obs_mask = fp::rasterize(nr.grid, observed);
    const fp::CellScores s = fp::impact_scores(sim_mask, obs_mask);
    std::printf("cells: hits %zu, misses %zu, false alarms %zu, CSI %.4f\n", s.hits, s.misses,
                s.false_alarms, s.critical_success_index);
    EXPECT_NEAR(s.critical_success_index, analytic, 0.03);
    const double lens_share = analytic * 2 / (1 + analytic); // intersection / disc area
    EXPECT_NEAR(s.hit_rate, lens_share, 0.03);
    EXPECT_NEAR(s.false_alarm_ratio, 1 - lens_share, 0.03);
}

TEST(PostDeposit, RunoutFromTheReleaseAlongTheFlow) {
    // A release square west of a deposit disc: the flow runs east; runout = from the release's
    // rear (x = 0) to the deposit's toe (x = 300 + 50).
    const fp::Polygons deposit = disc(300, 100, 50);
    const std::vector<fp::Point> release = {{0, 90, 0}, {20, 90, 0}, {0, 110, 0}, {20, 110, 0}};
    bool from_release = false;
    const auto d = fp::flow_direction(deposit, release, &from_release);
    EXPECT_TRUE(from_release);
    EXPECT_NEAR(d[0], 1, 1e-9);
    EXPECT_NEAR(d[1], 0, 1e-9);
    const fp::Runout r = fp::runout(deposit, release, d);
    EXPECT_NEAR(r.length, 350, 1e-6);
    EXPECT_NEAR(r.lateral, 100, 1e-3);
}

TEST(PostFields, LabNodesAreRasterisedToTheNearestNodeWithinH) {
    // Basal nodes on a jittered lattice of spacing h = 0.1 m over 1 m x 0.5 m, and one far away.
    frana::io::EnvelopeData env;
    env.spacing = 0.1;
    env.materials = {"water"};
    env.water = {1};
    for (int j = 0; j <= 5; ++j)
        for (int i = 0; i <= 10; ++i)
            env.position.emplace_back(0.1 * i + 0.02 * std::abs(std::sin(i + 3.0 * j)), 0.1 * j,
                                      0.01 * i);
    env.position.emplace_back(3.0, 0.0, 0.0);
    const fp::NodeRaster nr = fp::node_raster(env);
    EXPECT_FALSE(nr.case_grid);
    EXPECT_DOUBLE_EQ(nr.grid.x0, 0.0);
    EXPECT_EQ(nr.grid.nx, 31);
    EXPECT_EQ(nr.grid.ny, 6);
    // Grid node (i, j) takes basal node i + 11 j for i <= 10 (nearest within h), the far node
    // at (30, 0), and none in between.
    for (int j = 0; j <= 5; ++j)
        for (int i = 0; i <= 10; ++i) EXPECT_EQ(nr.node[nr.grid.index(i, j)], i + 11 * j);
    EXPECT_EQ(nr.node[nr.grid.index(30, 0)], 66);
    EXPECT_EQ(nr.node[nr.grid.index(20, 2)], -1);
}
