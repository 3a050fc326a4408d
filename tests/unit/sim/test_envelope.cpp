// Envelopes on basal nodes (sim/Envelope.hpp): the vertical chord through a tet, flow heights
// that integrate to the mesh volume, the water surface, speeds and arrival times over several
// updates, rows that survive the compaction of the cloud, the [gis] grid, and the files.
#include <gtest/gtest.h>

#include "common/test_folder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/Stopwatch.hpp"
#include "core/parallel.hpp"
#include "io/case_toml.hpp"
#include "io/envelope_h5.hpp"
#include "io/envelope_vtu.hpp"
#include "mesh/boundary.hpp"
#include "model/HeightField.hpp"
#include "model/SlidingSurface.hpp"
#include "sim/Envelope.hpp"
#include "sim/initial_state.hpp"
#include "unit/sim/envelope_fixtures.hpp"

namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace fs = frana::sim;
using frana::index_t;
using frana::real;
using frana::Tet;
using frana::Vec3;
using frana::test::Layer;

namespace {

constexpr real eps = std::numeric_limits<real>::epsilon();
constexpr real NaN = std::numeric_limits<real>::quiet_NaN();

index_t sand(int, int, int) {
    return 0;
}
index_t water(int, int, int) {
    return 1;
}

/// Sum over the rows of plan area x flow height of material m.
real integrated_height(const fs::Envelope& e, index_t m) {
    real sum = 0;
    for (index_t b = 0; b < e.rows(); ++b)
        sum += e.data().area[static_cast<std::size_t>(b)] * e.flow_height(b, m);
    return sum;
}

} // namespace

// The unit corner tet: the vertical line through (x, y) runs from z = 0 to 1 - x - y.
TEST(Envelope, VerticalChordOfTheCornerTet) {
    const std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    const Tet t{0, 1, 2, 3};
    real lo = 0, hi = 0;
    ASSERT_TRUE(fs::vertical_chord(x, t, 0.25, 0.125, lo, hi));
    EXPECT_NEAR(lo, 0, eps);
    EXPECT_NEAR(hi, 0.625, 2 * eps);
    EXPECT_FALSE(fs::vertical_chord(x, t, 0.75, 0.5, lo, hi));
    EXPECT_FALSE(fs::vertical_chord(x, t, -0.1, 0.2, lo, hi));
    // The orientation of the tet does not matter.
    ASSERT_TRUE(fs::vertical_chord(x, Tet{1, 0, 2, 3}, 0.25, 0.125, lo, hi));
    EXPECT_NEAR(hi - lo, 0.625, 2 * eps);
}

// A generic tet: the ends of the chord lie on its boundary (smallest barycentric coordinate
// 0) and its midpoint inside; a line outside its shadow misses it.
TEST(Envelope, VerticalChordEndsOnTheBoundaryOfAnyTet) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<real> u(-1, 1);
    int hits = 0;
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<Vec3> x(4);
        for (Vec3& p : x) p = Vec3(u(rng), u(rng), u(rng));
        const Tet t{0, 1, 2, 3};
        Eigen::Matrix4d a;
        for (int c = 0; c < 4; ++c) a.col(c) << x[static_cast<std::size_t>(c)], 1.0;
        if (std::abs(a.determinant()) < 1e-3) continue;
        const auto barycentric = [&](const Vec3& p) {
            Eigen::Vector4d rhs;
            rhs << p, 1.0;
            return Eigen::Vector4d(a.partialPivLu().solve(rhs));
        };
        const real qx = 0.5 * u(rng), qy = 0.5 * u(rng);
        real lo = 0, hi = 0;
        if (!fs::vertical_chord(x, t, qx, qy, lo, hi)) {
            // Missed: no point of the line between the extremes of the tet is inside.
            for (int s = 0; s <= 100; ++s)
                EXPECT_LT(barycentric(Vec3(qx, qy, -1.5 + 0.03 * s)).minCoeff(), 1e-9);
            continue;
        }
        ++hits;
        EXPECT_NEAR(barycentric(Vec3(qx, qy, lo)).minCoeff(), 0, 1e-9);
        EXPECT_NEAR(barycentric(Vec3(qx, qy, hi)).minCoeff(), 0, 1e-9);
        EXPECT_GT(barycentric(Vec3(qx, qy, 0.5 * (lo + hi))).minCoeff(), 0);
    }
    EXPECT_GT(hits, 20);
}

