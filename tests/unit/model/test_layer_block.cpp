// Layer blocks (model::Layer, `layer = {plane, extent, thickness}`): a box in a plane's own
// frame; its lattice, seeded on an inclined sliding surface as a bed one node layer thick; the
// case-file keys and their errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <variant>

#include "common/case_builder.hpp"
#include "common/error_message.hpp"
#include "core/error.hpp"
#include "io/case_toml.hpp"
#include "model/SlidingSurface.hpp"
#include "model/seeding.hpp"

namespace fmo = frana::model;
namespace fi = frana::io;
using frana::index_t;
using frana::real;
using frana::Vec3;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

/// A plane inclined by theta degrees about the y axis, descending along +x.
Vec3 inclined_normal(real theta) {
    const real t = theta * std::numbers::pi / 180;
    return {std::sin(t), 0, std::cos(t)};
}

fmo::Layer layer_on(const Vec3& normal, real a0, real a1, real b0, real b1, real thickness) {
    fmo::Layer l;
    l.point = Vec3(0.1, 0.2, 0.3);
    l.normal = normal;
    l.lo = {a0, b0};
    l.hi = {a1, b1};
    l.thickness = thickness;
    return l;
}

TEST(LayerShape, IsABoxInThePlanesFrame) {
    const Vec3 n = inclined_normal(40);
    const fmo::Layer l = layer_on(n, -0.5, 0.3, -0.1, 0.1, 0.005);
    Vec3 t1, t2;
    fmo::tangent_frame(n, t1, t2);
    // t1 runs down the slope (x up, z down), t2 is y.
    EXPECT_GT(t1.x(), 0);
    EXPECT_LT(t1.z(), 0);
    EXPECT_NEAR(t2.y(), 1, 1e-15);
    EXPECT_NEAR(fmo::volume(fmo::Shape{l}), 0.8 * 0.2 * 0.005, 1e-15);
    const Vec3 inside = l.at(0.2, -0.05, 0.004);
    EXPECT_TRUE(fmo::contains(fmo::Shape{l}, inside));
    EXPECT_NEAR((l.local(inside) - Vec3(0.2, -0.05, 0.004)).norm(), 0, 1e-15);
    EXPECT_FALSE(l.contains(l.at(0.2, -0.05, 0.006)));  // above it
    EXPECT_FALSE(l.contains(l.at(0.2, -0.05, -0.001))); // below the plane
    EXPECT_FALSE(l.contains(l.at(0.31, 0, 0.002)));     // beyond its extent along the slope
    EXPECT_FALSE(l.contains(l.at(0, 0.11, 0.002)));     // and across it
    EXPECT_TRUE(l.contains(l.at(0.31, 0, 0.002), 0.02));
    // The bounding box holds the eight corners and no more.
    const fmo::Box b = fmo::bounding_box(fmo::Shape{l});
    for (int i = 0; i < 8; ++i) {
        const Vec3 c = l.at(i & 1 ? 0.3 : -0.5, i & 2 ? 0.1 : -0.1, i & 4 ? 0.005 : 0.0);
        EXPECT_TRUE(b.contains(c, 1e-12)) << c.transpose();
    }
    EXPECT_NEAR(b.hi.y() - b.lo.y(), 0.2, 1e-12);
    EXPECT_NEAR(b.hi.x() - b.lo.x(), 0.8 * std::abs(t1.x()) + 0.005 * n.x(), 1e-12);
}

TEST(LayerShape, LatticeSpansTheLayerWithFaceVolumes) {
    const real h = 0.01;
    fmo::Block block;
    block.shape = layer_on(inclined_normal(60), 0, 0.1, 0, 0.05, 0.03);
    block.lattice = fmo::Lattice::jittered;
    const fmo::BlockPoints pts = fmo::block_points(block, h);
    // 10 x 5 x 3 intervals: 11 x 6 x 4 nodes, whose volumes add up to the layer's.
    ASSERT_EQ(pts.position.size(), 11U * 6U * 4U);
    real v = 0;
    const auto& l = std::get<fmo::Layer>(block.shape);
    for (std::size_t k = 0; k < pts.position.size(); ++k) {
        v += pts.volume[k];
        EXPECT_TRUE(l.contains(pts.position[k], 1e-12)) << pts.position[k].transpose();
    }
    EXPECT_NEAR(v, l.volume(), 1e-15);
    // The faces stay flat under the jitter: the bottom nodes are on the plane.
    index_t on_plane = 0;
    for (const Vec3& p : pts.position) on_plane += std::abs(l.local(p).z()) < 1e-12;
    EXPECT_EQ(on_plane, 11 * 6);
}

