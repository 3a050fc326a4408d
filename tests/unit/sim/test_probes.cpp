// Probes on meshed blocks whose answers are known (front, gauge, volume, kinetic energy,
// centroid), the probes.csv format, and the min / max / final summary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "../mesh/fixtures.hpp"
#include "common/tolerances.hpp"
#include "mesh/boundary.hpp"
#include "sim/Probes.hpp"

namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace fs = frana::sim;
namespace ft = frana::test;
using frana::index_t;
using frana::real;
using frana::Vec3;

namespace {

constexpr real NaN = std::numeric_limits<real>::quiet_NaN();

fmo::ProbeSpec probe(std::string name, fmo::ProbeKind kind, index_t material = 0) {
    fmo::ProbeSpec p;
    p.name = std::move(name);
    p.kind = kind;
    p.material = material;
    return p;
}

/// Two meshed boxes: sand (material 0) [0.1, 0.5] x [0.2, 0.6] x [0.3, 0.9] and, apart from it,
/// water (material 1) [1, 1.2] x [0, 0.2] x [0, 1.5]; plus one sand particle far away, in no
/// tet (isolated), that no probe of the sand may see.
struct Blocks {
    real h = 0.05;
    Vec3 lo{0.1, 0.2, 0.3}, hi{0.5, 0.6, 0.9};
    fmo::MaterialTable materials;
    fmo::ParticleCloud cloud;
    fm::Mesher mesher{ft::mesher_params(h)};
    index_t stray = 0;
    Blocks() {
        materials.add({.name = "sand", .density = 1500, .viscosity = 1});
        materials.add({.name = "water", .density = 1000, .viscosity = 1e-3});
        ft::add_points(cloud, fmo::block_points(ft::box_block(lo, hi), h), 0);
        ft::add_points(cloud,
                       fmo::block_points(ft::box_block(Vec3(1, 0, 0), Vec3(1.2, 0.2, 1.5)), h), 1);
        fmo::NodeInit droplet;
        droplet.position = Vec3(5, 0.4, 3);
        droplet.material = 0;
        stray = cloud.add(droplet);
        (void)mesher.remesh(cloud, fmo::Solids{});
    }
    [[nodiscard]] real volume() const { return (hi - lo).prod(); }
    [[nodiscard]] Vec3 centre() const { return 0.5 * (lo + hi); }
    std::span<const real> sample(fs::ProbeSet& probes, real time = 0) {
        return probes.sample(time, cloud, mesher.mesh(), materials, {});
    }
};

} // namespace

TEST(Probes, ColumnsAreNamedAfterTheProbes) {
    fmo::MaterialTable materials;
    materials.add({.name = "water"});
    std::vector<fmo::ProbeSpec> specs{probe("front", fmo::ProbeKind::front),
                                      probe("g1", fmo::ProbeKind::gauge),
                                      probe("F", fmo::ProbeKind::force, frana::invalid_index),
                                      probe("V", fmo::ProbeKind::volume),
                                      probe("E", fmo::ProbeKind::kinetic),
                                      probe("c", fmo::ProbeKind::centroid)};
    specs[2].wall = 0;
    const fs::ProbeSet probes(specs, materials);
    EXPECT_EQ(probes.columns(), (std::vector<std::string>{"front", "g1", "F.x", "F.y", "F.z", "V",
                                                          "E", "c.x", "c.y", "c.z"}));
    EXPECT_EQ(probes.header(), "time,front,g1,F.x,F.y,F.z,V,E,c.x,c.y,c.z");
    EXPECT_TRUE(probes.needs_wall_forces());
    EXPECT_FALSE(fs::ProbeSet({probe("V", fmo::ProbeKind::volume)}, materials).needs_wall_forces());
    EXPECT_TRUE(fs::ProbeSet().empty());
    EXPECT_THROW((void)fs::ProbeSet({probe("V", fmo::ProbeKind::volume, 1)}, materials),
                 std::invalid_argument);
}

