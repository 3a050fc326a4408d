#include <gtest/gtest.h>

#include <algorithm>

#include "common/error_message.hpp"
#include "common/tolerances.hpp"
#include "core/error.hpp"
#include "fixtures.hpp"
#include "mesh/boundary.hpp"
#include "mesh/delaunay.hpp"
#include "mesh/tet_geometry.hpp"

namespace fm = frana::mesh;
namespace ft = frana::test;
using frana::index_t;
using frana::real;
using frana::Vec3;

namespace {
std::vector<index_t> all_ids(const frana::model::ParticleCloud& c) {
    std::vector<index_t> ids(static_cast<std::size_t>(c.size()));
    for (index_t i = 0; i < c.size(); ++i) ids[i] = i;
    return ids;
}
} // namespace

TEST(Delaunay, CubeCornersGiveTetsFillingTheCube) {
    std::vector<Vec3> x;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) x.emplace_back(i, j, k);
    const std::vector<index_t> ids{0, 1, 2, 3, 4, 5, 6, 7};
    fm::Tessellator t;
    fm::TetMesh m;
    t.tessellate(x, ids, 1, m);
    // The 8 cospherical corners of a cube split into 5 or 6 tets, depending on the perturbation.
    EXPECT_GE(m.tets.size(), 5U);
    EXPECT_LE(m.tets.size(), 6U);
    real v = 0;
    for (const auto& tet : m.tets)
        v += fm::signed_volume(x[tet[0]], x[tet[1]], x[tet[2]], x[tet[3]]);
    EXPECT_NEAR(v, 1.0, ft::geometry_eps);
}

TEST(Delaunay, RegularLatticeInCubeHasPositiveTetsAndTheCubeVolume) {
    for (int threads : {1, 2}) {
        const real L = 1.0, h = 0.1;
        auto cloud = ft::cube_cloud(L, h);
        fm::Tessellator t;
        fm::TetMesh m;
        t.tessellate(cloud.position(), all_ids(cloud), threads, m);
        const auto x = cloud.position();
        real total = 0, smallest = 1;
        for (const auto& tet : m.tets) {
            const real v = fm::signed_volume(x[tet[0]], x[tet[1]], x[tet[2]], x[tet[3]]);
            total += v;
            smallest = std::min(smallest, v);
        }
        EXPECT_GT(smallest, 0.0) << threads << " thread(s)";
        EXPECT_NEAR(total, L * L * L, ft::volume_roundoff * L * L * L) << threads << " thread(s)";
    }
}

TEST(Delaunay, NeighboursAreMutualAndHullFacesHaveNone) {
    auto cloud = ft::cube_cloud(1.0, 0.25, frana::model::Lattice::jittered);
    fm::Tessellator t;
    fm::TetMesh m;
    t.tessellate(cloud.position(), all_ids(cloud), 1, m);
    std::size_t hull = 0;
    for (std::size_t e = 0; e < m.tets.size(); ++e)
        for (int i = 0; i < 4; ++i) {
            const index_t nb = m.neighbours[e][i];
            if (nb == frana::invalid_index) {
                ++hull;
                continue;
            }
            const auto& back = m.neighbours[nb];
            EXPECT_NE(std::find(back.begin(), back.end(), static_cast<index_t>(e)), back.end());
        }
    // The hull of the cube is its 6 faces of 4x4 squares, two triangles each.
    EXPECT_EQ(hull, 6U * 16U * 2U);
}

// The tets come out in an order of the tessellation's own, whatever the order of insertion and
// the thread count (CGAL's parallel insertion orders them differently in every run): each
// tet's vertices from the lowest up (orientation kept), the tets by their sorted vertices, and
// the neighbour across face i still opposite vertex i. On the regular lattice, whose cospherical
// cubes the symbolic perturbation splits, and on a jittered one.
TEST(Delaunay, TheSameTetsInTheSameOrderWhateverTheThreadsAndTheInsertionOrder) {
    for (auto lattice : {frana::model::Lattice::cubic, frana::model::Lattice::jittered}) {
        auto cloud = ft::cube_cloud(1.0, 0.1, lattice);
        const auto x = cloud.position();
        std::vector<index_t> ids = all_ids(cloud);
        fm::Tessellator t;
        fm::TetMesh reference;
        t.tessellate(x, ids, 1, reference);
        for (std::size_t e = 0; e < reference.tets.size(); ++e) {
            const auto& v = reference.tets[e];
            ASSERT_LT(v[0], v[1]);
            ASSERT_LT(v[1], std::min(v[2], v[3]));
            ASSERT_GT(fm::signed_volume(x[v[0]], x[v[1]], x[v[2]], x[v[3]]), 0.0);
            const auto sorted = [](frana::Tet q) {
                std::sort(q.begin(), q.end());
                return q;
            };
            if (e > 0) {
                ASSERT_LT(sorted(reference.tets[e - 1]), sorted(v));
            }
            for (int i = 0; i < 4; ++i) {
                const index_t nb = reference.neighbours[e][i];
                if (nb == frana::invalid_index) continue;
                const auto& w = reference.tets[nb];
                for (int j = 0; j < 4; ++j) {
                    if (j != i) {
                        ASSERT_NE(std::find(w.begin(), w.end(), v[j]), w.end());
                    }
                }
                ASSERT_EQ(std::find(w.begin(), w.end(), v[i]), w.end());
            }
        }
        std::reverse(ids.begin(), ids.end());
        for (int threads :
             {1, 2, 2, 2, 2}) { // the third call on two threads times the sequential insertion
            fm::TetMesh m;
            t.tessellate(x, ids, threads, m);
            EXPECT_EQ(m.tets, reference.tets) << threads << " thread(s)";
            EXPECT_EQ(m.neighbours, reference.neighbours) << threads << " thread(s)";
        }
    }
}

TEST(Delaunay, RejectsTooFewNaNDuplicateAndCoplanarPoints) {
    fm::Tessellator t;
    fm::TetMesh m;
    const auto expect_error = [&](std::vector<Vec3> x, const std::string& words) {
        std::vector<index_t> ids(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) ids[i] = static_cast<index_t>(i);
        const std::string what = frana::test::input_error_of([&] { t.tessellate(x, ids, 1, m); });
        EXPECT_NE(what.find(words), std::string::npos) << what << " (expected " << words << ")";
    };
    expect_error({}, "at least 4");
    expect_error({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "at least 4");
    expect_error({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}}, "non-finite");
    expect_error({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, "coincide");
    expect_error({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.3, 0}}, "coplanar");
}
