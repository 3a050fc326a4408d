#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "fixtures.hpp"
#include "mesh/add_remove.hpp"
#include "mesh/advected_domain.hpp"
#include "mesh/alpha_shape.hpp"
#include "mesh/boundary.hpp"
#include "mesh/tet_geometry.hpp"

namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace ft = frana::test;
using frana::index_t;
using frana::real;
using frana::Tet;
using frana::Vec3;

namespace {
constexpr real h = 0.1;

Vec3 centroid(const Tet& t, std::span<const Vec3> x) {
    return 0.25 * (x[t[0]] + x[t[1]] + x[t[2]] + x[t[3]]);
}

/// The sheet of AddRemove.StretchingSheetIsRefinedWithinItsQuota stretched along x and y by
/// 7 % per remesh for ten remeshes, with no nodes added: the fraction of the stretched volume
/// the last mesh keeps, and the tets the last mesh's edges kept on the way.
struct Stretched {
    real kept = 0;
    index_t remembered = 0;
};

Stretched stretched_sheet(const frana::mesh::AlphaShapeParams& alpha_shape) {
    constexpr real f = 1.07;
    constexpr int n = 10, rounds = 10;
    auto cloud = ft::sheet_cloud(n, h);
    auto params = ft::mesher_params(h);
    params.alpha_shape = alpha_shape;
    fm::Mesher mesher(params);
    real volume0 = fm::kept_volume(mesher.remesh(cloud, fmo::Solids{}), cloud.position());
    Stretched out;
    for (int r = 0; r < rounds; ++r) {
        for (index_t i = 0; i < cloud.size(); ++i) {
            cloud.position()[i].x() *= f;
            cloud.position()[i].y() *= f;
        }
        volume0 *= f * f;
        mesher.remember_domain(cloud.position());
        mesher.follow_domain({}, cloud.size());
        out.remembered += mesher.remesh(cloud, fmo::Solids{}).remembered_kept;
    }
    out.kept = fm::kept_volume(mesher.mesh(), cloud.position()) / volume0;
    return out;
}

/// A jittered cube of side L meshed once, and its kept tets captured as the last mesh.
struct CapturedCube {
    explicit CapturedCube(real L)
        : cloud(ft::cube_cloud(L, h, fmo::Lattice::jittered)), mesher(ft::mesher_params(h)) {
        domain.capture(mesher.remesh(cloud, fmo::Solids{}), cloud.position());
    }
    fmo::ParticleCloud cloud;
    fm::Mesher mesher;
    fm::AdvectedDomain domain;
};

} // namespace

TEST(AdvectedDomain, HoldsTheCentroidsOfItsTetsAndNoPointOutsideTheBody) {
    CapturedCube cube(1.0);
    auto& cloud = cube.cloud;
    const fm::TetMesh& mesh = cube.mesher.mesh();
    fm::AdvectedDomain& domain = cube.domain;
    const auto x = cloud.position();
    index_t outside = 0, tested = 0;
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        EXPECT_TRUE(domain.contains(t, centroid(t, x)));
        // The centroid pushed 0.6 h beyond the cube through the nearest face of the box.
        const Vec3 c = centroid(t, x);
        if (c.x() < 0.1) {
            ++tested;
            outside += !domain.contains(t, Vec3(-0.6 * h, c.y(), c.z()));
        }
    }
    EXPECT_GT(tested, 100);
    EXPECT_EQ(outside, tested);
}

TEST(AdvectedDomain, FollowsTheNodesThroughARemoval) {
    // Every third node goes; the captured tets keep their places, found through any surviving
    // vertex, and a tet all of whose vertices went is found by none.
    CapturedCube cube(0.6);
    auto& cloud = cube.cloud;
    const fm::TetMesh& mesh = cube.mesher.mesh();
    fm::AdvectedDomain& domain = cube.domain;
    const std::vector<Vec3> before(cloud.position().begin(), cloud.position().end());
    std::vector<char> remove(static_cast<std::size_t>(cloud.size()), 0);
    for (std::size_t i = 0; i < remove.size(); i += 3) remove[i] = 1;
    const std::vector<index_t> new_index = cloud.remove(remove);
    fmo::NodeInit added;
    added.position = Vec3::Constant(0.3);
    cloud.add(added);
    domain.renumber(new_index, cloud.size());
    index_t found = 0, with_survivor = 0;
    for (index_t e : mesh.kept) {
        Tet t = mesh.tets[e];
        const Vec3 c = centroid(t, before);
        bool survivor = false;
        for (index_t& v : t) {
            v = new_index[v];
            survivor = survivor || v != frana::invalid_index;
            if (v == frana::invalid_index) v = cloud.size() - 1; // the new node: not captured
        }
        with_survivor += survivor;
        found += domain.contains(t, c);
    }
    EXPECT_GT(with_survivor, 0);
    EXPECT_EQ(found, with_survivor);
}

