// The force of the flow on a wall: exact on hand-built tets, and the hydrostatic load and the
// viscous drag on the floor of a tank meshed by the mesher.
#include <gtest/gtest.h>

#include <cmath>

#include "../mesh/fixtures.hpp"
#include "mesh/boundary.hpp"
#include "model/seeding.hpp"
#include "sim/wall_force.hpp"

namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace fs = frana::sim;
using frana::index_t;
using frana::real;
using frana::Vec3;

namespace {

constexpr real N = 1000; // rheology regularisation, 1/s

/// Relative round-off of a few dozen floating-point operations on O(1) values.
constexpr real roundoff = 1e-14;

/// Nodes of a unit corner tet: a, b, c on the plane z = 0 belong to wall 1 (of 2), d above
/// them and e below them are particles of material 0.
struct Corner {
    fmo::ParticleCloud cloud;
    fmo::MaterialTable materials;
    index_t a, b, c, d, e;
    Corner() {
        materials.add({.name = "mud",
                       .model = fmo::Rheology::bingham,
                       .density = 1800,
                       .viscosity = 10,
                       .yield_stress = 100});
        const auto wall_node = [&](const Vec3& x) {
            fmo::NodeInit n;
            n.position = x;
            n.flags = fmo::NodeFlag::wall;
            n.boundary = 1;
            return cloud.add(n);
        };
        const auto particle = [&](const Vec3& x) {
            fmo::NodeInit n;
            n.position = x;
            n.material = 0;
            return cloud.add(n);
        };
        a = wall_node(Vec3(0, 0, 0));
        b = wall_node(Vec3(1, 0, 0));
        c = wall_node(Vec3(0, 1, 0));
        d = particle(Vec3(0, 0, 1));
        e = particle(Vec3(0, 0, -1));
    }
};

/// A mesh of the given tets, all kept, on the hull (no neighbours), with its boundary faces.
fm::TetMesh mesh_of(std::vector<frana::Tet> tets, const fmo::ParticleCloud& cloud) {
    fm::TetMesh m;
    m.tets = std::move(tets);
    m.neighbours.assign(m.tets.size(), {frana::invalid_index, frana::invalid_index,
                                        frana::invalid_index, frana::invalid_index});
    m.status.assign(m.tets.size(), fm::TetStatus::kept);
    for (std::size_t k = 0; k < m.tets.size(); ++k) m.kept.push_back(static_cast<index_t>(k));
    fm::find_boundary_faces(m, cloud.flags());
    return m;
}

void expect_near(const Vec3& got, const Vec3& expected, real tol) {
    EXPECT_NEAR(got.x(), expected.x(), tol);
    EXPECT_NEAR(got.y(), expected.y(), tol);
    EXPECT_NEAR(got.z(), expected.z(), tol);
}

} // namespace

TEST(WallForce, OneWettedFaceGivesPressureAndViscousTraction) {
    Corner s;
    // Face pressures 1, 2, 3 Pa: mean 2. Shear u = (gamma z, 0, 0): d_xz = gamma / 2.
    s.cloud.pressure()[s.a] = 1;
    s.cloud.pressure()[s.b] = 2;
    s.cloud.pressure()[s.c] = 3;
    s.cloud.pressure()[s.d] = 6; // mean p of the tet: 3
    const real gamma = 0.5;
    s.cloud.velocity()[s.d] = Vec3(gamma, 0, 0);
    const auto m = mesh_of({{s.a, s.b, s.c, s.d}}, s.cloud);
    const auto f = fs::wall_forces(s.cloud, m, s.materials, 2, N);
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(f[0], Vec3::Zero());
    // n = -z (out of the mud, into the wall), area 1/2: F = 1/2 (2 n - 2 mu_e d n) with
    // 2 mu_e d n = -mu_e gamma x: the mud pushes the wall down and drags it along +x.
    const real mu_e =
        10 + 100 * (1 - std::exp(-N * gamma)) / gamma; // Bingham at g = sqrt(2 d:d) = gamma
    expect_near(f[1], Vec3(0.5 * mu_e * gamma, 0, -1), roundoff * mu_e);
    // The vertex order of the tet (its orientation) does not matter.
    const auto flipped =
        fs::wall_forces(s.cloud, mesh_of({{s.b, s.a, s.c, s.d}}, s.cloud), s.materials, 2, N);
    expect_near(flipped[1], f[1], roundoff * mu_e);
}

TEST(WallForce, FaceBetweenTwoKeptTetsIsInterior) {
    Corner s;
    for (index_t i = 0; i < s.cloud.size(); ++i) s.cloud.pressure()[i] = 5;
    // Tets above and below the face abc, neighbours across it (opposite vertex 3 of each).
    auto m = mesh_of({{s.a, s.b, s.c, s.d}, {s.a, s.c, s.b, s.e}}, s.cloud);
    m.neighbours[0][3] = 1;
    m.neighbours[1][3] = 0;
    fm::find_boundary_faces(m, s.cloud.flags());
    EXPECT_EQ(fs::wall_forces(s.cloud, m, s.materials, 2, N)[1], Vec3::Zero());
    // With the lower tet dropped, the face bounds the domain again: 5 Pa on 1/2 m2, downwards.
    m.status[1] = fm::TetStatus::too_large;
    m.kept = {0};
    fm::find_boundary_faces(m, s.cloud.flags());
    expect_near(fs::wall_forces(s.cloud, m, s.materials, 2, N)[1], Vec3(0, 0, -2.5), roundoff);
}

