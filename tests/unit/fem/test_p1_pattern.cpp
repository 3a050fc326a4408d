#include <gtest/gtest.h>

#include "common/tolerances.hpp"
#include "core/parallel.hpp"
#include "fem/DofMap.hpp"
#include "fem/P1Pattern.hpp"
#include "fem/dirichlet.hpp"
#include "fem/tet_kernels.hpp"
#include "unit/mesh/fixtures.hpp"

namespace fe = frana::fem;
namespace fm = frana::mesh;
namespace fmo = frana::model;
namespace ft = frana::test;
using frana::index_t;
using frana::real;
using frana::Vec3;

namespace {

struct Problem {
    fmo::ParticleCloud cloud = ft::cube_cloud(1.0, 0.125, fmo::Lattice::jittered);
    fm::Mesher mesher{ft::mesher_params(0.125)};
    const fm::TetMesh& mesh;
    fe::DofMap dofs;
    fe::P1Pattern pattern;
    Problem() : mesh(mesher.remesh(cloud, fmo::Solids{})), dofs(mesh, cloud.size()) {
        pattern.build(mesh, dofs);
    }
    [[nodiscard]] fe::TetGeometry geometry(index_t k) const {
        const auto& t = mesh.kept_tet(k);
        const auto x = cloud.position();
        return fe::tet_geometry(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
    }
    void laplacian(fe::CsrMatrix& A) const {
        std::vector<fe::Mat4> buffer;
        pattern.assemble_matrix(
            A, [&](index_t k) -> fe::Mat4 { return fe::laplacian(geometry(k)); }, buffer);
    }
};

} // namespace

TEST(P1Pattern, AssembledLaplacianMatchesDenseAssemblyAndIsSymmetric) {
    const Problem p;
    fe::CsrMatrix A;
    p.laplacian(A);
    // Independent dense assembly.
    const index_t n = p.dofs.size();
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
    for (index_t k = 0; k < p.pattern.tets(); ++k) {
        const fe::Mat4 e = fe::laplacian(p.geometry(k));
        const auto& eq = p.pattern.tet_equations(k);
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) dense(eq[a], eq[b]) += e(a, b);
    }
    const Eigen::MatrixXd sparse = Eigen::MatrixXd(A.eigen());
    EXPECT_LT((sparse - dense).cwiseAbs().maxCoeff(),
              ft::geometry_eps * dense.cwiseAbs().maxCoeff());
    EXPECT_LT((sparse - sparse.transpose()).cwiseAbs().maxCoeff(),
              ft::geometry_eps * dense.cwiseAbs().maxCoeff());
    // Rows of a Laplacian sum to zero; every pattern entry is a true neighbour (no extra fill).
    EXPECT_LT(sparse.rowwise().sum().cwiseAbs().maxCoeff(),
              ft::geometry_eps * dense.cwiseAbs().maxCoeff());
    index_t structural = 0;
    for (index_t i = 0; i < n; ++i)
        for (index_t j = 0; j < n; ++j) structural += dense(i, j) != 0 || i == j ? 1 : 0;
    EXPECT_LE(A.nonzeros(),
              structural + n); // exact zeros of the dense sum may still be in the pattern
    EXPECT_GE(A.nonzeros(), structural - n);
}

TEST(P1Pattern, AssemblyIsTheSameBitForBitOnOneAndTwoThreads) {
    const Problem p;
    fe::CsrMatrix one, two;
    std::vector<real> b1(static_cast<std::size_t>(p.dofs.size())), b2(b1.size());
    std::vector<fe::Vec4> buffer;
    const auto load = [&](index_t k) -> fe::Vec4 {
        return fe::Vec4::Constant(0.25 * fe::measure(p.geometry(k)));
    };
    {
        const frana::ThreadLimit limit(1);
        p.laplacian(one);
        p.pattern.assemble_vector(b1, load, buffer);
    }
    {
        const frana::ThreadLimit limit(2);
        p.laplacian(two);
        p.pattern.assemble_vector(b2, load, buffer);
    }
    EXPECT_EQ(one.value, two.value);
    EXPECT_EQ(b1, b2);
    // The load vector is the nodal volume: it sums to the kept volume (the unit cube).
    real total = 0;
    for (real v : b1) total += v;
    EXPECT_NEAR(total, 1.0, ft::volume_roundoff);
}

TEST(P1Pattern, DirichletEliminationKeepsSymmetryAndFixesValues) {
    const Problem p;
    fe::CsrMatrix A;
    p.laplacian(A);
    const index_t n = p.dofs.size();
    std::vector<real> b(static_cast<std::size_t>(n), 0.0), value(b.size(), 0.0);
    std::vector<char> fixed(b.size(), 0);
    for (index_t eq = 0; eq < n; ++eq)
        if (p.cloud.has(p.dofs.node(eq), fmo::NodeFlag::free_surface)) {
            fixed[eq] = 1;
            value[eq] = p.cloud.position()[p.dofs.node(eq)].x(); // u = x on the boundary
        }
    fe::apply_dirichlet(A, b, fixed, value);
    const Eigen::MatrixXd dense = Eigen::MatrixXd(A.eigen());
    // Symmetric up to the summation order of the row-owned assembly (a few ulps).
    EXPECT_LT((dense - dense.transpose()).cwiseAbs().maxCoeff(),
              ft::geometry_eps * dense.cwiseAbs().maxCoeff());
    // A harmonic linear field is reproduced exactly by P1: solve and compare with x.
    const Eigen::Map<const Eigen::VectorXd> rhs(b.data(), n);
    const Eigen::VectorXd u = dense.ldlt().solve(rhs);
    for (index_t eq = 0; eq < n; ++eq)
        EXPECT_NEAR(u[eq], p.cloud.position()[p.dofs.node(eq)].x(), 1e-10);
}
