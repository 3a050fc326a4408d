// Sliding surfaces: basal nodes with normals and tributary areas on a plane, a triangulated
// chute and a height field; the region below each surface; Solids with walls and surfaces; the
// seeding of a ramp meeting a floor.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "../surface_fixtures.hpp"
#include "common/case_builder.hpp"
#include "common/test_folder.hpp"
#include "io/surface_mesh.hpp"
#include "model/SlidingSurface.hpp"
#include "model/seeding.hpp"

namespace fmo = frana::model;
namespace fi = frana::io;
namespace ft = frana::test;
using frana::index_t;
using frana::real;
using frana::Vec3;
using ::testing::HasSubstr;

namespace {

constexpr real pi = std::numbers::pi;
constexpr real no_value = std::numeric_limits<real>::quiet_NaN();

fmo::SlidingSurface plane_surface(const Vec3& point, const Vec3& normal, std::array<real, 2> lo,
                                  std::array<real, 2> hi, std::string name = "basal[1]") {
    fmo::SlidingSurface s;
    s.geometry = fmo::PlaneWall{point, normal.normalized(), lo, hi};
    s.name = std::move(name);
    return s;
}

fmo::SlidingSurface field_surface(std::shared_ptr<const fmo::HeightField> f) {
    fmo::SlidingSurface s;
    s.geometry = fmo::HeightFieldSurface{std::move(f), {}};
    s.name = "basal[3]";
    return s;
}

real total_area(const fmo::ParticleCloud& c) {
    real sum = 0;
    for (real a : c.area()) sum += a;
    return sum;
}

real degrees_between(const Vec3& a, const Vec3& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / pi;
}

/// The half cylinder y^2 + (z - R)^2 = R^2, z <= R, x in [0, L]: a chute along x, as nt
/// segments around and nx along, its triangles oriented with their normals towards the axis.
struct Chute {
    real radius = 0.5, length = 1.0;
    int nt = 64, nx = 20;

    [[nodiscard]] Vec3 vertex(int i, int k) const {
        const real t = pi + pi * k / nt; // pi .. 2 pi: the lower half
        return {length * i / nx, radius * std::cos(t), radius + radius * std::sin(t)};
    }
    /// Vertices and quads (k around, i along), counter-clockwise seen from the axis.
    void write(const std::filesystem::path& file) const {
        std::vector<Vec3> v;
        for (int i = 0; i <= nx; ++i)
            for (int k = 0; k <= nt; ++k) v.push_back(vertex(i, k));
        const auto id = [&](int i, int k) { return static_cast<index_t>(i * (nt + 1) + k); };
        std::vector<std::vector<index_t>> faces;
        for (int i = 0; i < nx; ++i)
            for (int k = 0; k < nt; ++k) {
                // Going around (k) then along (i): (e_theta x e_x) points to the axis.
                const Vec3 n =
                    (vertex(i, k + 1) - vertex(i, k)).cross(vertex(i + 1, k) - vertex(i, k));
                const Vec3 mid = 0.5 * (vertex(i, k) + vertex(i + 1, k + 1));
                const bool inward = n.dot(Vec3(mid.x(), 0, radius) - mid) > 0;
                if (inward)
                    faces.push_back({id(i, k), id(i, k + 1), id(i + 1, k + 1), id(i + 1, k)});
                else
                    faces.push_back({id(i, k), id(i + 1, k), id(i + 1, k + 1), id(i, k + 1)});
            }
        ft::write_obj(file, v, faces);
    }
    /// Area of the triangulation: nt * nx planar rectangles of chord x length / nx.
    [[nodiscard]] real triangulated_area() const {
        return nt * 2 * radius * std::sin(pi / (2 * nt)) * length;
    }
    /// Unit normal of the true cylinder at p, towards the axis.
    [[nodiscard]] Vec3 normal(const Vec3& p) const {
        return Vec3(0, -p.y(), radius - p.z()).normalized();
    }
};

class SlidingSurface : public ft::TestFolder {};

} // namespace