// A uniform layer of thickness T over the basal lattice, its nodes exactly above the basal
// nodes (the vertical line of a basal node then runs along edges and faces shared by several
// tets): the flow height is T at every basal node under the layer, to machine precision, and
// the same with the nodes inside the layer jittered.
TEST(Envelope, UniformLayerGivesItsThicknessAtEveryInteriorNode) {
    for (real jitter : {0.0, 0.2}) {
        Layer layer(6, 5);
        const int k = 3;
        const real dz = layer.h;
        const real T = k * dz;
        (void)layer.block(0, 6, 0, 5, k, dz, sand, jitter);
        fs::Envelope e(layer.cloud, layer.materials, layer.options());
        e.update(0, layer.cloud, layer.mesh);
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 6; ++i) {
                EXPECT_NEAR(e.flow_height(layer.row_of(i, j), 0), T, 8 * eps * T)
                    << "jitter " << jitter << " at " << i << ", " << j;
                EXPECT_EQ(e.flow_height(layer.row_of(i, j), 1), 0);
            }
        // The last column and row of nodes are on the layer's far sides: a line on the
        // boundary counts for the side it is moved to, +x and +y here (outside).
        EXPECT_EQ(e.flow_height(layer.row_of(6, 2), 0), 0);
        EXPECT_EQ(e.flow_height(layer.row_of(3, 5), 0), 0);
    }
}

// Integrated over the plan area, each material's flow height is its mesh volume: two blocks
// of different materials and thicknesses, jittered inside, beside a gap, and a block of mixed
// materials whose total is checked (a tet's volume shared among its moving nodes' materials).
TEST(Envelope, IntegratedFlowHeightIsTheMeshVolume) {
    Layer layer(12, 4);
    (void)layer.block(0, 4, 0, 3, 3, layer.h, sand, 0.2, 1);
    (void)layer.block(5, 8, 0, 3, 2, layer.h, water, 0.2, 2);
    fs::Envelope e(layer.cloud, layer.materials, layer.options());
    e.update(0, layer.cloud, layer.mesh);
    const std::vector<real> v = fm::kept_volume_by_material(layer.mesh, layer.cloud, 2);
    const real h = layer.h;
    ASSERT_NEAR(v[0], 4 * 3 * 3 * h * h * h, 1e-14);
    ASSERT_NEAR(v[1], 3 * 3 * 2 * h * h * h, 1e-14);
    for (index_t m = 0; m < 2; ++m)
        EXPECT_NEAR(integrated_height(e, m), v[static_cast<std::size_t>(m)],
                    1e-10 * v[static_cast<std::size_t>(m)])
            << m;

    // A third block of mixed materials: the sum over materials.
    (void)layer.block(
        9, 12, 1, 4, 2, 0.75 * h,
        [](int i, int j, int l) { return static_cast<index_t>((i + 2 * j + l) % 2); }, 0.15, 3);
    fs::Envelope mixed(layer.cloud, layer.materials, layer.options());
    mixed.update(0, layer.cloud, layer.mesh);
    const std::vector<real> w = fm::kept_volume_by_material(layer.mesh, layer.cloud, 2);
    const real total = w[0] + w[1];
    EXPECT_NEAR(integrated_height(mixed, 0) + integrated_height(mixed, 1), total, 1e-10 * total);
    EXPECT_GT(w[0], v[0]); // the mixed block did add both materials
    EXPECT_GT(w[1], v[1]);
}