TEST(Probes, FrontIsTheExtremeCoordinateOfTheMaterialsMeshedNodes) {
    Blocks b;
    ASSERT_TRUE(b.cloud.has(b.stray, fmo::NodeFlag::isolated));
    // The exact extremes of the sand's lattice (the seeding's own round-off included).
    Vec3 max = Vec3::Constant(-1e300), min = Vec3::Constant(1e300);
    for (index_t i = 0; i < b.cloud.size(); ++i)
        if (b.cloud.material()[i] == 0 && i != b.stray) {
            max = max.cwiseMax(b.cloud.position()[i]);
            min = min.cwiseMin(b.cloud.position()[i]);
        }
    std::vector<fmo::ProbeSpec> specs;
    for (int axis = 0; axis < 3; ++axis)
        for (bool minimum : {false, true}) {
            auto p = probe(fmt::format("f{}{}", axis, minimum), fmo::ProbeKind::front);
            p.axis = axis;
            p.minimum = minimum;
            specs.push_back(p);
        }
    specs.push_back(probe("water", fmo::ProbeKind::front, 1));
    fs::ProbeSet probes(specs, b.materials);
    const auto row = b.sample(probes);
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(row[2 * axis], max[axis]) << axis;
        EXPECT_EQ(row[2 * axis + 1], min[axis]) << axis;
        EXPECT_NEAR(row[2 * axis], b.hi[axis], ft::geometry_eps);
        EXPECT_NEAR(row[2 * axis + 1], b.lo[axis], ft::geometry_eps);
    }
    EXPECT_NEAR(row[6], 1.2, ft::geometry_eps);
}

TEST(Probes, FrontOfAMaterialWithoutMeshedNodesIsNan) {
    Blocks b;
    fmo::MaterialTable materials = b.materials;
    materials.add({.name = "mud", .density = 1800, .viscosity = 10});
    fs::ProbeSet probes({probe("mud", fmo::ProbeKind::front, 2)}, materials);
    EXPECT_TRUE(std::isnan(probes.sample(0, b.cloud, b.mesher.mesh(), materials, {})[0]));
}

TEST(Probes, GaugeIsTheTopOfTheMaterialNearThePointOrNan) {
    Blocks b;
    auto inside = probe("inside", fmo::ProbeKind::gauge);
    inside.point = {0.3, 0.4};
    inside.radius = 2 * b.h;
    auto edge = inside; // within the radius of the block's edge only
    edge.name = "edge";
    edge.point = {0.5 + 1.5 * b.h, 0.4};
    auto outside = inside; // above the stray droplet only, which is isolated
    outside.name = "outside";
    outside.point = {5, 0.4};
    auto water = inside;
    water.name = "water";
    water.material = 1;
    water.point = {1.1, 0.1};
    fs::ProbeSet probes({inside, edge, outside, water}, b.materials);
    const auto row = b.sample(probes);
    EXPECT_NEAR(row[0], b.hi.z(), ft::geometry_eps);
    EXPECT_NEAR(row[1], b.hi.z(), ft::geometry_eps);
    EXPECT_TRUE(std::isnan(row[2]));
    EXPECT_NEAR(row[3], 1.5, ft::geometry_eps);
}

TEST(Probes, VolumeKineticEnergyAndCentroidOfABlock) {
    Blocks b;
    const Vec3 U(0.3, -0.4, 1.2);
    for (index_t i = 0; i < b.cloud.size(); ++i)
        if (b.cloud.material()[i] == 0) b.cloud.velocity()[i] = U;
    b.cloud.velocity()[b.stray] = Vec3(100, 0, 0); // isolated: no nodal volume, no energy
    fs::ProbeSet probes({probe("V", fmo::ProbeKind::volume), probe("E", fmo::ProbeKind::kinetic),
                         probe("c", fmo::ProbeKind::centroid),
                         probe("Vw", fmo::ProbeKind::volume, 1),
                         probe("Ew", fmo::ProbeKind::kinetic, 1)},
                        b.materials);
    const auto row = b.sample(probes);
    // The lattice's tets fill the box exactly, and the nodal volumes are quarters of them.
    EXPECT_NEAR(row[0], b.volume(), ft::volume_roundoff);
    EXPECT_NEAR(row[1], 0.5 * 1500 * b.volume() * U.squaredNorm(),
                ft::volume_roundoff * 1500 * U.squaredNorm());
    // sum V_i x_i over the nodes = sum over tets of |V_e| times their centroid: the box's.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(row[2 + k], b.centre()[k], ft::geometry_eps);
    EXPECT_NEAR(row[5], 0.2 * 0.2 * 1.5, ft::volume_roundoff);
    EXPECT_EQ(row[6], 0.0); // the water is at rest
}

