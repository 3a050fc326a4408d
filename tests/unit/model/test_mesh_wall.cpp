// Triangulated walls: topology checks, inside/outside near faces, edges and corners, push-out,
// sampling of the wall nodes, and the same solid as a box or a plane where one exists.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "../surface_fixtures.hpp"
#include "common/case_builder.hpp"
#include "model/Wall.hpp"
#include "model/seeding.hpp"
#include "model/surface_sampling.hpp"

namespace fmo = frana::model;
namespace ft = frana::test;
using frana::index_t;
using frana::real;
using frana::Vec3;
using ::testing::HasSubstr;

namespace {

/// Closest points and signed distances on unit-size triangles: a few dozen flops on O(1)
/// values, so a few ulps of 1.
constexpr real roundoff = 1e-14;

fmo::TriangleSurface surface(fmo::SurfaceMesh m) {
    return fmo::TriangleSurface(std::move(m));
}

fmo::Wall mesh_wall(fmo::SurfaceMesh m) {
    fmo::Wall w;
    w.geometry = fmo::MeshWall{std::make_shared<const fmo::TriangleSurface>(std::move(m)), {}};
    return w;
}

/// The message of the std::invalid_argument that building a surface of `m` throws.
std::string problem_of(fmo::SurfaceMesh m) {
    try {
        (void)fmo::TriangleSurface(std::move(m));
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "<no error>";
}

/// Signed distance to the box [lo, hi]: negative inside.
real box_distance(const fmo::Box& b, const Vec3& p) {
    const Vec3 d = (b.lo - p).cwiseMax(p - b.hi);
    return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

} // namespace

TEST(MeshWall, UnitCubeIsOneClosedBodyOfVolumeOne) {
    const fmo::TriangleSurface s = surface(ft::cube_mesh());
    EXPECT_EQ(s.size(), 12);
    EXPECT_EQ(s.vertices().size(), 8u);
    EXPECT_EQ(s.edges().size(), 18u); // 12 cube edges + 6 face diagonals
    EXPECT_TRUE(s.closed());
    EXPECT_EQ(s.components(), 1);
    EXPECT_EQ(s.reoriented_components(), 0);
    EXPECT_EQ(s.dropped_triangles(), 0);
    EXPECT_NEAR(s.enclosed_volume(), 1.0, roundoff);
    EXPECT_NEAR(s.area(), 6.0, roundoff);
    // The angle-weighted normal of a corner gives each of its three faces pi/2.
    EXPECT_NEAR((s.vertex_normal(0) - Vec3(-1, -1, -1).normalized()).norm(), 0.0, roundoff);
}

TEST(MeshWall, InsideOutOrPartlyFlippedClosedSurfaceIsTurnedOutwards) {
    fmo::SurfaceMesh m = ft::cube_mesh();
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
    const fmo::TriangleSurface inside_out = surface(m);
    EXPECT_EQ(inside_out.reoriented_components(), 1);
    EXPECT_TRUE(inside_out.in_solid(Vec3(0.5, 0.5, 0.5), 0));
    EXPECT_FALSE(inside_out.in_solid(Vec3(0.5, 0.5, 1.5), 0));
    EXPECT_NEAR(inside_out.face_normal(0).dot(Vec3(0, 0, -1)), 1.0, roundoff); // floor: down

    fmo::SurfaceMesh one = ft::cube_mesh();
    std::swap(one.triangles[4][1], one.triangles[4][2]);
    const fmo::TriangleSurface fixed = surface(one);
    EXPECT_EQ(fixed.reoriented_triangles(), 1);
    EXPECT_EQ(fixed.reoriented_components(), 0);
    EXPECT_NEAR(fixed.face_normal(4).dot(Vec3(0, -1, 0)), 1.0, roundoff);
    EXPECT_NEAR(fixed.enclosed_volume(), 1.0, roundoff);
}

TEST(MeshWall, CubeSolidNearFacesEdgesAndCorners) {
    const fmo::TriangleSurface s = surface(ft::cube_mesh());
    const real e = 1e-9; // far above round-off (1e-16), far below any feature (1)
    EXPECT_TRUE(s.in_solid(Vec3(0.5, 0.5, 0.5), 0));
    // Faces: just behind is solid (unless within the tolerance), just in front is not.
    EXPECT_TRUE(s.in_solid(Vec3(0.5, 0.5, e), 0));
    EXPECT_FALSE(s.in_solid(Vec3(0.5, 0.5, e), 10 * e));
    EXPECT_FALSE(s.in_solid(Vec3(0.5, 0.5, -e), 0));
    EXPECT_TRUE(s.in_solid(Vec3(0.3, 1 - e, 0.7), 0));
    EXPECT_FALSE(s.in_solid(Vec3(0.3, 1 + e, 0.7), 0));
    // On the surface is not inside.
    EXPECT_FALSE(s.in_solid(Vec3(0.5, 0.5, 0.0), 0));
    EXPECT_FALSE(s.in_solid(Vec3(1, 1, 1), 0));
    // Edges (including the face diagonals, which are edges of the mesh) and corners.
    EXPECT_TRUE(s.in_solid(Vec3(e, e, 0.5), 0));
    EXPECT_FALSE(s.in_solid(Vec3(-e, e, 0.5), 0));
    EXPECT_TRUE(s.in_solid(Vec3(0.5, 0.5, 1 - e), 0)); // on the top face's diagonal
    EXPECT_TRUE(s.in_solid(Vec3(e, e, e), 0));
    EXPECT_FALSE(s.in_solid(Vec3(-e, -e, -e), 0));
    EXPECT_FALSE(s.in_solid(Vec3(1 + e, 1 - e, 1 - e), 0));
    // Signed distances are the exact box distances, near and far.
    const fmo::Box box{Vec3::Zero(), Vec3::Ones()};
    for (const Vec3& p : {Vec3(-0.3, -0.4, 0.5), Vec3(1.2, 1.3, 1.4), Vec3(0.5, 0.5, 0.9),
                          Vec3(0.1, 0.2, 0.3), Vec3(0.5, -2, 0.5), Vec3(1.0, 1.0, 1.0 + 1e-3)})
        EXPECT_NEAR(s.signed_distance(p), box_distance(box, p), roundoff) << p.transpose();
}

TEST(MeshWall, SharpWedgeEdgeIsOutsideInEveryDirectionOfItsNormalCone) {
    // A prism over a triangle whose 30-degree corner at the origin is a sharp convex edge: the
    // two face normals there are 150 degrees apart, so a point off the edge along one face's
    // normal lies behind the other face's plane. Only the edge's pseudo-normal tells the side.
    const real a = std::numbers::pi / 6;
    const fmo::TriangleSurface s =
        surface(ft::prism_mesh({{0, 0}, {1, 0}, {std::cos(a), std::sin(a)}}, 1.0));
    ASSERT_TRUE(s.closed());
    const Vec3 edge(0, 0, 0.5);
    const Vec3 n1(0, -1, 0), n2(-std::sin(a), std::cos(a), 0); // outward normals of the faces
    for (real t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        const Vec3 d = ((1 - t) * n1 + t * n2).normalized();
        const Vec3 p = edge + 0.1 * d;
        EXPECT_NEAR(s.signed_distance(p), 0.1, roundoff) << "t = " << t;
        EXPECT_FALSE(s.in_solid(p, 0)) << "t = " << t;
    }
    // Just inside, along the bisector of the 30-degree corner.
    const Vec3 inward(std::cos(a / 2), std::sin(a / 2), 0);
    EXPECT_TRUE(s.in_solid(edge + 1e-3 * inward, 0));
    EXPECT_NEAR(s.signed_distance(edge + 1e-3 * inward), -1e-3 * std::sin(a / 2), roundoff);
}

TEST(MeshWall, ConcaveEdgeOfAnLShapedColumn) {
    // [0,2]x[0,1] plus [0,1]x[1,2], 1 high; the reflex corner (1, 1) is a concave edge.
    const fmo::TriangleSurface s =
        surface(ft::prism_mesh({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 1.0, 3));
    ASSERT_TRUE(s.closed());
    EXPECT_NEAR(s.enclosed_volume(), 3.0, roundoff);
    const real e = 1e-6;
    EXPECT_TRUE(s.in_solid(Vec3(1 - e, 1 - e, 0.5), 0));
    EXPECT_FALSE(s.in_solid(Vec3(1 + e, 1 + e, 0.5), 0));
    EXPECT_FALSE(s.in_solid(Vec3(1.5, 1.5, 0.5), 0)); // the notch, inside the bounding box
    EXPECT_NEAR(s.signed_distance(Vec3(1.5, 1.5, 0.5)), 0.5, roundoff);
    EXPECT_TRUE(s.in_solid(Vec3(0.5, 1.5, 0.5), 0));
    EXPECT_TRUE(s.in_solid(Vec3(1.5, 0.5, 0.5), 0));
    // Inside, off the reflex corner: the concave edge is the nearest point.
    EXPECT_NEAR(s.signed_distance(Vec3(0.9, 0.9, 0.5)), -0.1 * std::sqrt(2.0), roundoff);
}

TEST(MeshWall, PushOutPutsAPointAtTheInsetInFrontOfTheNearestFace) {
    const fmo::Wall w = mesh_wall(ft::cube_mesh());
    const real inset = 0.01;
    // Nearest face z = 0 (0.05 away), whose fluid side is -z: the +z velocity goes.
    Vec3 p(0.5, 0.4, 0.05), v(0.3, -0.2, 2.0);
    EXPECT_TRUE(fmo::push_out(w, p, v, inset));
    EXPECT_NEAR((p - Vec3(0.5, 0.4, -inset)).norm(), 0.0, roundoff);
    EXPECT_NEAR((v - Vec3(0.3, -0.2, 0.0)).norm(), 0.0, roundoff);
    EXPECT_FALSE(fmo::in_solid(w, p, 0));
    // Nearest face x = 1; a velocity leaving the solid is kept.
    Vec3 q(0.97, 0.5, 0.6), u(1.0, 0.5, 0.0);
    EXPECT_TRUE(fmo::push_out(w, q, u, inset));
    EXPECT_NEAR((q - Vec3(1 + inset, 0.5, 0.6)).norm(), 0.0, roundoff);
    EXPECT_EQ(u, Vec3(1.0, 0.5, 0.0));
    // Equally near the faces x = 0 and y = 0: pushed out of one of them, out of the solid.
    Vec3 c(0.02, 0.02, 0.5), cv(-1, 1, 0);
    EXPECT_TRUE(fmo::push_out(w, c, cv, inset));
    EXPECT_FALSE(fmo::in_solid(w, c, 0));
    EXPECT_NEAR(std::max(-c.x(), -c.y()), inset, roundoff);
    // Outside: untouched.
    Vec3 o(1.5, 0.5, 0.5), ov(-1, 0, 0);
    EXPECT_FALSE(fmo::push_out(w, o, ov, inset));
    EXPECT_EQ(o, Vec3(1.5, 0.5, 0.5));
    EXPECT_EQ(ov, Vec3(-1, 0, 0));
}

TEST(MeshWall, PushOutNearAConcaveEdgeLeavesTheSolid) {
    // The L-shaped column, whose reflex corner (1, 1) is a concave edge.
    const fmo::Wall w =
        mesh_wall(ft::prism_mesh({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 1.0, 3));
    const real inset = 0.02;
    // Nearest to the edge itself: out along its pseudo-normal, which bisects the notch.
    Vec3 p(0.99, 0.995, 0.5), v(0.5, 0.5, 0);
    EXPECT_TRUE(fmo::push_out(w, p, v, inset));
    EXPECT_FALSE(fmo::in_solid(w, p, 0));
    EXPECT_NEAR((p - (Vec3(1, 1, 0.5) + inset * Vec3(1, 1, 0).normalized())).norm(), 0.0, roundoff);
    EXPECT_EQ(v, Vec3(0.5, 0.5, 0)); // leaving the solid: kept
    // Under the face y = 1 next to the edge: in front of that face, in the notch.
    Vec3 q(1.003, 0.99, 0.5), u(0, 1, 0);
    EXPECT_TRUE(fmo::push_out(w, q, u, inset));
    EXPECT_NEAR((q - Vec3(1.003, 1 + inset, 0.5)).norm(), 0.0, roundoff);
    EXPECT_FALSE(fmo::in_solid(w, q, 0));
}

TEST(MeshWall, TenSpacingCubeGetsTheBoxWallLatticeWithOutwardNormals) {
    const real h = 0.01, L = 10 * h;
    const Vec3 lo(0.2, -0.1, 0.05);
    fmo::ParticleCloud mesh_nodes, box_nodes;
    fmo::Wall w = mesh_wall(ft::cube_mesh(lo, L));
    const index_t n = fmo::sample_wall(w, h, 3, mesh_nodes);
    fmo::Wall box;
    box.geometry = fmo::BoxWall{fmo::Box{lo, lo + Vec3::Constant(L)}, false};
    const index_t n_box = fmo::sample_wall(box, h, 0, box_nodes);
    // 11^3 - 9^3 = 602 nodes on the closed box.
    EXPECT_EQ(n_box, 602);
    EXPECT_EQ(n, n_box);
    ASSERT_EQ(mesh_nodes.size(), n);

    const auto& s = *std::get<fmo::MeshWall>(w.geometry).surface;
    const Vec3 centre = lo + Vec3::Constant(L / 2);
    real nn_min = std::numeric_limits<real>::infinity(), nn_max = 0;
    for (index_t i = 0; i < n; ++i) {
        const Vec3& x = mesh_nodes.position()[i];
        const Vec3& nrm = mesh_nodes.normal()[i];
        EXPECT_TRUE(mesh_nodes.has(i, fmo::NodeFlag::wall));
        EXPECT_EQ(mesh_nodes.boundary()[i], 3);
        EXPECT_NEAR(std::abs(s.signed_distance(x)), 0.0, 1e-15); // on the surface
        EXPECT_NEAR(nrm.norm(), 1.0, roundoff);
        // Outward, and on a face (not on an edge) exactly the face normal.
        EXPECT_GT(nrm.dot(x - centre), 0.0);
        const Vec3 r = (x - centre) / (L / 2); // in [-1, 1]^3, one coordinate at +-1
        int on = 0;
        Vec3 face = Vec3::Zero();
        for (int k = 0; k < 3; ++k)
            if (std::abs(std::abs(r[k]) - 1) < 1e-9) {
                ++on;
                face[k] = r[k] > 0 ? 1 : -1;
            }
        EXPECT_GE(on, 1);
        EXPECT_NEAR((nrm - face.normalized()).norm(), 0.0, 1e-12) << x.transpose();
        real nearest = std::numeric_limits<real>::infinity();
        for (index_t j = 0; j < n; ++j)
            if (j != i) nearest = std::min(nearest, (mesh_nodes.position()[j] - x).norm());
        nn_min = std::min(nn_min, nearest);
        nn_max = std::max(nn_max, nearest);
    }
    EXPECT_GE(nn_min, 0.5 * h);
    EXPECT_LE(nn_max, 1.05 * h);
    EXPECT_NEAR(nn_min, h, 1e-12); // the lattice: every nearest neighbour exactly h away
    EXPECT_NEAR(nn_max, h, 1e-12);
}

TEST(MeshWall, RotatedCubeOfNonWholeSideKeepsTheSpacingBounds) {
    // Side 10.4 h (11 intervals of 0.945 h per side), rotated about a skew axis.
    const real h = 1.0, L = 10.4;
    fmo::SurfaceMesh m = ft::cube_mesh(Vec3::Constant(-L / 2), L);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    for (Vec3& x : m.vertices) x = R * x;
    const fmo::TriangleSurface s = surface(m);
    const auto nodes = fmo::sample_surface(s, h);
    EXPECT_EQ(nodes.size(), 12u * 12 * 12 - 10 * 10 * 10); // 12 lattice points per side
    real nn_min = std::numeric_limits<real>::infinity(), nn_max = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        EXPECT_GT(nodes[i].normal.dot(nodes[i].position), 0.0); // outward from the centre 0
        real nearest = std::numeric_limits<real>::infinity();
        for (std::size_t j = 0; j < nodes.size(); ++j)
            if (j != i) nearest = std::min(nearest, (nodes[j].position - nodes[i].position).norm());
        nn_min = std::min(nn_min, nearest);
        nn_max = std::max(nn_max, nearest);
    }
    EXPECT_NEAR(nn_min, L / 11, 1e-9); // round-off of the rotation, far below h
    EXPECT_NEAR(nn_max, L / 11, 1e-9);
}

TEST(MeshWall, CurvedSurfaceNodesKeepTheirDistancesAndRadialNormals) {
    // A sphere of radius 1 in 5120 triangles (edges 0.04-0.05), h = 0.1: no feature edge, so
    // every node is placed at least 3h/4 from the others (the bound of the construction); the
    // fillers close gaps wider than that, so no node is far from its neighbours (measured max
    // 1.04 h; 1.25 h allows other tessellations of the same sphere).
    const real h = 0.1;
    const fmo::TriangleSurface s = surface(ft::icosphere(4));
    ASSERT_TRUE(s.closed());
    const auto nodes = fmo::sample_surface(s, h);
    real nn_min = std::numeric_limits<real>::infinity(), nn_max = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const Vec3& x = nodes[i].position;
        // On the polyhedron, which lies within 0.1 % of the sphere here.
        EXPECT_NEAR(x.norm(), 1.0, 1e-3);
        // A face normal is within circumradius / R = 0.03 rad of the radius through its points.
        EXPECT_GT(nodes[i].normal.dot(x.normalized()), std::cos(0.05));
        real nearest = std::numeric_limits<real>::infinity();
        for (std::size_t j = 0; j < nodes.size(); ++j)
            if (j != i) nearest = std::min(nearest, (nodes[j].position - x).norm());
        nn_min = std::min(nn_min, nearest);
        nn_max = std::max(nn_max, nearest);
    }
    EXPECT_GT(nn_min, 0.75 * h);
    EXPECT_LT(nn_max, 1.25 * h);
}

TEST(MeshWall, AgreesWithTheSolidCubeOnRandomPoints) {
    const fmo::Box cube{Vec3(0.1, 0.2, 0.3), Vec3(0.6, 0.7, 0.8)};
    const fmo::Wall w = mesh_wall(ft::cube_mesh(cube.lo, 0.5));
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<real> u(-0.5, 1.5);
    int inside = 0;
    for (int i = 0; i < 5000; ++i) {
        const Vec3 p(u(rng), u(rng), u(rng));
        const bool expected = cube.contains(p);
        inside += expected ? 1 : 0;
        ASSERT_EQ(fmo::in_solid(w, p, 0), expected) << p.transpose();
    }
    // The cube is 1/64 of the sampled volume: 5000/64 = 78 expected, 3 sigma ~ 26.
    EXPECT_GT(inside, 50);
}

TEST(MeshWall, OpenSquareIsThePlaneWallOfItsExtent) {
    // Two triangles over [0,1]^2 at z = 0, normals +z: the solid is below, within the square.
    fmo::SurfaceMesh m;
    m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    const fmo::Wall w = mesh_wall(m);
    const auto& s = *std::get<fmo::MeshWall>(w.geometry).surface;
    EXPECT_FALSE(s.closed());
    EXPECT_EQ(s.rim_edges(), 4);
    fmo::Wall plane;
    plane.geometry = fmo::PlaneWall{Vec3::Zero(), Vec3::UnitZ(), {0, 0}, {1, 1}};
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<real> u(-0.5, 1.5), z(-1, 1);
    int solid = 0;
    for (int i = 0; i < 4000; ++i) {
        const Vec3 p(u(rng), u(rng), z(rng));
        const bool expected = fmo::in_solid(plane, p, 0);
        solid += expected ? 1 : 0;
        ASSERT_EQ(fmo::in_solid(w, p, 0), expected) << p.transpose();
    }
    // A quarter of the area, half the depth: 500 expected, 3 sigma = 63.
    EXPECT_GT(solid, 400);
    // Pushed out to the inset above the square.
    Vec3 p(0.25, 0.5, -0.2), v(0, 1, -3);
    EXPECT_TRUE(fmo::push_out(w, p, v, 0.01));
    EXPECT_NEAR((p - Vec3(0.25, 0.5, 0.01)).norm(), 0.0, roundoff);
    EXPECT_NEAR((v - Vec3(0, 1, 0)).norm(), 0.0, roundoff);
}

TEST(MeshWall, UnusableSurfacesAreRefusedWithTheReason) {
    EXPECT_THAT(problem_of({}), HasSubstr("no triangles"));

    fmo::SurfaceMesh nan = ft::cube_mesh();
    nan.vertices[5].y() = std::numeric_limits<real>::quiet_NaN();
    EXPECT_THAT(problem_of(nan), HasSubstr("non-finite"));

    fmo::SurfaceMesh flat;
    flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
    flat.triangles = {{0, 1, 2}, {1, 2, 3}, {0, 0, 3}};
    EXPECT_THAT(problem_of(flat), HasSubstr("all 3 triangles have zero area"));

    fmo::SurfaceMesh fin = ft::cube_mesh();
    fin.vertices.emplace_back(0.5, -1, 0.5); // a third triangle on the edge 0-1
    fin.triangles.push_back({0, 1, 8});
    EXPECT_THAT(problem_of(fin), HasSubstr("shared by more than two triangles"));

    fmo::SurfaceMesh open;
    open.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
    open.triangles = {{0, 1, 2}, {0, 3, 2}};
    const std::string message = problem_of(open);
    EXPECT_THAT(message, HasSubstr("not consistently oriented"));
    EXPECT_THAT(message, HasSubstr("triangles 2 and 1"));

    fmo::SurfaceMesh bad_index = ft::cube_mesh();
    bad_index.triangles[3][1] = 42;
    EXPECT_THAT(problem_of(bad_index), HasSubstr("refers to vertex 43"));
}

TEST(MeshWall, SeedingClipsABlockAroundACubeObstacle) {
    // A 21^3 cubic lattice at h = 0.01 around the cube [0.05, 0.15]^3: its 11^3 lattice points
    // inside or on the cube go (on the faces the wall nodes serve), the others stay.
    const real h = 0.01;
    const fmo::CaseSpec spec = ft::CaseBuilder(h)
                                   .material({.name = "water"})
                                   .box(Vec3::Zero(), Vec3::Constant(0.2), fmo::Lattice::cubic)
                                   .wall(mesh_wall(ft::cube_mesh(Vec3::Constant(0.05), 0.1)))
                                   .spec();
    const fmo::ParticleCloud cloud = fmo::seed_particles(spec);
    const index_t walls = cloud.count(fmo::NodeFlag::wall);
    EXPECT_EQ(walls, 602);
    EXPECT_EQ(cloud.size() - walls, 21 * 21 * 21 - 11 * 11 * 11);
    const fmo::Solids solids = fmo::case_solids(spec);
    for (index_t i = 0; i < cloud.size(); ++i)
        if (!cloud.has(i, fmo::NodeFlag::wall)) {
            EXPECT_FALSE(solids.contains(cloud.position()[i])) << cloud.position()[i].transpose();
        }
}

TEST(MeshWall, ObstacleNodesGiveWayToTheFloorItStandsIn) {
    // The cube [0.05, 0.15]^2 x [-0.01, 0.09] reaches one spacing into the floor z = 0: its 121
    // bottom nodes lie in the floor's solid and the 40 nodes of its ring at z = 0 on floor
    // nodes; the other 602 - 161 = 441 stay, beside the floor's 21 x 21.
    const real h = 0.01;
    const fmo::CaseSpec spec = ft::CaseBuilder(h)
                                   .material({.name = "water"})
                                   .box(Vec3(0, 0, 0), Vec3(0.2, 0.2, 0.05), fmo::Lattice::jittered)
                                   .wall(mesh_wall(ft::cube_mesh(Vec3(0.05, 0.05, -0.01), 0.1)))
                                   .plane({Vec3::Zero(), Vec3::UnitZ(), {0, 0}, {0.2, 0.2}})
                                   .spec();
    const fmo::ParticleCloud cloud = fmo::seed_particles(spec);
    index_t on_floor = 0, on_cube = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (!cloud.has(i, fmo::NodeFlag::wall)) continue;
        (cloud.boundary()[i] == 1 ? on_floor : on_cube) += 1;
        EXPECT_GT(cloud.position()[i].z(), -1e-12); // nothing below the floor
    }
    EXPECT_EQ(on_floor, 441);
    EXPECT_EQ(on_cube, 441);
}