TEST(WallForce, FacesOfMixedOrUncountedWallsAreIgnored) {
    Corner s;
    for (index_t i = 0; i < s.cloud.size(); ++i) s.cloud.pressure()[i] = 5;
    const auto m = mesh_of({{s.a, s.b, s.c, s.d}}, s.cloud);
    // wall_count 1: wall 1 is not counted.
    const auto one = fs::wall_forces(s.cloud, m, s.materials, 1, N);
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0], Vec3::Zero());
    // A face with a particle on it is not a wall face.
    const auto none =
        fs::wall_forces(s.cloud, mesh_of({{s.a, s.b, s.d, s.e}}, s.cloud), s.materials, 2, N);
    EXPECT_EQ(none[0], Vec3::Zero());
    EXPECT_EQ(none[1], Vec3::Zero());
}

namespace {
/// Water at depth H over a square of side W, meshed, with walls `walls`.
struct Water {
    real h = 0.01, H = 0.1, W = 0.1, g = 9.81, rho = 1000, mu = 1e-3;
    fmo::CaseSpec spec;
    fmo::ParticleCloud cloud;
    fm::Mesher mesher{frana::test::mesher_params(h)};
    explicit Water(const std::vector<fmo::Wall>& walls) {
        spec.numerics.spacing = h;
        spec.materials.add({.name = "water", .density = rho, .viscosity = mu});
        spec.walls = walls;
        spec.blocks.push_back(frana::test::box_block(Vec3::Zero(), Vec3(W, W, H)));
        cloud = fmo::seed_particles(spec);
        (void)mesher.remesh(cloud, fmo::case_solids(spec));
    }
    [[nodiscard]] Vec3 force() const {
        return fs::wall_forces(cloud, mesher.mesh(), spec.materials, 1, N)[0];
    }
    /// p = rho g (H - z) on every node: linear, so exact on every face and in every tet.
    void hydrostatic() {
        for (index_t i = 0; i < cloud.size(); ++i)
            cloud.pressure()[i] = rho * g * (H - cloud.position()[i].z());
    }
};

fmo::Wall floor_under_the_block(real W) {
    fmo::Wall floor;
    floor.geometry = fmo::PlaneWall{Vec3::Zero(), Vec3::UnitZ(), {0, 0}, {W, W}};
    return floor;
}
} // namespace

TEST(WallForce, HydrostaticLoadAndViscousDragOnTheFloorOfABlock) {
    // The floor's nodes are the block's bottom layer, so every floor triangle belongs to a kept
    // tet with a water node above it: the wetted area is exactly W^2. The face mean integrates
    // the linear pressure exactly, so the load is rho g H W^2 to round-off, straight down.
    Water w({floor_under_the_block(0.1)});
    w.hydrostatic();
    const Vec3 load = w.force();
    const real weight = w.rho * w.g * w.H * w.W * w.W;
    EXPECT_NEAR(load.z(), -weight, 1e-12 * weight);
    EXPECT_EQ(load.x(), 0.0); // the floor nodes lie exactly on z = 0
    EXPECT_EQ(load.y(), 0.0);
    // Simple shear u = (gamma z, 0, 0) at p = 0, exact in P1: the flow drags the floor along
    // +x with the wall shear stress mu gamma.
    const real gamma = 2.0;
    for (index_t i = 0; i < w.cloud.size(); ++i) {
        w.cloud.pressure()[i] = 0;
        w.cloud.velocity()[i] = Vec3(gamma * w.cloud.position()[i].z(), 0, 0);
    }
    const Vec3 drag = w.force();
    const real shear = w.mu * gamma * w.W * w.W;
    EXPECT_NEAR(drag.x(), shear, 1e-12 * shear);
    EXPECT_NEAR(drag.y(), 0.0, 1e-12 * shear);
    EXPECT_NEAR(drag.z(), 0.0, 1e-12 * shear);
}

TEST(WallForce, TankWallsCarryTheWeightOfTheMeshedWater) {
    // In a tank (one box wall) the domain's boundary is the wetted walls plus the faces against
    // air. For a linear pressure the divergence theorem holds exactly on the mesh: the wall
    // force plus the pressure force on the other boundary faces is the weight of the kept
    // volume, sum_boundary A p n = integral grad p = -rho g V_kept z.
    fmo::Wall tank;
    tank.geometry = fmo::BoxWall{fmo::Box{Vec3::Zero(), Vec3(0.1, 0.1, 0.15)}, true};
    Water w({tank});
    w.hydrostatic();
    const auto& m = w.mesher.mesh();
    const auto x = w.cloud.position();
    const auto p = w.cloud.pressure();
    Vec3 other = Vec3::Zero();
    for (const frana::Tri& f : m.boundary_faces) {
        bool on_wall = true;
        for (index_t v : f) on_wall = on_wall && w.cloud.has(v, fmo::NodeFlag::wall);
        if (on_wall) continue;
        const Vec3 area_normal = 0.5 * (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);
        other += (p[f[0]] + p[f[1]] + p[f[2]]) / 3.0 * area_normal;
    }
    const real volume = fm::kept_volume(m, x);
    const Vec3 total = w.force() + other;
    const real weight = w.rho * w.g * volume;
    EXPECT_NEAR(total.x(), 0.0, 1e-12 * weight);
    EXPECT_NEAR(total.y(), 0.0, 1e-12 * weight);
    EXPECT_NEAR(total.z(), -weight, 1e-12 * weight);
}
