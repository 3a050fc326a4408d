// The row-wise element kernels (fem/tet_kernels.hpp) that the step's assembly calls inside its
// row sums: each must equal the corresponding row of the whole-element kernel.
//
// Tolerance: ft::geometry_eps (1e-12) relative to the size of the quantities compared. Both
// sides are a few dozen flops on O(1) inputs of perturbed unit tets (condition number O(10)),
// so their difference is round-off, O(10 eps); a wrong term (index, transpose, factor) is an
// O(1) relative error.

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

#include <gtest/gtest.h>

#include <array>
#include <random>

#include "fem/tet_kernels.hpp"
#include "tolerances.hpp"

namespace ff = frana::fem;
namespace ft = frana::test;
using frana::real;
using frana::Vec3;

namespace {

constexpr real tol = ft::geometry_eps;

struct Case {
    ff::TetGeometry g;
    ff::ElementVector u;
    ff::Vec4 p;
    real mu = 0;
};

/// Random tets near the unit one, with random nodal velocities and pressures.
std::vector<Case> cases() {
    std::mt19937 rng(20261225);
    std::uniform_real_distribution<real> w(-0.2, 0.2), s(-1, 1), m(0.5, 2);
    std::vector<Case> out;
    for (int n = 0; n < 20; ++n) {
        std::array<Vec3, 4> x{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
        for (auto& v : x) v += Vec3(w(rng), w(rng), w(rng));
        Case c;
        c.g = ff::tet_geometry(x[0], x[1], x[2], x[3]);
        for (int i = 0; i < 12; ++i) c.u[i] = s(rng);
        for (int a = 0; a < 4; ++a) c.p[a] = s(rng);
        c.mu = m(rng);
        out.push_back(c);
    }
    return out;
}

} // namespace

TEST(RowKernels, FractionalStepRowIsRowAOfTheWholeElementKernels) {
    const real rho = 1000, dt = 1e-3, weight = 1e-3 + 0.02;
    for (const Case& c : cases()) {
        const auto blocks = ff::viscous_diagonal_blocks(c.g, c.mu);
        const ff::Mat4 lap = ff::laplacian(c.g);
        const real mass = ff::lumped_mass(c.g, rho);
        ff::Mat3 h = ff::velocity_gradient(c.g, c.u);
        h.diagonal().setZero();
        const ff::ElementVector coupling = ff::viscous_coupling_force(c.g, c.mu, c.u);
        const Vec3 grad_p = c.g.grad.transpose() * c.p;
        const ff::ElementVector pressure = ff::divergence_transpose(c.g, c.p);
        for (int a = 0; a < 4; ++a) {
            Eigen::Matrix<real, 4, 4> m;
            ff::StepRowSums s = ff::StepRowSums::Zero();
            ff::fractional_step_row(c.g, c.mu, rho, weight, dt, h, grad_p, c.p.sum(), a, m, s);
            for (int i = 0; i < 3; ++i) {
                Eigen::Matrix<real, 1, 4> expected = blocks[i].row(a);
                expected[a] += mass / dt;
                EXPECT_LE((m.row(i) - expected).norm(), tol * expected.norm());
            }
            EXPECT_LE((m.row(3) - weight * lap.row(a)).norm(), tol * weight * lap.norm());
            EXPECT_NEAR(s.volume(), ff::measure(c.g) / 4, tol * ff::measure(c.g));
            EXPECT_LE((s.grad_p_old() - ff::measure(c.g) / 4 * grad_p).norm(),
                      tol * ff::measure(c.g) * grad_p.norm());
            EXPECT_NEAR(s.mass(), mass, tol * mass);
            EXPECT_LE((s.coupling() - coupling.segment<3>(3 * a)).norm(), tol * coupling.norm());
            EXPECT_LE((s.pressure_force() - pressure.segment<3>(3 * a)).norm(),
                      tol * pressure.norm());
        }
    }
}

TEST(RowKernels, DivergenceTransposeRowIsTheElementPressureForce) {
    for (const Case& c : cases()) {
        const ff::ElementVector f = ff::divergence_transpose(c.g, c.p);
        for (int a = 0; a < 4; ++a) {
            const Vec3 row = ff::divergence_transpose_row(c.g, c.p.sum(), a);
            EXPECT_LE((row - f.segment<3>(3 * a)).norm(), tol * f.norm());
        }
    }
}

TEST(RowKernels, GradientLoadIsTheWeakFormOfAConstantVector) {
    // integral grad N_a . w = |V| grad N_a . w; the four entries sum to zero (sum N_a = 1).
    const Vec3 w(0.3, -1.2, -9.81);
    for (const Case& c : cases()) {
        const ff::Vec4 load = ff::gradient_load(c.g, w);
        for (int a = 0; a < 4; ++a)
            EXPECT_NEAR(load[a], ff::measure(c.g) * ff::gradient_dot(c.g, a, w),
                        tol * w.norm() * ff::measure(c.g) * c.g.grad.norm());
        EXPECT_NEAR(load.sum(), 0.0, tol * load.norm());
    }
}

TEST(RowKernels, NodalShareAndElementLength) {
    for (const Case& c : cases()) {
        EXPECT_NEAR(4 * ff::nodal_share(c.g), ff::measure(c.g), tol * ff::measure(c.g));
        // The regular tet of edge L has volume L^3 / (6 sqrt 2).
        const real L = ff::element_length(c.g);
        EXPECT_NEAR(L * L * L / (6 * std::sqrt(2.0)), ff::measure(c.g), tol * ff::measure(c.g));
    }
}