TEST(Probes, ForceColumnsAreTheWallsForce) {
    fmo::MaterialTable materials;
    materials.add({.name = "water"});
    auto f = probe("F", fmo::ProbeKind::force, frana::invalid_index);
    f.wall = 1;
    fs::ProbeSet probes({f}, materials);
    const std::vector<Vec3> forces{Vec3(1, 2, 3), Vec3(-4, 5.5, -6e3)};
    const auto row = probes.sample(0, fmo::ParticleCloud{}, fm::TetMesh{}, materials, forces);
    ASSERT_EQ(row.size(), 3u);
    EXPECT_EQ(row[0], -4.0);
    EXPECT_EQ(row[1], 5.5);
    EXPECT_EQ(row[2], -6e3);
    EXPECT_THROW((void)probes.sample(0, fmo::ParticleCloud{}, fm::TetMesh{}, materials,
                                     std::span<const Vec3>(forces).first(1)),
                 std::invalid_argument);
}

TEST(Probes, CsvRowsHaveTheTimeFirstFullPrecisionAndNan) {
    fmo::MaterialTable materials;
    materials.add({.name = "water"});
    auto f = probe("F", fmo::ProbeKind::force, frana::invalid_index);
    f.wall = 0;
    fs::ProbeSet probes({f, probe("g", fmo::ProbeKind::gauge)}, materials);
    const real third = 1.0 / 3.0, tiny = 1.2345678901234567e-20;
    const std::vector<Vec3> forces{Vec3(third, -2.5e7, tiny)};
    probes.sample(0.1 + 0.2, fmo::ParticleCloud{}, fm::TetMesh{}, materials, forces);
    std::ostringstream csv;
    probes.write_header(csv);
    probes.write_row(csv);
    // The shortest form that reads back to the same double: 0.1 + 0.2 is not 0.3.
    EXPECT_EQ(csv.str(), "time,F.x,F.y,F.z,g\n"
                         "0.30000000000000004,0.3333333333333333,-25000000,"
                         "1.2345678901234567e-20,nan\n");
    // Every value reads back exactly.
    std::istringstream in(probes.row());
    std::string cell;
    std::vector<real> values;
    while (std::getline(in, cell, ',')) values.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(values.size(), 5u);
    EXPECT_EQ(values[0], 0.1 + 0.2);
    EXPECT_EQ(values[1], third);
    EXPECT_EQ(values[3], tiny);
    EXPECT_TRUE(std::isnan(values[4]));
    // A negative NaN is written "nan" too.
    const std::vector<Vec3> negative_nan{Vec3(-NaN, 0, 0)};
    probes.sample(1, fmo::ParticleCloud{}, fm::TetMesh{}, materials, negative_nan);
    EXPECT_EQ(probes.row(), "1,nan,0,0,nan");
}

TEST(Probes, SummaryKeepsMinMaxIgnoringNanAndTheFinalValue) {
    fmo::MaterialTable materials;
    materials.add({.name = "water"});
    auto f = probe("F", fmo::ProbeKind::force, frana::invalid_index);
    f.wall = 0;
    fs::ProbeSet probes({f}, materials);
    for (const auto& s : probes.summary()) {
        EXPECT_TRUE(std::isnan(s.min) && std::isnan(s.max) && std::isnan(s.final)) << s.column;
    }
    // x: finite throughout; y: NaN in the middle and at the end; z: NaN always.
    const Vec3 samples[] = {Vec3(1, NaN, NaN), Vec3(-2, 4, NaN), Vec3(3, NaN, NaN),
                            Vec3(0.5, -1, NaN), Vec3(2, NaN, NaN)};
    real t = 0;
    for (const Vec3& v : samples) {
        const std::vector<Vec3> forces{v};
        probes.sample(t += 0.1, fmo::ParticleCloud{}, fm::TetMesh{}, materials, forces);
    }
    EXPECT_EQ(probes.samples(), 5);
    EXPECT_DOUBLE_EQ(probes.last_time(), 0.5);
    const auto s = probes.summary();
    ASSERT_EQ(s.size(), 3u);
    EXPECT_EQ(s[0].column, "F.x");
    EXPECT_EQ(s[0].min, -2.0);
    EXPECT_EQ(s[0].max, 3.0);
    EXPECT_EQ(s[0].final, 2.0);
    EXPECT_EQ(s[1].column, "F.y");
    EXPECT_EQ(s[1].min, -1.0);
    EXPECT_EQ(s[1].max, 4.0);
    EXPECT_TRUE(std::isnan(s[1].final));
    EXPECT_EQ(s[2].column, "F.z");
    EXPECT_TRUE(std::isnan(s[2].min));
    EXPECT_TRUE(std::isnan(s[2].max));
    EXPECT_TRUE(std::isnan(s[2].final));
}

