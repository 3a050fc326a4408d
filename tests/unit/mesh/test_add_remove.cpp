#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/tolerances.hpp"
#include "fixtures.hpp"
#include "mesh/add_remove.hpp"
#include "mesh/boundary.hpp"

namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace ft = frana::test;
using frana::index_t;
using frana::real;
using frana::Vec3;

namespace {
constexpr real L = 1.0, h = 0.1;

fm::AddRemoveParams params() {
    fm::AddRemoveParams p;
    p.spacing = h;
    return p;
}

/// With the free-surface removal distance and the node budget of a case that sets
/// numerics.r_min_surface = 0.3 and numerics.node_budget = true.
fm::AddRemoveParams conservative() {
    fm::AddRemoveParams p = params();
    p.r_min_surface = 0.3;
    p.node_budget = true;
    return p;
}

/// Adds a node 0.2 h along x from each node of the sheet's middle layer (z = h) with lo <= x, y
/// <= hi; returns how many.
index_t crowd_middle_layer(fmo::ParticleCloud& cloud, real lo, real hi) {
    const index_t n = cloud.size();
    index_t added = 0;
    for (index_t i = 0; i < n; ++i) {
        const Vec3 x = cloud.position()[i];
        if (std::abs(x.z() - h) > 0.2 * h || x.x() < lo || x.x() > hi || x.y() < lo || x.y() > hi)
            continue;
        fmo::NodeInit node;
        node.position = x + Vec3(0.2 * h, 0, 0);
        node.material = 0;
        cloud.add(node);
        ++added;
    }
    return added;
}

/// Nodes of the slab 0.3 < x < 0.7 at least `margin` inside the cube.
bool in_middle_slab(const Vec3& p, real margin = h / 2) {
    return p.x() > 0.3 && p.x() < 0.7 && (p.array() > margin).all() &&
           (p.array() < L - margin).all();
}

/// Remeshes and applies add/remove `rounds` times; returns the final kept volume.
real settle(fmo::ParticleCloud& cloud, int rounds) {
    fm::Mesher mesher(ft::mesher_params(h));
    for (int k = 0; k < rounds; ++k) {
        const auto& m = mesher.remesh(cloud, fmo::Solids{});
        fm::add_remove_particles(cloud, m, fmo::Solids{}, params());
    }
    return fm::kept_volume(mesher.remesh(cloud, fmo::Solids{}), cloud.position());
}
} // namespace

TEST(AddRemove, PristineLatticeIsLeftAlone) {
    auto cloud = ft::cube_cloud(L, h);
    const index_t n0 = cloud.size();
    fm::Mesher mesher(ft::mesher_params(h));
    const auto counts = fm::add_remove_particles(cloud, mesher.remesh(cloud, fmo::Solids{}),
                                                 fmo::Solids{}, params());
    EXPECT_EQ(counts.added, 0);
    EXPECT_EQ(counts.removed, 0);
    EXPECT_EQ(cloud.size(), n0);
}

TEST(AddRemove, CompressedLatticeLosesTheCrowdingNodesOnly) {
    // Every interior node of the middle slab gets a second node 0.25 h from it: the slab is
    // compressed to twice the target density.
    auto cloud = ft::cube_cloud(L, h);
    const index_t n0 = cloud.size();
    const real v0 = L * L * L;
    for (index_t i = 0; i < n0; ++i)
        if (in_middle_slab(cloud.position()[i])) {
            fmo::NodeInit n;
            n.position = cloud.position()[i] + Vec3(0.25 * h, 0.1 * h, 0.05 * h);
            n.material = 0;
            cloud.add(n);
        }
    ASSERT_GT(cloud.size(), n0 + n0 / 10);
    const real v = settle(cloud, 2);
    EXPECT_NEAR(static_cast<real>(cloud.size()) / n0, 1.0, ft::add_remove_count);
    EXPECT_NEAR(v / v0, 1.0, ft::add_remove_volume);
}