// Water: the surface, wetted flag, initial elevation and still-water level; the maxima keep
// the highest state, flow_height is the last one; speed is the fastest node above.
TEST(Envelope, MaximaOverUpdatesOfARisingAndFallingWaterLayer) {
    Layer layer(4, 4);
    const real h = layer.h;
    const auto node = layer.block(0, 4, 0, 4, 2, h, water);
    std::vector<index_t> top;
    for (const auto& column : node)
        for (const auto& n : column) top.push_back(n.back());
    fs::Envelope e(layer.cloud, layer.materials, layer.options());
    const auto set_top = [&](real z, const Vec3& v) {
        for (index_t i : top) {
            layer.cloud.position()[i].z() = z;
            layer.cloud.velocity()[i] = v;
        }
    };
    e.update(0, layer.cloud, layer.mesh);
    const index_t inside = layer.row_of(2, 1), outside = layer.row_of(4, 2);
    const auto& d = e.data();
    const auto at = [](const std::vector<real>& a, index_t b) {
        return a[static_cast<std::size_t>(b)];
    };
    EXPECT_NEAR(at(d.initial_water_elevation, inside), 2 * h, 4 * eps);
    EXPECT_TRUE(std::isnan(at(d.initial_water_elevation, outside)));
    EXPECT_NEAR(d.still_water_level, 2 * h, 4 * eps);
    EXPECT_EQ(d.wetted[static_cast<std::size_t>(inside)], 1);
    EXPECT_EQ(d.wetted[static_cast<std::size_t>(outside)], 0);
    EXPECT_EQ(at(d.arrival_time, 2 * inside + 1), 0);
    EXPECT_TRUE(std::isnan(at(d.arrival_time, 2 * inside)));

    set_top(3 * h, Vec3(0, 0, -3));
    e.update(0.5, layer.cloud, layer.mesh);
    set_top(1.5 * h, Vec3(0, 0.5, 0));
    e.update(1.0, layer.cloud, layer.mesh);
    EXPECT_NEAR(e.flow_height(inside, 1), 1.5 * h, 4 * eps);
    EXPECT_NEAR(at(d.max_flow_height, 2 * inside + 1), 3 * h, 4 * eps);
    EXPECT_NEAR(at(d.max_surface_elevation, inside), 3 * h, 4 * eps);
    EXPECT_TRUE(std::isnan(at(d.max_surface_elevation, outside)));
    EXPECT_NEAR(at(d.initial_water_elevation, inside), 2 * h, 4 * eps); // not the later ones
    EXPECT_NEAR(d.still_water_level, 2 * h, 4 * eps);
    EXPECT_EQ(at(d.max_speed, inside), 3);
    EXPECT_EQ(at(d.max_speed, outside), 0);
    EXPECT_EQ(d.time, 1.0);
}

// Arrival is the first update with a height above 0.1 h; a thinner film wets but has not
// arrived.
TEST(Envelope, ArrivalNeedsTheThreshold) {
    Layer layer(3, 3);
    fs::Envelope e(layer.cloud, layer.materials, layer.options());
    EXPECT_EQ(e.data().arrival_threshold, 0.1 * layer.h);
    e.update(0, layer.cloud, layer.mesh);                // nothing yet
    EXPECT_TRUE(std::isnan(e.data().still_water_level)); // water declared, none there
    const auto node = layer.block(0, 3, 0, 3, 1, 0.05 * layer.h, water);
    e.update(0.25, layer.cloud, layer.mesh);
    const index_t b = layer.row_of(1, 1);
    EXPECT_NEAR(e.flow_height(b, 1), 0.05 * layer.h, 1e-15);
    EXPECT_EQ(e.data().wetted[static_cast<std::size_t>(b)], 1);
    EXPECT_TRUE(std::isnan(e.data().arrival_time[static_cast<std::size_t>(2 * b + 1)]));
    for (const auto& column : node)
        for (const auto& n : column) layer.cloud.position()[n.back()].z() = 0.5 * layer.h;
    e.update(0.5, layer.cloud, layer.mesh);
    EXPECT_EQ(e.data().arrival_time[static_cast<std::size_t>(2 * b + 1)], 0.5);
    e.update(0.75, layer.cloud, layer.mesh);
    EXPECT_EQ(e.data().arrival_time[static_cast<std::size_t>(2 * b + 1)], 0.5);
}

