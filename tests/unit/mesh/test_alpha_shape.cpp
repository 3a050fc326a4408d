#include <gtest/gtest.h>

#include <numbers>

#include "common/case_builder.hpp"
#include "common/tolerances.hpp"
#include "fixtures.hpp"
#include "mesh/alpha_shape.hpp"
#include "mesh/boundary.hpp"
#include "mesh/tet_geometry.hpp"

namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace ft = frana::test;
using frana::index_t;
using frana::real;
using frana::Vec3;

TEST(TetGeometry, CircumradiusAndQualityOfTheRegularTet) {
    const Vec3 a(1, 1, 1), b(1, -1, -1), c(-1, 1, -1), d(-1, -1, 1); // edge 2 sqrt 2
    EXPECT_NEAR(fm::circumradius(a, b, c, d), std::sqrt(3.0), ft::geometry_eps);
    EXPECT_NEAR(std::abs(fm::mean_ratio(a, b, c, d)), 1.0, ft::geometry_eps);
    EXPECT_NEAR(std::abs(fm::signed_volume(a, b, c, d)), 8.0 / 3.0, ft::geometry_eps);
    EXPECT_EQ(fm::circumradius(a, b, c, 0.5 * (a + b)), std::numeric_limits<real>::infinity());
}

TEST(AlphaShape, CubeOuterLayerIsFreeSurfaceAndInteriorIsNot) {
    const real L = 1.0, h = 0.1;
    auto cloud = ft::cube_cloud(L, h);
    fm::Mesher mesher(ft::mesher_params(h));
    const auto& m = mesher.remesh(cloud, fmo::Solids{});
    EXPECT_NEAR(m.h, h, 1e-12);
    EXPECT_NEAR(fm::kept_volume(m, cloud.position()), L * L * L, ft::volume_roundoff);
    for (index_t i = 0; i < cloud.size(); ++i) {
        const Vec3& p = cloud.position()[i];
        const bool outer = (p.array() < 0.5 * h).any() || (p.array() > L - 0.5 * h).any();
        EXPECT_EQ(cloud.has(i, fmo::NodeFlag::free_surface), outer) << p.transpose();
        EXPECT_TRUE(cloud.has(i, fmo::NodeFlag::active));
    }
    // Nodal volumes partition the kept volume.
    real sum = 0;
    for (real v : cloud.volume()) sum += v;
    EXPECT_NEAR(sum, L * L * L, ft::volume_roundoff);
}

namespace {
/// A sphere of radius R = 10 h resting on a plane of wall nodes (seed Fig. 4.3).
struct SphereOnPlane {
    real R = 1.0, h = 0.1;
    fmo::CaseSpec spec;
    fmo::ParticleCloud cloud;
    SphereOnPlane() {
        fmo::Block b;
        b.material = 0;
        b.shape = fmo::Sphere{Vec3(0, 0, R), R};
        spec = ft::CaseBuilder(h)
                   .material({.name = "water"})
                   .plane({Vec3::Zero(), Vec3::UnitZ(), {-1.5, -1.5}, {1.5, 1.5}})
                   .block(b)
                   .spec();
        cloud = fmo::seed_particles(spec);
    }
};
} // namespace

TEST(AlphaShape, SphereOnWallPlaneKeepsItsVolumeAndFindsItsSurface) {
    // The kept mesh also fills the gap under the sphere near the contact point, wherever a tet
    // of circumradius <= alpha h reaches from the sphere to the plane: a cap of height ~2 alpha h,
    // whose fill grows like alpha^2 (h/R)^2. Measured: +1.6, 2.1, 2.7, 3.2 % at alpha = 1.1,
    // 1.2, 1.3, 1.4, against -0.4 % without the plane. alpha = 1.3 as for the L-shape test.
    const real alpha = 1.3;
    SphereOnPlane s;
    fm::Mesher mesher(ft::mesher_params(s.h, alpha, 2));
    const auto& m = mesher.remesh(s.cloud, fmo::case_solids(s.spec));
    const real exact = 4.0 / 3.0 * std::numbers::pi * s.R * s.R * s.R;
    const real water = fm::kept_volume_by_material(m, s.cloud, 1)[0];
    EXPECT_NEAR(water / exact, 1.0, ft::sphere_volume);

    const Vec3 centre(0, 0, s.R);
    index_t outer = 0, outer_free = 0, inner_free = 0;
    for (index_t i = 0; i < s.cloud.size(); ++i) {
        if (s.cloud.is_fixed(i)) {
            // Wall nodes touch the air only in the wetted cap (at its rim, or in the pocket at
            // the contact point where the seeding left out the sphere's lowest nodes): within
            // the reach 2 alpha h of a kept tet above the plane, never out on the plane.
            if (s.cloud.has(i, fmo::NodeFlag::free_surface)) {
                const real r = s.cloud.position()[i].head<2>().norm();
                EXPECT_LT(r, std::sqrt(2 * s.R * 2 * alpha * m.h) + 2 * alpha * m.h);
            }
            continue;
        }
        const real depth = s.R - (s.cloud.position()[i] - centre).norm();
        const bool free = s.cloud.has(i, fmo::NodeFlag::free_surface);
        // The lowest cap is wetted by the wall, not free: a kept tet spans at most its
        // circumdiameter 2 alpha h, so leave out the nodes that close to the plane.
        if (depth < 0.25 * s.h) {
            if (s.cloud.position()[i].z() < 2 * alpha * m.h) continue;
            ++outer;
            outer_free += free ? 1 : 0;
        } else {
            inner_free += free ? 1 : 0;
        }
    }
    ASSERT_GT(outer, 1000);
    EXPECT_GE(static_cast<double>(outer_free) / outer, ft::free_surface_share)
        << outer_free << " of " << outer;
    EXPECT_EQ(inner_free, 0);
}