TEST(AdvectedDomain, StretchingSheetKeepsTheVolumeItWasMovedTo) {
    // The stretched sheet (stretched_sheet). The advected domain is the last mesh stretched, which
    // has exactly the volume of the stretched sheet: each remesh keeps what it covers, while the
    // alpha test alone drops the stretched tets and the sheet tears: after ten rounds the cells
    // are 1.97 h x 1.97 h x h, whose circumradius, 1.52 h, is past alpha h = 1.4 h (and below
    // advected_alpha h = 2 h).
    const auto stretch = [](real advected_alpha) {
        fm::AlphaShapeParams p;
        p.advected_alpha = advected_alpha;
        return stretched_sheet(p).kept;
    };
    // volume0 is the kept volume at t = 0 carried by the stretching; without the memory the
    // remesh forgets it.
    const real without = stretch(0), with = stretch(2.0);
    std::printf("stretched sheet: kept %.3f of its volume without the advected domain, %.3f with\n",
                without, with);
    EXPECT_GT(with, 0.97);
    EXPECT_LT(without, 0.9);
}

TEST(AdvectedDomain, KnowsTheEdgesOfTheLastMeshThroughARemoval) {
    // Every edge of a kept tet is known, and no pair that no kept tet joins is; after a removal
    // the survivors' edges are found under their new indices, and a new node has none.
    CapturedCube cube(0.4);
    auto& cloud = cube.cloud;
    const fm::TetMesh& mesh = cube.mesher.mesh();
    fm::AdvectedDomain& domain = cube.domain;
    std::vector<std::vector<char>> joined(static_cast<std::size_t>(cloud.size()),
                                          std::vector<char>(cloud.size(), 0));
    for (index_t e : mesh.kept) {
        const Tet& t = mesh.tets[e];
        EXPECT_TRUE(domain.has_all_edges(t));
        for (const auto& k : fm::tet_edges) joined[t[k[0]]][t[k[1]]] = joined[t[k[1]]][t[k[0]]] = 1;
    }
    index_t wrong = 0, pairs = 0;
    for (index_t a = 0; a < cloud.size(); ++a)
        for (index_t b = a + 1; b < cloud.size(); ++b) {
            wrong += domain.has_edge(a, b) != (joined[a][b] != 0);
            pairs += joined[a][b];
        }
    EXPECT_GT(pairs, 300);
    EXPECT_EQ(wrong, 0);

    std::vector<char> remove(static_cast<std::size_t>(cloud.size()), 0);
    remove[0] = 1;
    const std::vector<index_t> new_index = cloud.remove(remove);
    fmo::NodeInit added;
    added.position = Vec3::Constant(0.2);
    cloud.add(added);
    domain.renumber(new_index, cloud.size());
    wrong = 0;
    for (index_t a = 1; a < static_cast<index_t>(joined.size()); ++a)
        for (index_t b = a + 1; b < static_cast<index_t>(joined.size()); ++b)
            wrong += domain.has_edge(new_index[a], new_index[b]) != (joined[a][b] != 0);
    EXPECT_EQ(wrong, 0);
    for (index_t a = 0; a + 1 < cloud.size(); ++a)
        EXPECT_FALSE(domain.has_edge(a, cloud.size() - 1));
}

TEST(AdvectedDomain, StretchingSheetKeepsItsVolumeByTheLastMeshsEdges) {
    // The sheet of StretchingSheetKeepsTheVolumeItWasMovedTo, kept by the edge memory alone:
    // the stretch keeps the lattice's connectivity, so every stretched tet joins nodes the last
    // mesh joined and stays while R <= memory_alpha h. Past the cap the sheet tears as without
    // any memory: at 1.4 h the cap is the alpha test itself.
    const auto stretch = [](real memory_alpha) {
        fm::AlphaShapeParams p;
        p.memory_alpha = memory_alpha;
        const Stretched r = stretched_sheet(p);
        std::printf("memory_alpha %.1f: kept %.3f of the stretched volume, %d tets by the edges\n",
                    memory_alpha, r.kept, static_cast<int>(r.remembered));
        return r.kept;
    };
    const real without = stretch(0), capped = stretch(1.4), with = stretch(2.0);
    EXPECT_GT(with, 0.97);
    EXPECT_LT(without, 0.9);
    EXPECT_NEAR(capped, without, 1e-12);
}