// The cloud is compacted by ParticleCloud::remove: rows follow their basal nodes through the
// old -> new map, or find them again by themselves, and the heights are those of the
// uncompacted cloud.
TEST(Envelope, RowsSurviveTheCompactionOfTheCloud) {
    for (int way = 0; way < 3; ++way) {
        Layer layer(4, 3, true);
        (void)layer.block(0, 4, 0, 3, 2, layer.h, sand, 0.2);
        fs::Envelope e(layer.cloud, layer.materials, layer.options());
        e.update(0, layer.cloud, layer.mesh);
        std::vector<real> before;
        for (index_t b = 0; b < e.rows(); ++b) before.push_back(e.flow_height(b, 0));

        // Remove the moving nodes in front of the basal ones; renumber the tets.
        std::vector<char> remove(static_cast<std::size_t>(layer.cloud.size()), 0);
        for (int k = 0; k < 7; ++k) remove[static_cast<std::size_t>(k)] = 1;
        const std::vector<index_t> map = layer.cloud.remove(remove);
        for (Tet& t : layer.mesh.tets)
            for (index_t& v : t) v = map[static_cast<std::size_t>(v)];
        if (way == 0) e.remap(map);
        if (way == 1) e.reindex(layer.cloud);
        e.update(1, layer.cloud, layer.mesh); // way 2: the update finds them
        for (index_t b = 0; b < e.rows(); ++b) {
            EXPECT_EQ(e.flow_height(b, 0), before[static_cast<std::size_t>(b)]) << way;
            EXPECT_EQ(layer.cloud.position()[e.nodes()[static_cast<std::size_t>(b)]],
                      e.data().position[static_cast<std::size_t>(b)]);
        }
    }
    // A basal node gone is a logic error, not a silent shift of the rows.
    Layer layer(2, 2);
    fs::Envelope e(layer.cloud, layer.materials, layer.options());
    std::vector<char> remove(static_cast<std::size_t>(layer.cloud.size()), 0);
    remove[3] = 1;
    const std::vector<index_t> map = layer.cloud.remove(remove);
    fs::Envelope copy = e;
    EXPECT_THROW(e.remap(map), std::logic_error);
    EXPECT_THROW(copy.reindex(layer.cloud), std::logic_error);
}

// Basal nodes sampled from a height field on its grid get their grid node (i, j); a node off
// the grid leaves the envelope without a grid.
TEST(Envelope, GisRowsGetTheirGridNode) {
    const real h = 0.5;
    const frana::index_t nx = 5, ny = 4;
    std::vector<real> z;
    for (index_t j = 0; j < ny; ++j)
        for (index_t i = 0; i < nx; ++i) z.push_back(100 + 0.3 * i - 0.1 * j);
    auto field = std::make_shared<const fmo::HeightField>(1000.25, -7.5, h, nx, ny, z);
    fmo::SlidingSurface surface;
    surface.geometry = fmo::HeightFieldSurface{field, {}};
    fmo::ParticleCloud cloud;
    ASSERT_EQ(fmo::sample_sliding_surface(surface, h, 0, cloud), nx * ny);
    fmo::MaterialTable materials;
    materials.add({.name = "rock", .density = 2500, .viscosity = 1});
    fs::EnvelopeOptions o;
    o.spacing = h;
    o.grid = field.get();
    o.still_water_level = 101.5;
    const fs::Envelope e(cloud, materials, o);
    ASSERT_TRUE(e.data().grid.has_value());
    const auto& g = *e.data().grid;
    EXPECT_EQ(g.nx, nx);
    EXPECT_EQ(g.spacing, h);
    for (index_t b = 0; b < e.rows(); ++b) {
        const auto& ij = g.ij[static_cast<std::size_t>(b)];
        const Vec3& p = e.data().position[static_cast<std::size_t>(b)];
        EXPECT_EQ(p.x(), g.x0 + static_cast<real>(ij[0]) * h);
        EXPECT_EQ(p.y(), g.y0 + static_cast<real>(ij[1]) * h);
    }
    // No water material: no still-water level, whatever the options say.
    EXPECT_TRUE(std::isnan(e.data().still_water_level));

    fmo::NodeInit off;
    off.position = Vec3(1000.25 + 0.3, -7.5, 100);
    off.flags = fmo::NodeFlag::basal;
    cloud.add(off);
    EXPECT_FALSE(fs::Envelope(cloud, materials, o).data().grid.has_value());
}