namespace {
/// An L-shaped prism: [0,2]x[0,1] plus [0,1]x[1,2], 0.5 thick, on the cubic lattice.
fmo::ParticleCloud l_shape(real h) {
    return fmo::seed_particles(ft::CaseBuilder(h)
                                   .material({.name = "mud"})
                                   .box(Vec3(0, 0, 0), Vec3(2, 1, 0.5), fmo::Lattice::cubic)
                                   .box(Vec3(0, 1, 0), Vec3(1, 2, 0.5), fmo::Lattice::cubic)
                                   .spec());
}

/// Kept volume reaching into the notch x > 1, y > 1, beyond the corner's own triangles.
real volume_in_notch(const fm::TetMesh& m, std::span<const Vec3> x, real h) {
    real v = 0;
    for (index_t e : m.kept) {
        const auto& t = m.tets[e];
        const Vec3 c = 0.25 * (x[t[0]] + x[t[1]] + x[t[2]] + x[t[3]]);
        if (c.x() > 1 + 0.5 * h && c.y() > 1 + 0.5 * h)
            v += fm::signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
    }
    return v;
}
} // namespace

TEST(AlphaShape, NoTetBridgesTheReentrantNotchOfAnLShape) {
    const real h = 0.1;
    auto cloud = l_shape(h);
    fm::Mesher mesher(ft::mesher_params(h, 1.3));
    const auto& m = mesher.remesh(cloud, fmo::Solids{});
    EXPECT_EQ(volume_in_notch(m, cloud.position(), h), 0.0);
    // The L's volume, plus at most the half-cells of the corner's edge (h^2/2 per unit depth).
    const real exact = 3.0 * 0.5;
    const real kept = fm::kept_volume(m, cloud.position());
    EXPECT_GE(kept, exact * (1 - ft::volume_roundoff));
    EXPECT_LE(kept, exact + 0.5 * h * h * 0.5 + 1e-12);

    // The same test detects a bridge: a far too large alpha fills the notch.
    fm::Mesher loose(ft::mesher_params(h, 20.0));
    const auto& bridged = loose.remesh(cloud, fmo::Solids{});
    EXPECT_GT(volume_in_notch(bridged, cloud.position(), h), 0.1);
}

TEST(AlphaShape, NodeMovedThreeSpacingsAwayIsIsolatedAndReabsorbedWhenBack) {
    const real L = 1.0, h = 0.1;
    auto cloud = ft::cube_cloud(L, h);
    // The node at the centre of the top face.
    index_t top = frana::invalid_index;
    for (index_t i = 0; i < cloud.size(); ++i)
        if ((cloud.position()[i] - Vec3(0.5, 0.5, 1.0)).norm() < 1e-9) top = i;
    ASSERT_NE(top, frana::invalid_index);
    fm::Mesher mesher(ft::mesher_params(h));

    cloud.position()[top].z() += 3 * h;
    mesher.remesh(cloud, fmo::Solids{});
    EXPECT_TRUE(cloud.has(top, fmo::NodeFlag::isolated));
    EXPECT_FALSE(cloud.has(top, fmo::NodeFlag::active));
    EXPECT_EQ(cloud.count(fmo::NodeFlag::isolated), 1);

    cloud.position()[top].z() -= 3 * h;
    const auto& m = mesher.remesh(cloud, fmo::Solids{});
    EXPECT_FALSE(cloud.has(top, fmo::NodeFlag::isolated));
    EXPECT_TRUE(cloud.has(top, fmo::NodeFlag::active));
    EXPECT_TRUE(cloud.has(top, fmo::NodeFlag::free_surface));
    EXPECT_EQ(cloud.count(fmo::NodeFlag::isolated), 0);
    EXPECT_NEAR(fm::kept_volume(m, cloud.position()), L * L * L, ft::volume_roundoff);
}