/// A bed 0.6 h thick on a 40 degree sliding surface of the same extent: the bottom face of its
/// lattice coincides with the surface's nodes and goes; one node layer remains, 0.6 h above.
TEST(LayerShape, BedOneNodeLayerThickOnAnInclinedSurface) {
    const real h = 0.01, t = 0.006;
    const Vec3 n = inclined_normal(40);
    fmo::CaseSpec spec;
    spec.numerics.spacing = h;
    spec.materials.add({.name = "bed"});
    fmo::Block bed;
    bed.material = 0;
    bed.shape = layer_on(n, -0.2, 0, -0.05, 0.05, t);
    spec.blocks.push_back(bed);
    fmo::SlidingSurface s;
    const auto& l = std::get<fmo::Layer>(bed.shape);
    s.geometry = fmo::PlaneWall{l.point, n, {-0.3, -0.05}, {0.1, 0.05}};
    s.name = "basal[1]";
    spec.basal.push_back(s);
    const fmo::ParticleCloud cloud = fmo::seed_particles(spec);
    index_t basal = 0, particles = 0;
    real volume = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (cloud.has(i, fmo::NodeFlag::basal)) {
            ++basal;
            continue;
        }
        ++particles;
        volume += cloud.volume()[i];
        EXPECT_EQ(cloud.material()[i], 0);
        EXPECT_NEAR(l.local(cloud.position()[i]).z(), t, 1e-12) << cloud.position()[i].transpose();
        EXPECT_FALSE(fmo::below(spec.basal[0], cloud.position()[i], 0));
    }
    EXPECT_EQ(basal, 41 * 11);
    EXPECT_EQ(particles, 21 * 11); // the top face: 20 x 10 intervals
    // The top face carries half the layer's volume; the surface's nodes stand for the rest.
    EXPECT_NEAR(volume, 0.5 * l.volume(), 1e-12);
}

/// A case of one block of sand, up to the block's shape.
const std::string case_head =
    frana::test::CaseText{.info = "name = \"t\"\n",
                          .materials = "[[material]]\nname = \"sand\"\nmodel = \"frictional\"\n"
                                       "density = 1420\nviscosity = 1\nfriction_angle = 32\n",
                          .blocks = "[[block]]\nmaterial = \"sand\"\n"}
        .text();

std::string error_of(const std::string& block) {
    return frana::test::input_error_of(
        [&] { return fi::parse_case(case_head + block, "case.toml"); });
}

TEST(LayerShape, CaseFileKeys) {
    const fmo::CaseSpec spec = fi::parse_case(
        case_head + "layer = {plane = {point = [0, 0, 1], normal = [0.6427876, 0, 0.7660444]}, "
                    "extent = [[-1, -0.15], [0, 0.15]], thickness = 0.008}\n",
        "case.toml");
    ASSERT_EQ(spec.blocks.size(), 1U);
    ASSERT_TRUE(std::holds_alternative<fmo::Layer>(spec.blocks[0].shape));
    const auto& l = std::get<fmo::Layer>(spec.blocks[0].shape);
    EXPECT_EQ(l.point, Vec3(0, 0, 1));
    EXPECT_NEAR(l.normal.norm(), 1, 1e-15);
    EXPECT_EQ(l.lo[0], -1);
    EXPECT_EQ(l.hi[1], 0.15);
    EXPECT_EQ(l.thickness, 0.008);
}

TEST(LayerShape, CaseFileErrorsNameTheKey) {
    const std::string plane = "plane = {point = [0, 0, 0], normal = [0, 0, 1]}, ";
    // Thinner than half the spacing: no node layer above the plane.
    EXPECT_THAT(error_of("layer = {" + plane + "extent = [[0, 0], [1, 1]], thickness = 0.004}\n"),
                StartsWith("case.toml: block[1].layer.thickness: 0.004 m is not above half the "
                           "spacing"));
    EXPECT_THAT(error_of("layer = {" + plane + "extent = [[0, 0], [1, 1]], thickness = 0}\n"),
                StartsWith("case.toml: block[1].layer.thickness: "));
    EXPECT_THAT(error_of("layer = {" + plane + "extent = [[0, 0], [1, 1]]}\n"),
                StartsWith("case.toml: block[1].layer.thickness: "));
    // Narrower than 2 h in the plane.
    EXPECT_THAT(
        error_of("layer = {" + plane + "extent = [[0, 0], [1, 0.015]], thickness = 0.01}\n"),
        StartsWith("case.toml: block[1]: smallest dimension 0.015 m"));
    EXPECT_THAT(error_of("layer = {" + plane + "extent = [[1, 0], [0, 1]], thickness = 0.01}\n"),
                StartsWith("case.toml: block[1].layer.extent: "));
    EXPECT_THAT(error_of("layer = {plane = {point = [0, 0, 0], normal = [0, 0, 0]}, "
                         "extent = [[0, 0], [1, 1]], thickness = 0.01}\n"),
                StartsWith("case.toml: block[1].layer.plane.normal: "));
    EXPECT_THAT(error_of("layer = {" + plane +
                         "extent = [[0, 0], [1, 1]], thickness = 0.01, "
                         "height = 2}\n"),
                HasSubstr("block[1].layer.height"));
    // One shape per block.
    EXPECT_THAT(error_of("box = [[0, 0, 0], [1, 1, 1]]\nlayer = {" + plane +
                         "extent = [[0, 0], [1, 1]], thickness = 0.01}\n"),
                StartsWith("case.toml: block[1]"));
}

} // namespace