TEST(SlidingSurfacePlane, LatticeAreasSumToTheExtent) {
    // A tilted plane with sides that are no multiple of h: 10 x 5 intervals of 0.103 x 0.094.
    const Vec3 n = Vec3(0.3, -0.2, 1).normalized();
    const fmo::SlidingSurface s = plane_surface(Vec3(0.1, 0.2, 0.3), n, {-0.5, 0}, {0.53, 0.47});
    fmo::ParticleCloud c;
    const index_t added = fmo::sample_sliding_surface(s, 0.1, 4, c);
    EXPECT_EQ(added, 11 * 6);
    ASSERT_EQ(c.size(), added);
    // 66 products and sums of O(1) values: a few dozen ulps.
    EXPECT_NEAR(total_area(c), 1.03 * 0.47, 1e-14);
    const real cell = (1.03 / 10) * (0.47 / 5);
    EXPECT_NEAR(c.area()[0], cell / 4, 1e-16);  // corner
    EXPECT_NEAR(c.area()[1], cell / 2, 1e-16);  // edge
    EXPECT_NEAR(c.area()[11 + 1], cell, 1e-16); // inside
    for (index_t i = 0; i < c.size(); ++i) {
        EXPECT_EQ(c.flags()[i], fmo::NodeFlag::basal);
        EXPECT_EQ(c.boundary()[i], 4);
        EXPECT_EQ(c.normal()[i], n);
    }
}

TEST(SlidingSurfacePlane, BelowAndPushOutAreThoseOfAPlaneWall) {
    // The 45 degree ramp z = -x over x in [-0.5, 0], y in [0, 0.2].
    const Vec3 n = Vec3(1, 0, 1).normalized();
    const fmo::SlidingSurface ramp =
        plane_surface(Vec3::Zero(), n, {-0.5 * std::sqrt(2.0), 0}, {0, 0.2});
    EXPECT_TRUE(fmo::below(ramp, Vec3(-0.2, 0.1, 0.1), 0));
    EXPECT_FALSE(fmo::below(ramp, Vec3(-0.2, 0.1, 0.3), 0));
    EXPECT_FALSE(fmo::below(ramp, Vec3(-0.2, 0.5, 0.1), 0)); // beside the extent
    EXPECT_FALSE(fmo::below(ramp, Vec3(-0.2, 0.1, 0.19), 0.01 * std::sqrt(2.0)));
    Vec3 p(-0.2, 0.1, 0.1), v(0.5, 0, -1);
    EXPECT_TRUE(fmo::push_out(ramp, p, v, 0.01));
    // On the normal through p, 0.01 in front of the plane; v . n = 0 afterwards.
    EXPECT_NEAR(p.dot(n), 0.01, 1e-15);
    EXPECT_NEAR((p - Vec3(-0.2, 0.1, 0.1)).cross(n).norm(), 0, 1e-15);
    EXPECT_NEAR(v.dot(n), 0, 1e-15);
    Vec3 q(-0.2, 0.1, 0.3), u(0, 0, -1);
    EXPECT_FALSE(fmo::push_out(ramp, q, u, 0.01));
    EXPECT_EQ(u, Vec3(0, 0, -1));
}