TEST(AlphaShape, BlockAtRestRetessellatedHundredTimesKeepsItsVolume) {
    const real L = 0.5, h = 0.05;
    auto cloud = ft::cube_cloud(L, h, fmo::Lattice::jittered);
    fm::Mesher mesher(ft::mesher_params(h, 1.4, 2));
    const real first = fm::kept_volume(mesher.remesh(cloud, fmo::Solids{}), cloud.position());
    EXPECT_NEAR(first, L * L * L, 1e-12);
    for (int k = 0; k < 100; ++k) {
        const real v = fm::kept_volume(mesher.remesh(cloud, fmo::Solids{}), cloud.position());
        ASSERT_NEAR(v / first, 1.0, ft::retessellation_drift) << "remesh " << k;
    }
}

TEST(AlphaShape, TetsInsideAWallAndMadeOnlyOfWallNodesAreDropped) {
    // Water in an open box tank: the wall nodes of the floor and sides are tessellated with it.
    const real h = 0.05;
    const fmo::CaseSpec spec = ft::CaseBuilder(h)
                                   .material({.name = "water"})
                                   .tank(Vec3::Zero(), Vec3(1, 0.5, 0.5))
                                   .box(Vec3::Zero(), Vec3(0.4, 0.5, 0.3), fmo::Lattice::cubic)
                                   .spec();
    auto cloud = fmo::seed_particles(spec);
    fm::Mesher mesher(ft::mesher_params(h));
    const auto& m = mesher.remesh(cloud, fmo::case_solids(spec));
    for (index_t e : m.kept) {
        const auto& t = m.tets[e];
        EXPECT_FALSE(std::all_of(t.begin(), t.end(), [&](index_t v) { return cloud.is_fixed(v); }));
    }
    // The water column keeps its volume, plus the wedges of the seed's alpha shape along the
    // contact lines, where free-surface nodes and the wall nodes one spacing beyond them form
    // small kept tets: at most h^2/2 per unit length of contact line (the side walls' top
    // lines 2 x 0.4, the back wall's 0.5, the floor's front line 0.5, the front's vertical
    // lines on the side walls 2 x 0.3).
    const real column = 0.4 * 0.5 * 0.3;
    const real contact_length = 2 * 0.4 + 0.5 + 0.5 + 2 * 0.3;
    const real kept = fm::kept_volume(m, cloud.position());
    EXPECT_GE(kept, column * (1 - ft::volume_roundoff));
    EXPECT_LE(kept, column + contact_length * h * h / 2);
    index_t active_walls = 0;
    for (index_t i = 0; i < cloud.size(); ++i)
        if (cloud.is_fixed(i) && cloud.has(i, fmo::NodeFlag::active)) ++active_walls;
    EXPECT_GT(active_walls, 0);
    EXPECT_LT(active_walls, cloud.count(fmo::NodeFlag::wall));
    // No water node is free surface on the floor or against the side walls.
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (cloud.is_fixed(i)) continue;
        const Vec3& p = cloud.position()[i];
        const bool exposed = p.x() > 0.4 - 0.5 * h || p.z() > 0.3 - 0.5 * h;
        EXPECT_EQ(cloud.has(i, fmo::NodeFlag::free_surface), exposed) << p.transpose();
    }
}

TEST(AlphaShape, SliversBetweenWaterAndWallsMakeNoFreeSurface) {
    // A cubic lattice of water filling a tank up to H: the lattice and the wall grids meet in
    // cospherical cubes, whose Delaunay split has flat slivers next to the walls. A sliver
    // against a wall is on the wall's side, so no water node below the surface is free.
    const real h = 0.01, W = 0.1, H = 0.1;
    const fmo::CaseSpec spec = ft::CaseBuilder(h)
                                   .material({.name = "water"})
                                   .tank(Vec3::Zero(), Vec3(W, W, 1.5 * H))
                                   .box(Vec3::Zero(), Vec3(W, W, H), fmo::Lattice::cubic)
                                   .spec();
    auto cloud = fmo::seed_particles(spec);
    fm::Mesher mesher(ft::mesher_params(h));
    const auto& m = mesher.remesh(cloud, fmo::case_solids(spec));
    ASSERT_GT(std::count(m.status.begin(), m.status.end(), fm::TetStatus::sliver), 0);
    index_t below = 0, surface = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        const Vec3& p = cloud.position()[i];
        const bool free = cloud.has(i, fmo::NodeFlag::free_surface);
        if (p.z() < H - 0.5 * h)
            below += free ? 1 : 0;
        else if (!cloud.is_fixed(i))
            surface += free ? 1 : 0;
    }
    EXPECT_EQ(below, 0);
    EXPECT_EQ(surface, 9 * 9); // every water node of the top layer (the rim is wall nodes)
}