// The state a checkpoint carries: restoring it into a new envelope on the same rows and
// continuing gives what the unbroken envelope gives.
TEST(Envelope, RestoredStateContinuesTheMaxima) {
    Layer layer(4, 4);
    const auto node = layer.block(0, 4, 0, 4, 2, layer.h, water, 0.1);
    const auto set_top = [&](real z) {
        for (const auto& column : node)
            for (const auto& n : column) layer.cloud.position()[n.back()].z() = z;
    };
    fs::Envelope unbroken(layer.cloud, layer.materials, layer.options());
    unbroken.update(0, layer.cloud, layer.mesh);
    set_top(4 * layer.h);
    unbroken.update(0.1, layer.cloud, layer.mesh);
    const fs::EnvelopeState saved = unbroken.state();
    set_top(1.5 * layer.h);
    unbroken.update(0.2, layer.cloud, layer.mesh);

    fs::Envelope resumed(layer.cloud, layer.materials, layer.options());
    resumed.restore(saved);
    EXPECT_TRUE(resumed.started());
    resumed.update(0.2, layer.cloud, layer.mesh);
    const auto& a = unbroken.data();
    const auto& b = resumed.data();
    EXPECT_EQ(a.max_flow_height, b.max_flow_height);
    EXPECT_EQ(a.flow_height, b.flow_height);
    EXPECT_EQ(a.max_speed, b.max_speed);
    EXPECT_EQ(a.wetted, b.wetted);
    EXPECT_EQ(a.still_water_level, b.still_water_level);
    for (std::size_t i = 0; i < a.arrival_time.size(); ++i)
        EXPECT_TRUE(a.arrival_time[i] == b.arrival_time[i] ||
                    (std::isnan(a.arrival_time[i]) && std::isnan(b.arrival_time[i])));
    for (std::size_t i = 0; i < a.max_surface_elevation.size(); ++i) {
        EXPECT_TRUE(
            a.max_surface_elevation[i] == b.max_surface_elevation[i] ||
            (std::isnan(a.max_surface_elevation[i]) && std::isnan(b.max_surface_elevation[i])));
        EXPECT_TRUE(
            a.initial_water_elevation[i] == b.initial_water_elevation[i] ||
            (std::isnan(a.initial_water_elevation[i]) && std::isnan(b.initial_water_elevation[i])));
    }
    fs::EnvelopeState wrong = saved;
    wrong.max_speed.pop_back();
    EXPECT_THROW(resumed.restore(wrong), std::invalid_argument);
}

class EnvelopeFiles : public frana::test::TestFolder {};