TEST_F(SlidingSurface, ChuteAreasSumToTheSurfaceAndNormalsFollowTheCylinder) {
    const Chute chute;
    chute.write(dir_ / "chute.obj");
    fmo::SlidingSurface s;
    s.geometry = fmo::MeshWall{fi::load_surface(dir_ / "chute.obj"), dir_ / "chute.obj"};
    s.name = "basal[1]";
    const auto& surface = *std::get<fmo::MeshWall>(s.geometry).surface;
    const real h = 0.05;
    fmo::ParticleCloud c;
    const index_t added = fmo::sample_sliding_surface(s, h, 0, c);
    ASSERT_GT(added, 0);
    // The pieces' areas are exact shares of each triangle (bisections halve an area exactly):
    // what is left is the round-off of summing ~1e5 of them, far below 1e-9.
    EXPECT_NEAR(total_area(c) / surface.area(), 1, 1e-9);
    // The OBJ reader keeps coordinates in single precision: the triangulation read differs
    // from the one written by relative ~1e-7.
    EXPECT_NEAR(total_area(c) / chute.triangulated_area(), 1, 1e-6);
    // No node holds much more than its share: the cells are about h^2 (the half cells on the
    // rim less), never more than 2 h^2 on a lattice of spacing ~h.
    int interior = 0;
    for (index_t i = 0; i < c.size(); ++i) {
        EXPECT_LT(c.area()[i], 2 * h * h);
        EXPECT_NEAR(c.normal()[i].norm(), 1, 1e-12);
        const Vec3& p = c.position()[i];
        const real from_bottom = std::atan2(p.y(), chute.radius - p.z()); // -pi/2 .. pi/2
        const real arc_to_rim = chute.radius * (pi / 2 - std::abs(from_bottom));
        if (arc_to_rim < 2 * h || p.x() < 2 * h || p.x() > chute.length - 2 * h) continue;
        ++interior;
        // The facets turn by 2.8 degrees; averaging them over a cell of ~h (5.7 degrees of
        // arc) keeps the normal within 1 degree of the cylinder's.
        EXPECT_LT(degrees_between(c.normal()[i], chute.normal(p)), 1.0) << p.transpose();
    }
    EXPECT_GT(interior, added / 2);
}

TEST_F(SlidingSurface, ChuteBelowAndPushOut) {
    const Chute chute;
    chute.write(dir_ / "chute.obj");
    fmo::SlidingSurface s;
    s.geometry = fmo::MeshWall{fi::load_surface(dir_ / "chute.obj"), dir_ / "chute.obj"};
    EXPECT_FALSE(fmo::below(s, Vec3(0.5, 0, 0.1), 0));   // in the chute
    EXPECT_TRUE(fmo::below(s, Vec3(0.5, 0, -0.05), 0));  // under its bottom
    EXPECT_TRUE(fmo::below(s, Vec3(0.5, 0.3, 0.05), 0)); // under a side
    EXPECT_FALSE(fmo::below(s, Vec3(1.5, 0, -0.05), 0)); // beyond its end
    EXPECT_FALSE(fmo::below(s, Vec3(0.5, 0, -0.005), 0.01));
    Vec3 p(0.5, 0.01, -0.05), v(0, 0.2, -1);
    EXPECT_TRUE(fmo::push_out(s, p, v, 0.01));
    EXPECT_FALSE(fmo::below(s, p, 0));
    // 0.01 in front of the bottom (the facets there are within 1.4 degrees of horizontal).
    EXPECT_NEAR(p.z(), 0.01, 1e-3);
    EXPECT_GE(v.z(), -1e-12);
}

TEST(SlidingSurfaceHeightField, NodesAreTheGridNodesWithAreasOfTheTriangulation) {
    // z = 0.3 x^2 + 0.1 x y on 9 x 7 nodes at 0.1, one node without a value.
    const index_t nx = 9, ny = 7;
    const real d = 0.1;
    std::vector<real> z;
    for (index_t j = 0; j < ny; ++j)
        for (index_t i = 0; i < nx; ++i) {
            const real x = 1 + i * d, y = 2 + j * d;
            z.push_back(0.3 * x * x + 0.1 * x * y);
        }
    z[4 + 3 * nx] = no_value;
    const auto field = std::make_shared<const fmo::HeightField>(1.0, 2.0, d, nx, ny, z);
    const fmo::SlidingSurface s = field_surface(field);
    fmo::ParticleCloud c;
    EXPECT_EQ(fmo::sample_sliding_surface(s, 0.11, 2, c), nx * ny - 1);
    // The triangulation's area, cell by cell, both halves, leaving out those at the hole.
    real area = 0;
    for (index_t j = 0; j + 1 < ny; ++j)
        for (index_t i = 0; i + 1 < nx; ++i) {
            const Vec3 a = field->node_position(i, j), b = field->node_position(i + 1, j),
                       e = field->node_position(i + 1, j + 1), f = field->node_position(i, j + 1);
            if (a.allFinite() && b.allFinite() && e.allFinite())
                area += 0.5 * (b - a).cross(e - a).norm();
            if (a.allFinite() && e.allFinite() && f.allFinite())
                area += 0.5 * (e - a).cross(f - a).norm();
        }
    // 90 triangles split in thirds and summed again: a few dozen ulps of the total.
    EXPECT_NEAR(total_area(c), area, 1e-14);
    index_t k = 0;
    for (index_t j = 0; j < ny; ++j)
        for (index_t i = 0; i < nx; ++i) {
            if (i == 4 && j == 3) continue;
            EXPECT_EQ(c.position()[k], field->node_position(i, j));
            EXPECT_EQ(c.normal()[k], field->node_normal(i, j));
            EXPECT_EQ(c.boundary()[k], 2);
            EXPECT_EQ(c.flags()[k], fmo::NodeFlag::basal);
            ++k;
        }
    // An interior node far from the hole: two triangles of each cell around it give a third.
    EXPECT_GT(c.area()[1 + nx], 0.9 * d * d);
}

