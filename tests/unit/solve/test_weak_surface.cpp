// The Robin term of the weak free surface (solve/weak_surface.hpp) on one face: c / delta times
// the face's P1 mass matrix, A/12 (1 + delta_ij), on its three nodes, and its product with a
// pressure. Sums of a few terms: 1e-15 of the entries.
#include <gtest/gtest.h>

#include <cmath>

#include "fem/P1Pattern.hpp"
#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"
#include "solve/weak_surface.hpp"

namespace {

using frana::index_t;
using frana::real;
using frana::Vec3;

TEST(WeakSurface, FaceTermIsTheFacesMassMatrixOverDelta) {
    frana::model::ParticleCloud cloud;
    for (const Vec3& x : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}) {
        frana::model::NodeInit n;
        n.position = x;
        n.material = 0;
        cloud.add(n);
    }
    frana::mesh::TetMesh mesh;
    mesh.tets = {{0, 1, 2, 3}};
    mesh.kept = {0};
    mesh.h = 0.2;
    mesh.boundary_faces = {{1, 2, 3}, {0, 2, 1}};
    mesh.free_surface_face = {1, 0}; // the slanted face faces air, the floor a solid
    mesh.boundary_face_element = {0, 0};
    frana::solve::StepState s;
    s.dofs.assign(mesh, cloud.size());
    s.pattern.build(mesh, s.dofs);
    s.resize(s.dofs.size());
    frana::fem::CsrMatrix A;
    std::vector<frana::fem::Mat4> buffer;
    s.pattern.assemble_matrix(
        A, [](index_t) { return frana::fem::Mat4::Zero().eval(); }, buffer);

    frana::solve::WeakSurface surface;
    surface.prepare(mesh, cloud, s);
    ASSERT_EQ(surface.faces(), 1);
    EXPECT_DOUBLE_EQ(surface.delta(), 0.1);
    const real area = std::sqrt(3.0) / 2, c = 3.0;
    const real unit = c * area / (12 * 0.1);
    std::vector<real> p(4, 0.0);
    p[static_cast<std::size_t>(s.dofs.equation(1))] = 1;
    p[static_cast<std::size_t>(s.dofs.equation(2))] = 2;
    p[static_cast<std::size_t>(s.dofs.equation(3))] = 4;
    EXPECT_FALSE(surface.on_surface(s.dofs.equation(0)));
    for (index_t node = 1; node <= 3; ++node) {
        const index_t eq = s.dofs.equation(node);
        ASSERT_TRUE(surface.on_surface(eq));
        const real product = surface.add_row(A, eq, p, [&](index_t) { return c; });
        real expected = 0;
        for (index_t other = 1; other <= 3; ++other) {
            const index_t j = s.dofs.equation(other);
            const real entry = (other == node ? 2 : 1) * unit;
            EXPECT_NEAR(A.value[A.find(eq, j)], entry, 1e-15) << node << " " << other;
            expected += entry * p[static_cast<std::size_t>(j)];
        }
        EXPECT_EQ(A.value[A.find(eq, s.dofs.equation(0))], 0.0);
        EXPECT_NEAR(product, expected, 1e-14);
    }
}

} // namespace