TEST(Probes, FromACaseSpec) {
    fmo::CaseSpec spec;
    spec.materials.add({.name = "water"});
    spec.probes.push_back(probe("c", fmo::ProbeKind::centroid));
    const fs::ProbeSet probes(spec);
    EXPECT_EQ(probes.header(), "time,c.x,c.y,c.z");
    EXPECT_EQ(probes.probes().size(), 1u);
}

// Run-up: the highest basal node within `width` of the segment whose water height is > 0.
// Basal nodes on a slope z = x / 2 in two rows, y = 0 and y = 0.3; a small water tet stands
// over the nodes x <= 0.6 of the first row and over every node of the second.
TEST(Probes, RunupIsTheHighestWettedBasalNodeNearTheLine) {
    fmo::MaterialTable materials;
    materials.add({.name = "sand", .density = 1500, .viscosity = 1});
    fmo::Material w{.name = "water", .density = 1000, .viscosity = 1e-3};
    w.water = true;
    materials.add(w);
    fmo::ParticleCloud cloud;
    fm::TetMesh mesh;
    for (real y : {0.0, 0.3})
        for (int i = 0; i <= 10; ++i) {
            const real x = 0.1 * i;
            fmo::NodeInit basal;
            basal.position = Vec3(x, y, 0.5 * x);
            basal.flags = fmo::NodeFlag::basal;
            basal.normal = Vec3(0, 0, 1);
            basal.area = 0.01;
            cloud.add(basal);
            if (y == 0 && x > 0.65) continue;
            const Vec3 b(x, y, 0.5 * x);
            frana::Tet t{};
            const Vec3 corners[4] = {b + Vec3(-0.01, -0.01, 0.001), b + Vec3(0.02, -0.01, 0.001),
                                     b + Vec3(-0.01, 0.02, 0.001), b + Vec3(0, 0, 0.05)};
            for (int k = 0; k < 4; ++k) {
                fmo::NodeInit n;
                n.position = corners[k];
                n.material = 1;
                t[static_cast<std::size_t>(k)] = cloud.add(n);
            }
            mesh.kept.push_back(static_cast<index_t>(mesh.tets.size()));
            mesh.tets.push_back(t);
        }
    fs::EnvelopeOptions o;
    o.spacing = 0.1;
    fs::Envelope envelope(cloud, materials, o);
    envelope.update(0, cloud, mesh);

    const auto runup = [](std::string name, std::array<std::array<real, 2>, 2> line, real width,
                          index_t material = 1) {
        auto p = probe(std::move(name), fmo::ProbeKind::runup, material);
        p.line = line;
        p.width = width;
        return p;
    };
    fs::ProbeSet probes(
        {runup("first", {{{0, 0}, {1, 0}}}, 0.05), runup("second", {{{0, 0.26}, {1, 0.26}}}, 0.05),
         runup("narrow", {{{0, 0.26}, {1, 0.26}}}, 0.03),
         runup("short", {{{0, 0}, {0.2, 0}}}, 0.05), runup("point", {{{0.5, 0}, {0.5, 0}}}, 0.05),
         runup("sand", {{{0, 0}, {1, 0}}}, 0.05, 0), runup("away", {{{5, 5}, {6, 5}}}, 0.05)},
        materials);
    const auto row = probes.sample(0, cloud, mesh, materials, {}, &envelope);
    EXPECT_DOUBLE_EQ(row[0], 0.3);   // x = 0.6, the last wetted node of the first row
    EXPECT_DOUBLE_EQ(row[1], 0.5);   // the whole second row is wet, 0.04 from the line
    EXPECT_TRUE(std::isnan(row[2])); // ... but not within 0.03
    EXPECT_DOUBLE_EQ(row[3], 0.1);   // x <= 0.25 along the short segment
    EXPECT_DOUBLE_EQ(row[4], 0.25);  // a degenerate segment is a point
    EXPECT_TRUE(std::isnan(row[5])); // no sand anywhere
    EXPECT_TRUE(std::isnan(row[6]));
    EXPECT_NE(probes.row().find(",nan,"), std::string::npos); // NaN as for the other probes
    // Without an envelope (a case without basal nodes) every run-up is NaN.
    const auto none = probes.sample(0, cloud, mesh, materials, {});
    EXPECT_TRUE(std::isnan(none[0]));
}