TEST(SlidingSurfaceHeightField, SpacingFarFromHIsRefusedNamingTheSurface) {
    const auto field =
        std::make_shared<const fmo::HeightField>(0, 0, 0.1, 3, 3, std::vector<real>(9, 0.0));
    fmo::ParticleCloud c;
    try {
        (void)fmo::sample_sliding_surface(field_surface(field), 0.25, 0, c);
        ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("basal[3]"));
        EXPECT_THAT(e.what(), HasSubstr("spacing"));
    }
    EXPECT_NO_THROW((void)fmo::sample_sliding_surface(field_surface(field), 0.15, 0, c));
}

TEST(SlidingSurfaceHeightField, BelowAndPushOutAlongTheNormal) {
    // The plane z = 0.5 x over [0, 1]^2: below it is below, outside the grid is not.
    std::vector<real> z;
    for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i) z.push_back(0.05 * i);
    const fmo::SlidingSurface s =
        field_surface(std::make_shared<const fmo::HeightField>(0, 0, 0.1, 11, 11, z));
    EXPECT_TRUE(fmo::below(s, Vec3(0.4, 0.5, 0.1), 0));
    EXPECT_FALSE(fmo::below(s, Vec3(0.4, 0.5, 0.3), 0));
    EXPECT_FALSE(fmo::below(s, Vec3(1.4, 0.5, 0.1), 0));
    EXPECT_FALSE(fmo::below(s, Vec3(0.4, 0.5, 0.19), 0.02));
    const Vec3 n = Vec3(-0.5, 0, 1).normalized();
    Vec3 p(0.4, 0.5, 0.1), v(1, 0, -1);
    EXPECT_TRUE(fmo::push_out(s, p, v, 0.01));
    // From the surface point above (0.4, 0.5, 0.2), 0.01 along the normal; v . n >= 0.
    EXPECT_NEAR((p - Vec3(0.4, 0.5, 0.2) - 0.01 * n).norm(), 0, 1e-15);
    EXPECT_NEAR(v.dot(n), 0, 1e-15);
    Vec3 q(0.4, 0.5, 0.3), u(0, 0, -1);
    EXPECT_FALSE(fmo::push_out(s, q, u, 0.01));
}

TEST(SlidingSurfaceGis, HasNoGeometryToSample) {
    fmo::SlidingSurface s;
    s.name = "basal[1]";
    fmo::ParticleCloud c;
    EXPECT_THROW((void)fmo::sample_sliding_surface(s, 0.1, 0, c), std::logic_error);
}

