// The known rows of the pressure system (solve/PressureConstraints.hpp): the free surface's
// increment releases p^n over surface_release steps, and one row of each group of solved rows
// that no element joins to the free surface is pinned (dp = 0), so that the pressure equation
// has a unique solution. Exact arithmetic on small index sets: the assertions are equalities.
#include <gtest/gtest.h>

#include "mesh/TetMesh.hpp"
#include "solve/PressureConstraints.hpp"

namespace fm = frana::mesh;
namespace fs = frana::solve;
using frana::index_t;

namespace {

/// A step over `tets` (node i = equation i) with the free-surface nodes `surface` and p^n.
fs::StepState step(const fm::TetMesh& mesh, index_t nodes, const std::vector<index_t>& surface,
                   const std::vector<double>& p_old) {
    fs::StepState s;
    s.dofs.assign(mesh, nodes);
    s.pattern.build(mesh, s.dofs);
    s.resize(s.dofs.size());
    for (index_t i : surface) s.free_surface[s.dofs.equation(i)] = 1;
    for (index_t i = 0; i < nodes; ++i) s.p_old[s.dofs.equation(i)] = p_old[i];
    return s;
}

fm::TetMesh tets(const std::vector<frana::Tet>& list) {
    fm::TetMesh mesh;
    mesh.tets = list;
    for (index_t k = 0; k < static_cast<index_t>(list.size()); ++k) mesh.kept.push_back(k);
    return mesh;
}

} // namespace

TEST(PressureConstraints, FreeSurfaceReleasesItsPressureOverTheGivenSteps) {
    // Two tets sharing face 1-2-3; nodes 0 and 4 on the free surface, joined to the rest.
    const auto mesh = tets({{0, 1, 2, 3}, {1, 2, 3, 4}});
    const auto s = step(mesh, 5, {0, 4}, {400, 10, 20, 30, -100});
    fs::PressureConstraints c;
    EXPECT_EQ(c.impose(s, 2.0, false), 0);
    EXPECT_TRUE(c.known(s.dofs.equation(0)));
    EXPECT_TRUE(c.known(s.dofs.equation(4)));
    EXPECT_FALSE(c.known(s.dofs.equation(2)));
    EXPECT_EQ(c.increment(s.dofs.equation(0)), -200.0); // half of p^n per step
    EXPECT_EQ(c.increment(s.dofs.equation(4)), 50.0);
}

TEST(PressureConstraints, APocketWithNoFreeSurfaceIsPinnedOnce) {
    // Tets 0-1-2-3 and 1-2-3-4 touch surface node 0; tets 5-6-7-8 and 6-7-8-9 form a second
    // group that no element joins to the free surface: exactly one of its rows is pinned.
    const auto mesh = tets({{0, 1, 2, 3}, {1, 2, 3, 4}, {5, 6, 7, 8}, {6, 7, 8, 9}});
    const auto s = step(mesh, 10, {0}, std::vector<double>(10, 100.0));
    fs::PressureConstraints c;
    EXPECT_EQ(c.impose(s, 1.0, false), 1);
    int pinned = 0;
    for (index_t i = 5; i <= 9; ++i) {
        const index_t eq = s.dofs.equation(i);
        if (c.known(eq)) {
            ++pinned;
            EXPECT_EQ(c.increment(eq), 0.0); // held at p^n
        }
    }
    EXPECT_EQ(pinned, 1);
    for (index_t i = 1; i <= 4; ++i) EXPECT_FALSE(c.known(s.dofs.equation(i)));
}

TEST(PressureConstraints, WeakSurfaceSolvesTheSurfaceRowsAndStillPinsPockets) {
    // The same two groups with the weak free surface: no surface row is known, and the pocket
    // with no surface node is still pinned once.
    const auto mesh = tets({{0, 1, 2, 3}, {1, 2, 3, 4}, {5, 6, 7, 8}, {6, 7, 8, 9}});
    const auto s = step(mesh, 10, {0}, std::vector<double>(10, 100.0));
    fs::PressureConstraints c;
    EXPECT_EQ(c.impose(s, 2.0, true), 1);
    EXPECT_FALSE(c.known(s.dofs.equation(0)));
    int known = 0;
    for (index_t i = 0; i < 10; ++i) known += c.known(s.dofs.equation(i)) ? 1 : 0;
    EXPECT_EQ(known, 1);
}