// envelope.vtu: a vertex per basal node with every envelope array; envelope.h5 through the
// io writer reads back the same arrays.
TEST_F(EnvelopeFiles, VtuAndH5HoldEveryArray) {
    Layer layer(3, 2);
    (void)layer.block(0, 2, 0, 2, 2, layer.h, water);
    fs::Envelope e(layer.cloud, layer.materials, layer.options());
    e.update(0.0, layer.cloud, layer.mesh);
    e.update(0.5, layer.cloud, layer.mesh);
    const auto vtu = dir_ / "envelope.vtu";
    frana::io::write_envelope_vtu(vtu, e.data());
    const frana::io::EnvelopeVtuContents c = frana::io::read_envelope_vtu(vtu);
    ASSERT_EQ(c.points.size(), static_cast<std::size_t>(e.rows()));
    EXPECT_EQ(c.vertices, e.rows());
    for (const char* name :
         {"normal", "area", "surface", "initial_water_elevation", "max_surface_elevation",
          "max_speed", "wetted", "max_flow_height.sand", "flow_height.water", "arrival_time.water"})
        EXPECT_TRUE(c.point_arrays.contains(name)) << name;
    const index_t b = layer.row_of(1, 1);
    EXPECT_EQ(c.points[static_cast<std::size_t>(b)],
              e.data().position[static_cast<std::size_t>(b)]);
    EXPECT_EQ(c.point_arrays.at("max_flow_height.water")[static_cast<std::size_t>(b)],
              e.data().max_flow_height[static_cast<std::size_t>(2 * b + 1)]);
    EXPECT_NEAR(c.point_arrays.at("max_flow_height.water")[static_cast<std::size_t>(b)],
                2 * layer.h, 4 * eps);
    EXPECT_EQ(c.field_arrays.at("time").front(), 0.5);
    EXPECT_NEAR(c.field_arrays.at("still_water_level").front(), 2 * layer.h, 4 * eps);

    const auto h5 = dir_ / "envelope.h5";
    frana::io::write_envelope(h5, e.data());
    const frana::io::EnvelopeData r = frana::io::read_envelope(h5);
    EXPECT_EQ(r.materials, e.data().materials);
    EXPECT_EQ(r.water, (std::vector<std::uint8_t>{0, 1}));
    EXPECT_EQ(r.max_flow_height, e.data().max_flow_height);
    EXPECT_EQ(r.wetted, e.data().wetted);
    EXPECT_EQ(r.spacing, layer.h);
}

// A measurement, not a test (run it with --gtest_also_run_disabled_tests): the cost of one
// envelope update on a water column of about 100k nodes standing on a basal floor, at the
// thread counts 1 and 2. Prints microseconds per update; asserts nothing about time.
TEST(Envelope, DISABLED_CostOfAnUpdateOnA100kNodeColumn) {
    const char* text = R"(
[case]
name = "envelope_cost"
[numerics]
spacing = 0.01
[[material]]
name = "water"
model = "newtonian"
density = 1000
viscosity = 1e-3
water = true
[[block]]
material = "water"
box = [[0, 0, 0], [0.35, 0.35, 0.8]]
[[basal]]
plane = {point = [0, 0, 0], normal = [0, 0, 1]}
extent = [[0, 0], [1.6, 0.35]]
slip = [{material = "water", h_slip = 0, friction_angle = 0}]
)";
    for (int threads : {1, 2}) {
        const frana::ThreadLimit limit(threads);
        frana::sim::InitialState s =
            frana::sim::build_initial_state(frana::io::parse_case(text, "cost.toml"), threads);
        fs::EnvelopeOptions o;
        o.spacing = s.spec.numerics.spacing;
        fs::Envelope e(s.cloud, s.spec.materials, o);
        const int updates = 20;
        const std::clock_t cpu = std::clock();
        double fastest = 1e30;
        for (int k = 0; k < updates; ++k) {
            const frana::Stopwatch clock;
            e.update(0.01 * k, s.cloud, s.mesher.mesh());
            fastest = std::min(fastest, clock.seconds());
        }
        const double cpu_us =
            1e6 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC / updates;
        const frana::Stopwatch remesh;
        (void)s.mesher.remesh(s.cloud, s.solids); // for scale: the tessellation of a step
        const double remesh_us = 1e6 * remesh.seconds();
        const real v = fm::kept_volume_by_material(s.mesher.mesh(), s.cloud, 1)[0];
        std::printf("envelope update: %d nodes (%d basal), %zu kept tets, %d threads: %.0f us per "
                    "update, fastest %.0f us (%.0f us of CPU; a remesh: %.0f us); plan integral of "
                    "the height / mesh volume - 1 = %.3g\n",
                    s.cloud.size(), e.rows(), s.mesher.mesh().kept.size(), threads,
                    1e6 * e.timings().seconds / e.timings().updates, 1e6 * fastest, cpu_us,
                    remesh_us, integrated_height(e, 0) / v - 1);
    }
}