TEST(AddRemove, StretchedLatticeIsRefilled) {
    // The middle slab stretched to twice the spacing along x: every other interior plane of
    // nodes is missing there, except next to the cube's faces (tets with a free-surface node
    // are not refined).
    auto cloud = ft::cube_cloud(L, h);
    const index_t n0 = cloud.size();
    std::vector<char> gone(static_cast<std::size_t>(n0), 0);
    for (index_t i = 0; i < n0; ++i) {
        const Vec3& p = cloud.position()[i];
        const int plane = static_cast<int>(std::lround(p.x() / h));
        gone[i] = in_middle_slab(p, 1.5 * h) && plane % 2 == 0;
    }
    cloud.remove(gone);
    ASSERT_LT(cloud.size(), n0 - n0 / 20);
    const real v = settle(cloud, 3);
    EXPECT_NEAR(static_cast<real>(cloud.size()) / n0, 1.0, ft::add_remove_count);
    EXPECT_NEAR(v / (L * L * L), 1.0, ft::add_remove_volume);
}

TEST(AddRemove, NewNodeInterpolatesVelocityAndPressure) {
    // A single tet of four moving nodes with edges of 3 h gets one node at its centroid.
    fmo::ParticleCloud cloud;
    const std::array<Vec3, 4> x{Vec3(0, 0, 0), Vec3(3 * h, 0, 0), Vec3(0, 3 * h, 0),
                                Vec3(0, 0, 3 * h)};
    for (int k = 0; k < 4; ++k) {
        fmo::NodeInit n;
        n.position = x[k];
        n.velocity = Vec3(k, 2 * k, 0);
        n.pressure = 100.0 * k;
        n.material = k == 0 ? 1 : 0;
        cloud.add(n);
    }
    fm::Mesher mesher(ft::mesher_params(h, 100.0));
    const fm::TetMesh& mesh = mesher.remesh(cloud, fmo::Solids{});
    // All four nodes are on the free surface, where nothing is added without a quota; below
    // they are taken as interior nodes of a larger body.
    EXPECT_TRUE(fm::nodes_to_add(cloud, mesh, fmo::Solids{}, params()).empty());
    // On the surface it takes a quota for the tet's material (0: three of its four nodes).
    auto quota = params();
    quota.surface_quota = {0, 1};
    EXPECT_TRUE(fm::nodes_to_add(cloud, mesh, fmo::Solids{}, quota).empty());
    quota.surface_quota = {1, 0};
    EXPECT_EQ(fm::nodes_to_add(cloud, mesh, fmo::Solids{}, quota).size(), 1U);
    for (index_t k = 0; k < 4; ++k) cloud.set(k, fmo::NodeFlag::free_surface, false);
    const auto add = fm::nodes_to_add(cloud, mesh, fmo::Solids{}, params());
    ASSERT_EQ(add.size(), 1U);
    EXPECT_NEAR((add[0].position - 0.75 * h * Vec3::Ones()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((add[0].velocity - Vec3(1.5, 3.0, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(add[0].pressure, 150.0, 1e-12);
    EXPECT_EQ(add[0].material, 0);
}

TEST(AddRemove, NodeTooCloseToAWallNodeIsRemovedNotTheWallNode) {
    auto cloud = ft::cube_cloud(L, h);
    index_t inner = 0;
    for (index_t i = 0; i < cloud.size(); ++i)
        if ((cloud.position()[i] - Vec3(0.5, 0.5, 0.5)).norm() <
            (cloud.position()[inner] - Vec3(0.5, 0.5, 0.5)).norm())
            inner = i;
    fmo::NodeInit w;
    w.position = cloud.position()[inner] + Vec3(0.2 * h, 0.2 * h, -0.1 * h);
    w.flags = fmo::NodeFlag::wall;
    const index_t wall = cloud.add(w);
    fm::Mesher mesher(ft::mesher_params(h));
    const auto remove = fm::nodes_too_close(cloud, mesher.remesh(cloud, fmo::Solids{}), params());
    EXPECT_EQ(remove[wall], 0);
    EXPECT_EQ(remove[inner], 1);
    EXPECT_EQ(std::count(remove.begin(), remove.end(), 1), 1);
}

TEST(AddRemove, ThinSheetLosesNoNodeToRemoval) {
    // A sheet two layers thick: every node is on its surface with no interior node beside it.
    // Crowding nodes 0.2 h from some of its nodes are within r_min_surface h, and still none of
    // the sheet's nodes goes. The same crowding in the middle layer of a three-layer sheet
    // (interior nodes) is thinned.
    fmo::ParticleCloud two;
    for (index_t i = 0; i < ft::sheet_cloud(8, h).size(); ++i) {
        const Vec3 x = ft::sheet_cloud(8, h).position()[i];
        if (x.z() > 1.5 * h) continue;
        fmo::NodeInit n;
        n.position = x;
        n.material = 0;
        two.add(n);
    }
    const index_t n_two = two.size();
    for (index_t i = 0; i < n_two; i += 7) {
        fmo::NodeInit n;
        n.position = two.position()[i] + Vec3(0.2 * h, 0, 0);
        n.material = 0;
        two.add(n);
    }
    fm::Mesher mesher(ft::mesher_params(h));
    const auto remove = fm::nodes_too_close(two, mesher.remesh(two, fmo::Solids{}), conservative());
    EXPECT_EQ(std::count(remove.begin(), remove.end(), 1), 0);

    auto three = ft::sheet_cloud(8, h);
    const index_t crowded = crowd_middle_layer(three, 3 * h, 5 * h);
    ASSERT_GT(crowded, 0);
    const auto thinned =
        fm::nodes_too_close(three, mesher.remesh(three, fmo::Solids{}), conservative());
    EXPECT_EQ(std::count(thinned.begin(), thinned.end(), 1), crowded);

    // Its top layer is on the surface, backed by the middle layer: a node crowded at 0.35 h
    // (within r_min h) stays, one at 0.25 h (within r_min_surface h) goes.
    for (const real d : {0.35 * h, 0.25 * h}) {
        auto top = ft::sheet_cloud(8, h);
        index_t middle = 0;
        for (index_t i = 0; i < top.size(); ++i)
            if ((top.position()[i] - Vec3(4 * h, 4 * h, 2 * h)).norm() <
                (top.position()[middle] - Vec3(4 * h, 4 * h, 2 * h)).norm())
                middle = i;
        fmo::NodeInit n;
        n.position = top.position()[middle] + Vec3(d, 0, 0);
        n.material = 0;
        const index_t extra = top.add(n);
        const auto r = fm::nodes_too_close(top, mesher.remesh(top, fmo::Solids{}), conservative());
        ASSERT_TRUE(top.has(middle, fmo::NodeFlag::free_surface));
        EXPECT_EQ(r[middle] + r[extra], d < 0.3 * h ? 1 : 0) << d / h;
    }
}

TEST(AddRemove, NodeBudgetReaddsTheRemovedNodesInStretchedSurfaceTets) {
    // A three-layer sheet stretched 1.5 times in its plane: every tet has a free-surface node,
    // so the refinement of the interior adds nothing. Crowding nodes in its middle layer are
    // removed; with the node budget as many are added in its stretched tets, without it none.
    auto cloud = ft::sheet_cloud(8, h);
    const index_t n0 = cloud.size();
    for (index_t i = 0; i < n0; ++i) {
        cloud.position()[i].x() *= 1.5;
        cloud.position()[i].y() *= 1.5;
    }
    ASSERT_GT(crowd_middle_layer(cloud, 4 * h, 8 * h), 0);
    for (const bool budget : {false, true}) {
        auto c = cloud;
        fm::Mesher mesher(ft::mesher_params(h, 2.5));
        auto p = conservative();
        p.node_budget = budget;
        const auto counts =
            fm::add_remove_particles(c, mesher.remesh(c, fmo::Solids{}), fmo::Solids{}, p);
        ASSERT_GT(counts.removed, 0);
        EXPECT_EQ(counts.added, budget ? counts.removed : 0) << "budget " << budget;
        EXPECT_EQ(counts.removed_by_material, std::vector<index_t>{counts.removed});
    }
}

TEST(AddRemove, SurfaceQuotaIsTheMissingVolumeInWholeNodes) {
    // A cube of 11^3 nodes: its kept volume is L^3 over 1331 active nodes. A reference 10 %
    // larger misses 0.1 L^3, that is floor(133.1) = 133 nodes' volumes; five flying nodes of
    // the material count for five of them. A material at or above its reference gets none.
    auto cloud = ft::cube_cloud(L, h);
    fm::Mesher mesher(ft::mesher_params(h));
    const auto& mesh = mesher.remesh(cloud, fmo::Solids{});
    const auto volumes = fm::kept_volume_by_material(mesh, cloud, 1);
    ASSERT_NEAR(volumes[0], L * L * L, 1e-12);
    const index_t active = cloud.count(fmo::NodeFlag::active);
    ASSERT_EQ(active, 1331);
    EXPECT_EQ(fm::surface_quota(cloud, volumes, std::vector<real>{1.1 * volumes[0]})[0], 133);
    EXPECT_EQ(fm::surface_quota(cloud, volumes, std::vector<real>{volumes[0]})[0], 0);
    EXPECT_EQ(fm::surface_quota(cloud, volumes, std::vector<real>{0.5 * volumes[0]})[0], 0);
    for (int k = 0; k < 5; ++k) {
        fmo::NodeInit n;
        n.position = Vec3(2 * L + k, 0, 0);
        n.material = 0;
        cloud.set(cloud.add(n), fmo::NodeFlag::isolated, true);
    }
    EXPECT_EQ(fm::surface_quota(cloud, volumes, std::vector<real>{1.1 * volumes[0]})[0], 128);
}

TEST(AddRemove, StretchingSheetIsRefinedWithinItsQuota) {
    // A sheet three nodes thick (jittered by 0.05 h) stretched along x and y by 7 % per round
    // for ten rounds (to 1.97 times its size) at the thickness it had, refined after each:
    // every tet but a few has a free-surface node, so without a quota almost nothing is
    // added, the nodes drift apart and the alpha shape drops the stretched tets. With the
    // quota of the sheet's volume at that size, the surface refinement adds nodes, never more
    // than the quota allows, and the sheet keeps more than twice the volume it keeps without.
    // (Centroids of tets that span two layers land between them: a prescribed stretching
    // outruns the refinement; in a flow the solver moves the new nodes apart.)
    constexpr real W = 1.0, f = 1.07;
    constexpr int rounds = 10;
    const fmo::ParticleCloud sheet = ft::sheet_cloud(static_cast<int>(std::lround(W / h)), h);
    struct Result {
        real volume = 0;                     ///< kept volume over the sheet's at its final size
        index_t added = 0;                   ///< nodes added over the rounds
        index_t in_surface_tets_allowed = 0; ///< the sum of the quotas
    };
    const auto stretch = [&](bool quota) {
        auto cloud = sheet;
        fm::Mesher mesher(ft::mesher_params(h));
        real area = W * W;
        Result result;
        for (int r = 0; r < rounds; ++r) {
            for (index_t i = 0; i < cloud.size(); ++i) {
                cloud.position()[i].x() *= f;
                cloud.position()[i].y() *= f;
            }
            area *= f * f;
            const auto& m = mesher.remesh(cloud, fmo::Solids{});
            auto p = params();
            if (quota)
                p.surface_quota = fm::surface_quota(cloud, fm::kept_volume_by_material(m, cloud, 1),
                                                    std::vector<real>{area * 2 * h});
            const index_t allowed = p.surface_quota.empty() ? 0 : p.surface_quota[0];
            const auto interior =
                static_cast<index_t>(fm::nodes_to_add(cloud, m, fmo::Solids{}, params()).size());
            const index_t added = fm::add_remove_particles(cloud, m, fmo::Solids{}, p).added;
            EXPECT_LE(added, interior + allowed) << "round " << r;
            result.added += added;
            result.in_surface_tets_allowed += allowed;
        }
        result.volume =
            fm::kept_volume(mesher.remesh(cloud, fmo::Solids{}), cloud.position()) / (area * 2 * h);
        return result;
    };
    const Result without = stretch(false), with = stretch(true);
    std::printf("stretching sheet: kept volume %.4f of the sheet's without the quota (%lld nodes "
                "added), %.4f with it (%lld added, quotas %lld)\n",
                without.volume, static_cast<long long>(without.added), with.volume,
                static_cast<long long>(with.added),
                static_cast<long long>(with.in_surface_tets_allowed));
    EXPECT_LT(without.added, 10);
    EXPECT_GT(with.added, 10 * without.added);
    EXPECT_GT(with.volume, 2 * without.volume);
    EXPECT_LT(with.volume, 1.0 + 0.01);
}