TEST(SlidingSurfaceSolids, ContainsBelowASurfaceAndReportsWhatPushedOut) {
    // A tank [0, 1]^3 (solid outside it) and a floor surface z = 0.5 over x, y in [0, 2].
    fmo::Wall tank;
    tank.geometry = fmo::BoxWall{fmo::Box{Vec3::Zero(), Vec3::Ones()}, true};
    const fmo::SlidingSurface floor = plane_surface(Vec3(0, 0, 0.5), Vec3::UnitZ(), {0, 0}, {2, 2});
    const real tol = 1e-6;
    const fmo::Solids solids({tank}, {floor}, tol);
    ASSERT_EQ(solids.surfaces().size(), 1U);
    EXPECT_EQ(solids.walls().size(), 1U);
    EXPECT_TRUE(solids.contains(Vec3(0.5, 0.5, 0.4)));            // below the surface
    EXPECT_FALSE(solids.contains(Vec3(0.5, 0.5, 0.5 - tol / 2))); // within the tolerance
    EXPECT_FALSE(solids.contains(Vec3(0.5, 0.5, 0.6)));
    EXPECT_TRUE(solids.contains(Vec3(1.5, 0.5, 0.7))); // in the wall only
    const auto pushed = [&](Vec3 p) {
        Vec3 v(0, 0, -1);
        return solids.push_out(p, v, 0.01);
    };
    EXPECT_EQ(pushed(Vec3(0.5, 0.5, 0.6)), 0U);
    EXPECT_EQ(pushed(Vec3(0.5, 0.5, 0.4)), fmo::pushed_out_of_surface);
    EXPECT_EQ(pushed(Vec3(1.5, 0.5, 0.7)), fmo::pushed_out_of_wall);
    EXPECT_EQ(pushed(Vec3(1.5, 0.5, 0.4)), fmo::pushed_out_of_wall | fmo::pushed_out_of_surface);
    // The two-argument form has no surfaces.
    const fmo::Solids walls_only({tank}, tol);
    EXPECT_TRUE(walls_only.surfaces().empty());
    EXPECT_FALSE(walls_only.contains(Vec3(0.5, 0.5, 0.4)));
}

TEST(SlidingSurfaceSeeding, RampOntoAFloorUnderABlock) {
    // A 45 degree ramp z = -x for x in [-0.5, 0] meets the floor z = 0, which reaches 0.1 under
    // the ramp; a block straddles the ramp's foot.
    const real h = 0.05;
    const fmo::CaseSpec spec =
        ft::CaseBuilder(h)
            .material({.name = "sand"})
            .box(Vec3(-0.3, 0, 0), Vec3(0.3, 0.2, 0.4), fmo::Lattice::cubic)
            .basal(plane_surface(Vec3::Zero(), Vec3(1, 0, 1), {-0.5 * std::sqrt(2.0), 0}, {0, 0.2},
                                 "basal[1]"))
            .basal(plane_surface(Vec3::Zero(), Vec3::UnitZ(), {-0.1, 0}, {0.5, 0.2}, "basal[2]"))
            .spec();
    const fmo::ParticleCloud cloud = fmo::seed_particles(spec);
    const fmo::Solids solids = fmo::case_solids(spec);
    ASSERT_EQ(solids.surfaces().size(), 2U);

    index_t on[2] = {0, 0}, particles = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        const Vec3& p = cloud.position()[i];
        if (cloud.has(i, fmo::NodeFlag::basal)) {
            const index_t s = cloud.boundary()[i];
            ASSERT_TRUE(s == 0 || s == 1);
            ++on[s];
            EXPECT_GT(cloud.area()[i], 0);
            // The floor's nodes under the ramp and at its foot went (the ramp's serve there).
            if (s == 1) {
                EXPECT_GT(p.x(), 0.5 * h) << p.transpose();
            }
            continue;
        }
        ++particles;
        EXPECT_FALSE(solids.contains(p)) << p.transpose();
        for (const auto& s : spec.basal) EXPECT_FALSE(fmo::below(s, p, 0)) << p.transpose();
    }
    // Ramp: 15 x 5 lattice (round(0.707 / 0.05) = 14 intervals); floor: 12 x 4 intervals, of
    // which the columns at x <= 0 go: x = 0.05 .. 0.5 remain, 10 x 5 nodes.
    EXPECT_EQ(on[0], 15 * 5);
    EXPECT_EQ(on[1], 10 * 5);
    EXPECT_GT(particles, 0);
    // No two nodes closer than h/2 (brute force; a few hundred nodes). The clearance test
    // drops a node at exactly h/2, so the bound is strict up to round-off of O(1e-17).
    real closest = std::numeric_limits<real>::infinity();
    for (index_t i = 0; i < cloud.size(); ++i)
        for (index_t j = i + 1; j < cloud.size(); ++j)
            closest = std::min(closest, (cloud.position()[i] - cloud.position()[j]).norm());
    EXPECT_GT(closest, 0.5 * h - 1e-12);
}