TEST(AlphaShape, SplashVelocitiesAreThoseThatOpenATetIncoherently) {
    const std::array<Vec3, 4> x = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    const Vec3 c = 0.25 * (x[0] + x[1] + x[2] + x[3]);
    std::array<Vec3, 4> out, in, body, jet;
    for (int i = 0; i < 4; ++i) {
        out[i] = x[i] - c;                           // thrown apart from the centre
        in[i] = c - x[i];                            // drawn together
        body[i] = Vec3(2, 0, -1) + 0.1 * (x[i] - c); // one body, slightly spreading
        jet[i] = Vec3(0, 0, 1 + 3 * x[i].z());       // stretched along its axis: speeds 1 and 4
    }
    // The volume rate is that of the linear field: divergence 3 / 0.3 / 3 times the volume.
    const real v = fm::signed_volume(x[0], x[1], x[2], x[3]);
    EXPECT_NEAR(fm::volume_rate(x[0], x[1], x[2], x[3], out[0], out[1], out[2], out[3]), 3 * v,
                1e-14);
    EXPECT_NEAR(fm::volume_rate(x[0], x[1], x[2], x[3], jet[0], jet[1], jet[2], jet[3]), 3 * v,
                1e-14);
    EXPECT_TRUE(fm::splash_velocities(x, out));
    EXPECT_FALSE(fm::splash_velocities(x, in));
    EXPECT_FALSE(fm::splash_velocities(x, body));
    EXPECT_TRUE(fm::splash_velocities(x, jet)); // one node 4 times as fast as another
}

TEST(AlphaShape, NewTetOfSurfaceNodesFlyingApartIsDroppedAsASplash) {
    // A corner tet 0123 and a flying node 4 far away; then node 4 comes to face 123 from the
    // other side, so that the next tessellation has the new tet 1234, all of whose nodes were on
    // the free surface or isolated. Flying away from the face, 4 makes it a splash and it is
    // dropped; moving with the others it is kept, as it is with drop_splash off. The old tet
    // 0123 is kept throughout: the last mesh had its edges.
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(h, 0, 0), Vec3(0, h, 0), Vec3(0, 0, h),
                                 Vec3::Constant(5 * h)};
    const auto run = [&](bool drop, const Vec3& v4) {
        fmo::ParticleCloud cloud;
        for (const Vec3& q : p) {
            fmo::NodeInit node;
            node.position = q;
            cloud.add(node);
        }
        auto params = ft::mesher_params(h);
        params.alpha_shape.drop_splash = drop;
        fm::Mesher mesher(params);
        const auto& first = mesher.remesh(cloud, fmo::Solids{});
        EXPECT_EQ(first.kept_count(), 1);
        EXPECT_TRUE(cloud.has(4, fmo::NodeFlag::isolated));
        mesher.remember_domain(cloud.position());
        cloud.position()[4] = Vec3::Constant(1.05 * h); // beyond the circumsphere of 0123
        for (index_t i = 0; i < 4; ++i) cloud.velocity()[i] = Vec3(1, 0, 0);
        cloud.velocity()[4] = v4;
        const auto& m = mesher.remesh(cloud, fmo::Solids{});
        return std::pair{m.kept_count(), m.splash_dropped};
    };
    const auto kept = [](index_t n, index_t splash) { return std::pair{n, splash}; };
    EXPECT_EQ(run(false, Vec3(2, 1, 1)), kept(2, 0));
    EXPECT_EQ(run(true, Vec3(1, 0, 0)), kept(2, 0));
    EXPECT_EQ(run(true, Vec3(2, 1, 1)), kept(1, 1));
}

TEST(AdvectedDomain, TakesTheFixedNodesAsOneBodyForTheContacts) {
    // Floor nodes 0-5 (fixed) and moving nodes 6-9; the last mesh had tets 0126 and 6789.
    // Node 6 touched the floor, so its new edges to floor nodes 3, 4, 5 are contacts it had;
    // node 7 never touched the floor.
    std::vector<fmo::Flags> flags(10, 0);
    for (int i = 0; i < 6; ++i) flags[static_cast<std::size_t>(i)] = fmo::basal;
    fm::AdvectedDomainData data;
    data.x.assign(10, Vec3::Zero());
    data.tets = {Tet{0, 1, 2, 6}, Tet{6, 7, 8, 9}};
    for (index_t i = 0; i < 10; ++i) data.captured_of.push_back(i);
    fm::AdvectedDomain domain;
    domain.restore(std::move(data));
    domain.find_contacts(flags);
    EXPECT_TRUE(domain.has_all_contacts(Tet{3, 4, 5, 6}, flags));
    EXPECT_FALSE(domain.has_all_edges(Tet{3, 4, 5, 6}));
    EXPECT_FALSE(domain.has_all_contacts(Tet{3, 4, 5, 7}, flags));
    EXPECT_TRUE(domain.has_all_contacts(Tet{6, 7, 8, 9}, flags));
    EXPECT_FALSE(domain.has_all_contacts(Tet{6, 7, 8, 0}, flags));
    EXPECT_TRUE(domain.has_edge(7, 8));
    EXPECT_FALSE(domain.has_all_contacts(Tet{6, 7, 8, 5}, flags)); // 5-7 is a new contact
}