namespace {
/// Water on a jittered lattice in a tank whose walls rise above it, meshed.
struct TankFixture {
    real h = 0.01, W = 0.1, H = 0.1;
    fmo::CaseSpec spec;
    fmo::ParticleCloud cloud;
    explicit TankFixture(bool drop_wedges) {
        spec = ft::CaseBuilder(h)
                   .material({.name = "water"})
                   .tank(Vec3::Zero(), Vec3(W, W, 1.5 * H))
                   .box(Vec3::Zero(), Vec3(W, W, H), fmo::Lattice::jittered)
                   .spec();
        cloud = fmo::seed_particles(spec);
        auto params = ft::mesher_params(h);
        params.alpha_shape.drop_contact_wedges = drop_wedges;
        fm::Mesher mesher(params);
        volume = fm::kept_volume(mesher.remesh(cloud, fmo::case_solids(spec)), cloud.position());
        const auto& m = mesher.mesh();
        for (index_t e : m.kept)
            for (index_t v : m.tets[e])
                if (cloud.is_fixed(v))
                    highest_wall_node = std::max(highest_wall_node, cloud.position()[v].z());
    }
    real volume = 0;
    real highest_wall_node = 0;
};
} // namespace

TEST(AlphaShape, ContactLineWedgesAboveTheWaterAreDropped) {
    // Without the wedge filter the alpha shape joins the surface nodes to the dry wall nodes one
    // spacing above the water; with it no kept tet reaches above the contact line (the jitter
    // lifts surface nodes by at most 0.1 h) and the mesh holds the water's volume: the surface
    // and the side layers lie within the jitter (0.1 h) of the block's faces, so the volume is
    // W^2 H within a layer 0.2 h deep (measured: -1.5 %, i.e. 0.15 h).
    const TankFixture with(true), without(false);
    EXPECT_GT(without.highest_wall_node, with.H + 0.5 * with.h);
    EXPECT_LT(with.highest_wall_node, with.H + 0.5 * with.h);
    const real expected = with.W * with.W * with.H;
    EXPECT_NEAR(with.volume, expected, with.W * with.W * 0.2 * with.h);
    EXPECT_GT(without.volume, with.volume);
    // The wall nodes at the contact line face the air: p = 0 there.
    for (index_t i = 0; i < with.cloud.size(); ++i) {
        const Vec3& p = with.cloud.position()[i];
        if (with.cloud.has(i, fmo::NodeFlag::wall) && with.cloud.has(i, fmo::NodeFlag::active) &&
            std::abs(p.z() - with.H) < 1e-9) {
            EXPECT_TRUE(with.cloud.has(i, fmo::NodeFlag::free_surface)) << p.transpose();
        }
    }
}

TEST(AlphaShape, ThinFilmOnTheFloorIsNotTakenForAWedge) {
    // One layer of nodes above a floor of wall nodes: every moving node is on the free surface,
    // but the floor lies on the fluid side of it, so the film keeps its tets.
    const real h = 0.01;
    const fmo::CaseSpec spec =
        ft::CaseBuilder(h)
            .material({.name = "water"})
            .plane({Vec3::Zero(), Vec3(0, 0, 1), {-0.005, -0.005}, {0.105, 0.105}})
            .box(Vec3(0, 0, 0.5 * h), Vec3(0.1, 0.1, 1.4 * h), fmo::Lattice::cubic)
            .spec();
    auto cloud = fmo::seed_particles(spec);
    fm::Mesher mesher(ft::mesher_params(h));
    mesher.remesh(cloud, fmo::case_solids(spec));
    EXPECT_EQ(cloud.count(fmo::NodeFlag::isolated), 0);
    index_t wedges = 0;
    for (auto s : mesher.mesh().status) wedges += s == fm::TetStatus::contact_wedge ? 1 : 0;
    // Only at the film's rim, where the floor extends beyond it, may wedges go.
    index_t film = 0;
    for (index_t i = 0; i < cloud.size(); ++i) film += cloud.is_fixed(i) ? 0 : 1;
    EXPECT_LT(wedges, film);
}
