// P1 tetrahedron kernels: geometry, strain rate, viscous stiffness, divergence, Laplacian, and
// the row-wise kernels of the step.
//
// Tolerance: every comparison is relative to the size of the quantities compared and uses
// ft::geometry_eps (1e-12). The kernels are a few dozen flops on O(1) inputs; the test tets are
// perturbed unit tets of condition number O(10), so the round-off is O(10 eps) ~ 1e-14. Any
// wrong term (a missing transpose, factor or sign) gives an O(1) relative error, so the tests
// can fail.

// GCC 12.2 with -march=native (AVX-512) reports a false -W(maybe-)uninitialized inside
// avx512fintrin.h (_mm512_undefined_pd, GCC bug 105593, fixed in 12.3) wherever Eigen reduces
// a vector of 8+ doubles (norm(), eigen-solvers). The pragma must precede the first include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "common/tolerances.hpp"
#include "fem/tet_kernels.hpp"

namespace ff = frana::fem;
namespace ft = frana::test;
using frana::real;
using frana::Vec3;

namespace {

constexpr real tol = ft::geometry_eps;
constexpr int n_random_tets = 20;

using Verts = std::array<Vec3, 4>;
using BlockRotation = Eigen::Matrix<real, 12, 12>;

Verts reference_tet() {
    return {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
}

ff::TetGeometry geometry(const Verts& x) {
    return ff::tet_geometry(x[0], x[1], x[2], x[3]);
}

ff::Mat3 random_rotation(std::mt19937& rng) {
    std::normal_distribution<real> n(0, 1);
    Eigen::Quaternion<real> q(n(rng), n(rng), n(rng), n(rng));
    return q.normalized().toRotationMatrix();
}

ff::Mat3 random_matrix(std::mt19937& rng) {
    std::uniform_real_distribution<real> u(-1, 1);
    ff::Mat3 a;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a(i, j) = u(rng);
    return a;
}

Vec3 random_vector(std::mt19937& rng, real size = 1) {
    std::uniform_real_distribution<real> u(-size, size);
    return Vec3(u(rng), u(rng), u(rng));
}

/// A reference tet with each vertex moved by up to 0.25, scaled by [0.5, 2], rotated at random
/// and translated by up to 2; positively oriented.
Verts random_tet(std::mt19937& rng) {
    std::uniform_real_distribution<real> scale(0.5, 2.0);
    const ff::Mat3 rot = random_rotation(rng);
    const real s = scale(rng);
    const Vec3 shift = random_vector(rng, 2.0);
    Verts x = reference_tet();
    for (auto& p : x) p = s * (rot * (p + random_vector(rng, 0.25))) + shift;
    if (geometry(x).volume < 0) std::swap(x[2], x[3]);
    return x;
}

ff::ElementVector random_velocities(std::mt19937& rng) {
    ff::ElementVector u;
    for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = random_vector(rng);
    return u;
}

/// Nodal values of the vector field u(x) = A x + c.
ff::ElementVector linear_field(const Verts& x, const ff::Mat3& a, const Vec3& c) {
    ff::ElementVector u;
    for (int n = 0; n < 4; ++n) u.segment<3>(3 * n) = a * x[n] + c;
    return u;
}

/// blockdiag(R, R, R, R): rotates each nodal vector of an ElementVector.
BlockRotation block_rotation(const ff::Mat3& rot) {
    BlockRotation q = BlockRotation::Zero();
    for (int a = 0; a < 4; ++a) q.block<3, 3>(3 * a, 3 * a) = rot;
    return q;
}

/// Shape-function gradients computed independently: with P the 4x4 matrix of rows (1, x_a),
/// N_b(x) = sum_k (P^-1)_{kb} (1, x)_k, so grad N_b is column b of rows 1..3 of P^-1.
ff::ShapeGradients gradients_by_inverse(const Verts& x) {
    Eigen::Matrix<real, 4, 4> p;
    for (int a = 0; a < 4; ++a) p.row(a) << 1, x[a].transpose();
    const Eigen::Matrix<real, 4, 4> c = p.inverse();
    return c.bottomRows<3>().transpose();
}

} // namespace

TEST(TetKernels, ReferenceTetHasVolumeOneSixthAndUnitGradients) {
    const auto g = geometry(reference_tet());
    EXPECT_NEAR(g.volume, 1.0 / 6.0, tol);
    ff::ShapeGradients expected;
    expected << -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    EXPECT_LE((g.grad - expected).norm(), tol);
}

TEST(TetKernels, VolumeSignFlipsWhenTwoVerticesAreSwapped) {
    std::mt19937 rng(11);
    for (int t = 0; t < n_random_tets; ++t) {
        auto x = random_tet(rng);
        const real v = geometry(x).volume;
        ASSERT_GT(v, 0);
        std::swap(x[0], x[1]);
        EXPECT_NEAR(geometry(x).volume, -v, tol * v);
    }
    auto x = reference_tet();
    std::swap(x[1], x[3]);
    EXPECT_NEAR(geometry(x).volume, -1.0 / 6.0, tol);
}

TEST(TetKernels, GradientsSumToZeroReproduceCoordinatesAndMatchInverse) {
    std::mt19937 rng(12);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        const auto g = geometry(x);
        const real scale = g.grad.norm();
        // sum_a grad N_a = 0 (the N_a sum to one).
        EXPECT_LE(g.grad.colwise().sum().norm(), tol * scale);
        // sum_a x_a (grad N_a)^T = I (the P1 interpolant of x is x). Translation-invariant,
        // so the O(2) shift enters only through round-off of the O(2 |grad|) products.
        ff::Mat3 id = ff::Mat3::Zero();
        for (int a = 0; a < 4; ++a) id += x[a] * g.grad.row(a);
        EXPECT_LE((id - ff::Mat3::Identity()).norm(), tol * scale * 4);
        EXPECT_LE((g.grad - gradients_by_inverse(x)).norm(), tol * scale);
    }
}

TEST(TetKernels, FlatTetHasZeroVolumeAndZeroKernels) {
    const Verts x = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
    const auto g = geometry(x);
    EXPECT_EQ(g.volume, 0.0);
    EXPECT_EQ(g.grad.norm(), 0.0);
    EXPECT_EQ(ff::viscous_stiffness(g, 1.0).norm(), 0.0);
    EXPECT_EQ(ff::laplacian(g).norm(), 0.0);
}

TEST(TetKernels, InvertedTetGivesTheSameOperatorsAsItsMirrorOrdering) {
    std::mt19937 rng(13);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        auto y = x;
        std::swap(y[0], y[1]);
        const auto gx = geometry(x), gy = geometry(y);
        ASSERT_LT(gy.volume, 0);
        EXPECT_NEAR(ff::lumped_mass(gy, 1000.0), ff::lumped_mass(gx, 1000.0),
                    tol * ff::lumped_mass(gx, 1000.0));
        // Node permutation swapping 0 and 1, on the scalar and the vector dofs.
        Eigen::PermutationMatrix<4> p4;
        p4.indices() << 1, 0, 2, 3;
        Eigen::PermutationMatrix<12> p12;
        p12.indices() << 3, 4, 5, 0, 1, 2, 6, 7, 8, 9, 10, 11;
        const ff::Mat4 lx = ff::laplacian(gx);
        EXPECT_LE((p4 * ff::laplacian(gy) * p4.transpose() - lx).norm(), tol * lx.norm());
        const ff::ElementMatrix kx = ff::viscous_stiffness(gx, 1.0);
        EXPECT_LE((p12 * ff::viscous_stiffness(gy, 1.0) * p12.transpose() - kx).norm(),
                  tol * kx.norm());
    }
}

TEST(TetKernels, StrainRateOfLinearFieldIsSymmetricPartOfItsGradient) {
    std::mt19937 rng(21);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        const auto g = geometry(x);
        const ff::Mat3 a = random_matrix(rng);
        const auto u = linear_field(x, a, random_vector(rng));
        EXPECT_LE((ff::velocity_gradient(g, u) - a).norm(), tol * g.grad.norm() * 4);
        const ff::Mat3 d = ff::strain_rate(g, u);
        EXPECT_LE((d - 0.5 * (a + a.transpose())).norm(), tol * g.grad.norm() * 4);
        EXPECT_EQ((d - d.transpose()).norm(), 0.0); // symmetric by construction
    }
}

TEST(TetKernels, ShearRateOfSimpleShearIsTheShearRate) {
    const auto x = reference_tet();
    const auto g = geometry(x);
    const real gamma = 3.5;
    ff::Mat3 a = ff::Mat3::Zero();
    a(0, 1) = gamma; // u = (gamma y, 0, 0)
    EXPECT_NEAR(ff::shear_rate(ff::strain_rate(g, linear_field(x, a, Vec3(1, 2, 3)))), gamma,
                tol * gamma);
    // Pure extension d = diag(e, -e, 0): sqrt(2 d:d) = 2 e.
    EXPECT_NEAR(ff::shear_rate(ff::Mat3(Vec3(0.5, -0.5, 0).asDiagonal())), 1.0, tol);
}

TEST(TetKernels, DivergenceOfLinearFieldIsQuarterVolumeTimesTrace) {
    std::mt19937 rng(22);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        const auto g = geometry(x);
        const ff::Mat3 a = random_matrix(rng);
        const auto u = linear_field(x, a, random_vector(rng));
        // (D u)_a = integral N_a div u = trace(A) integral N_a = trace(A) V / 4.
        const ff::Vec4 du = ff::divergence(g) * u;
        const real expected = a.trace() * g.volume / 4;
        const real scale = g.volume * g.grad.norm() * u.norm();
        for (int n = 0; n < 4; ++n) EXPECT_NEAR(du(n), expected, tol * scale);
        // A rigid rotation is divergence-free.
        const ff::Mat3 skew = (a - a.transpose()) / 2;
        const ff::Vec4 dr = ff::divergence(g) * linear_field(x, skew, Vec3::Zero());
        EXPECT_LE(dr.norm(), tol * scale);
    }
}

TEST(TetKernels, MatrixFreeDivergenceProductsMatchTheMatrix) {
    std::mt19937 rng(23);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto g = geometry(random_tet(rng));
        const ff::DivergenceMatrix d = ff::divergence(g);
        const auto u = random_velocities(rng);
        const ff::Vec4 du = d * u;
        const real scale = d.norm() * u.norm();
        EXPECT_LE((du - ff::Vec4::Constant(ff::integral_divergence(g, u) / 4)).norm(), tol * scale);
        const ff::Vec4 p(random_vector(rng).x(), 2.0, -0.5, random_vector(rng).y());
        EXPECT_LE((ff::divergence_transpose(g, p) - d.transpose() * p).norm(),
                  tol * d.norm() * p.norm());
    }
}

TEST(TetKernels, LaplacianIsSymmetricPositiveSemidefiniteWithZeroRowSums) {
    // Reference tet, exactly: V = 1/6, gradients (-1,-1,-1), e1, e2, e3.
    ff::Mat4 expected;
    expected << 3, -1, -1, -1, -1, 1, 0, 0, -1, 0, 1, 0, -1, 0, 0, 1;
    expected /= 6;
    EXPECT_LE((ff::laplacian(geometry(reference_tet())) - expected).norm(), tol);

    std::mt19937 rng(31);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto g = geometry(random_tet(rng));
        const ff::Mat4 l = ff::laplacian(g);
        const real scale = l.norm();
        EXPECT_LE((l - l.transpose()).norm(), tol * scale);
        EXPECT_LE(l.rowwise().sum().norm(), tol * scale);
        Eigen::SelfAdjointEigenSolver<ff::Mat4> eig(l);
        EXPECT_GE(eig.eigenvalues().minCoeff(), -tol * scale);
        // Only the constants are in the kernel: three strictly positive eigenvalues.
        EXPECT_GT(eig.eigenvalues()(1), 1e-6 * scale);
    }
}

TEST(TetKernels, LaplacianOfLinearFieldIsVolumeTimesGradientProduct) {
    std::mt19937 rng(32);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        const auto g = geometry(x);
        const ff::Mat4 l = ff::laplacian(g);
        // p = x coordinate: (L p)_a = V grad N_a . e_x; the result sums to zero.
        ff::Vec4 px;
        for (int a = 0; a < 4; ++a) px(a) = x[a].x();
        const ff::Vec4 lx = l * px;
        const real scale = l.norm() * px.norm();
        EXPECT_NEAR(lx.sum(), 0.0, tol * scale);
        EXPECT_LE((lx - g.volume * g.grad.col(0)).norm(), tol * scale);
        // p = b . x + c: (L p)_a = V grad N_a . b.
        const Vec3 b = random_vector(rng);
        ff::Vec4 p;
        for (int a = 0; a < 4; ++a) p(a) = b.dot(x[a]) + 0.7;
        const ff::Vec4 lp = l * p;
        EXPECT_NEAR(lp.sum(), 0.0, tol * l.norm() * p.norm());
        EXPECT_LE((lp - g.volume * g.grad * b).norm(), tol * l.norm() * p.norm());
    }
}

TEST(TetKernels, ViscousStiffnessIsSymmetricPsdWithRigidMotionsAsKernel) {
    std::mt19937 rng(41);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto g = geometry(random_tet(rng));
        const ff::ElementMatrix k = ff::viscous_stiffness(g, 2.3);
        const real scale = k.norm();
        EXPECT_LE((k - k.transpose()).norm(), tol * scale);
        Eigen::SelfAdjointEigenSolver<ff::ElementMatrix> eig(k);
        const auto& ev = eig.eigenvalues(); // ascending
        // Exactly six zero eigenvalues (3 translations + 3 rotations), six positive ones (the
        // six independent strain rates). The Laplacian form would leave only 3 zeros.
        for (int n = 0; n < 6; ++n) EXPECT_NEAR(ev(n), 0.0, tol * scale);
        EXPECT_GT(ev(6), 1e-6 * scale);
    }
}

TEST(TetKernels, RigidTranslationsAndRotationsGiveZeroViscousForce) {
    std::mt19937 rng(42);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        const auto g = geometry(x);
        const ff::ElementMatrix k = ff::viscous_stiffness(g, 1.7);
        const Vec3 w = random_vector(rng), c = random_vector(rng);
        ff::Mat3 skew; // skew * y = w x y
        skew << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
        const auto translation = linear_field(x, ff::Mat3::Zero(), c);
        const auto rotation = linear_field(x, skew, c);
        for (int n = 0; n < 4; ++n)
            ASSERT_LE((rotation.segment<3>(3 * n) - (w.cross(x[n]) + c)).norm(), tol * 8);
        EXPECT_LE((k * translation).norm(), tol * k.norm() * translation.norm());
        EXPECT_LE((k * rotation).norm(), tol * k.norm() * rotation.norm());
        EXPECT_LE(ff::viscous_force(g, 1.7, rotation).norm(), tol * k.norm() * rotation.norm());
    }
}

TEST(TetKernels, SimpleShearOnReferenceTetGivesExactNodalForces) {
    const auto x = reference_tet();
    const auto g = geometry(x);
    const real mu = 0.8, gamma = 2.0;
    ff::Mat3 a = ff::Mat3::Zero();
    a(0, 1) = gamma; // u = (gamma y, 0, 0): sigma_xy = sigma_yx = mu gamma
    const ff::ElementVector f = ff::viscous_stiffness(g, mu) * linear_field(x, a, Vec3::Zero());
    // f_a = V sigma grad N_a with V = 1/6 and grad N = (-1,-1,-1), e1, e2, e3.
    const real s = mu * gamma / 6;
    ff::ElementVector expected;
    expected << -s, -s, 0, 0, s, 0, s, 0, 0, 0, 0, 0;
    EXPECT_LE((f - expected).norm(), tol * s);
}

TEST(TetKernels, ViscousForceOfLinearFieldIsStressTimesShapeGradient) {
    std::mt19937 rng(43);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        const auto g = geometry(x);
        const real mu = 0.5 + t;
        // A pure shear (symmetric, traceless) and a general gradient.
        ff::Mat3 shear = random_matrix(rng);
        shear = 0.5 * (shear + shear.transpose());
        shear -= shear.trace() / 3 * ff::Mat3::Identity();
        for (const ff::Mat3& a : {shear, random_matrix(rng)}) {
            const auto u = linear_field(x, a, random_vector(rng));
            // Independent: sigma from A itself, gradients from P^-1.
            const ff::Mat3 sigma = mu * (a + a.transpose());
            const ff::ShapeGradients grad = gradients_by_inverse(x);
            ff::ElementVector expected;
            for (int n = 0; n < 4; ++n)
                expected.segment<3>(3 * n) = g.volume * sigma * grad.row(n).transpose();
            const ff::ElementMatrix k = ff::viscous_stiffness(g, mu);
            const real scale = k.norm() * u.norm();
            EXPECT_LE((k * u - expected).norm(), tol * scale);
            EXPECT_LE((ff::viscous_force(g, mu, u) - expected).norm(), tol * scale);
        }
    }
}

TEST(TetKernels, DiagonalBlocksAreTheComponentBlocksOfTheFullStiffness) {
    std::mt19937 rng(44);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto g = geometry(random_tet(rng));
        const ff::ElementMatrix k = ff::viscous_stiffness(g, 1.3);
        const auto blocks = ff::viscous_diagonal_blocks(g, 1.3);
        for (int i = 0; i < 3; ++i) {
            ff::Mat4 from_full;
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b) from_full(a, b) = k(3 * a + i, 3 * b + i);
            EXPECT_LE((blocks[i] - from_full).norm(), tol * k.norm());
            EXPECT_LE((blocks[i] - blocks[i].transpose()).norm(), tol * k.norm());
        }
    }
}

TEST(TetKernels, DiagonalBlocksPlusCouplingForceEqualFullProduct) {
    std::mt19937 rng(45);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto g = geometry(random_tet(rng));
        const real mu = 0.1 + 0.3 * t;
        const auto u = random_velocities(rng);
        const auto blocks = ff::viscous_diagonal_blocks(g, mu);
        ff::ElementVector f = ff::viscous_coupling_force(g, mu, u);
        for (int i = 0; i < 3; ++i) {
            ff::Vec4 ui;
            for (int a = 0; a < 4; ++a) ui(a) = u(3 * a + i);
            const ff::Vec4 fi = blocks[i] * ui;
            for (int a = 0; a < 4; ++a) f(3 * a + i) += fi(a);
        }
        const ff::ElementMatrix k = ff::viscous_stiffness(g, mu);
        const real scale = k.norm() * u.norm();
        EXPECT_LE((f - k * u).norm(), tol * scale);
        EXPECT_LE((ff::viscous_force(g, mu, u) - k * u).norm(), tol * scale);
        // The coupling is not zero (otherwise the test above would be vacuous).
        EXPECT_GT(ff::viscous_coupling_force(g, mu, u).norm(), 1e-3 * scale);
    }
}

TEST(TetKernels, LumpedMassAndBodyForceShareTheElementTotalsEqually) {
    const auto g = geometry(reference_tet());
    const real rho = 2000;
    const Vec3 gravity(0, 0, -9.81);
    EXPECT_NEAR(ff::lumped_mass(g, rho), rho / 24, tol * rho);
    EXPECT_LE((ff::body_force(g, rho, gravity) - rho / 24 * gravity).norm(), tol * rho);
    std::mt19937 rng(51);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto h = geometry(random_tet(rng));
        EXPECT_NEAR(4 * ff::lumped_mass(h, rho), rho * h.volume, tol * rho * h.volume);
        EXPECT_LE((4 * ff::body_force(h, rho, gravity) - rho * h.volume * gravity).norm(),
                  tol * rho * h.volume * gravity.norm());
    }
}

TEST(TetKernels, KernelsAreInvariantUnderRigidMotionOfTheTet) {
    std::mt19937 rng(61);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        const ff::Mat3 rot = random_rotation(rng);
        const Vec3 shift = random_vector(rng, 2.0);
        Verts y;
        for (int a = 0; a < 4; ++a) y[a] = rot * x[a] + shift;
        const auto gx = geometry(x), gy = geometry(y);
        EXPECT_NEAR(gy.volume, gx.volume, tol * gx.volume);
        // grad N_a rotates with the tet.
        EXPECT_LE((gy.grad - gx.grad * rot.transpose()).norm(), tol * gx.grad.norm() * 4);
        const ff::Mat4 lx = ff::laplacian(gx);
        EXPECT_LE((ff::laplacian(gy) - lx).norm(), tol * lx.norm() * 4);
        // K' = Q K Q^T and D' = D Q^T with Q = blockdiag(R).
        const BlockRotation q = block_rotation(rot);
        const ff::ElementMatrix kx = ff::viscous_stiffness(gx, 1.0);
        EXPECT_LE((ff::viscous_stiffness(gy, 1.0) - q * kx * q.transpose()).norm(),
                  tol * kx.norm() * 4);
        const ff::DivergenceMatrix dx = ff::divergence(gx);
        EXPECT_LE((ff::divergence(gy) - dx * q.transpose()).norm(), tol * dx.norm() * 4);
        // The strain rate of rotated velocities is the rotated strain rate.
        const auto u = random_velocities(rng);
        const ff::Mat3 d = ff::strain_rate(gx, u);
        EXPECT_LE((ff::strain_rate(gy, q * u) - rot * d * rot.transpose()).norm(),
                  tol * gx.grad.norm() * u.norm() * 4);
    }
}

TEST(TetKernels, KernelsScaleWithViscosityAndTetSize) {
    std::mt19937 rng(62);
    for (int t = 0; t < n_random_tets; ++t) {
        const auto x = random_tet(rng);
        const real s = 0.1 + 0.4 * t; // 0.1 .. 7.7
        Verts y;
        for (int a = 0; a < 4; ++a) y[a] = s * x[a];
        const auto gx = geometry(x), gy = geometry(y);
        EXPECT_NEAR(gy.volume, s * s * s * gx.volume, tol * s * s * s * gx.volume);
        const ff::ElementMatrix kx = ff::viscous_stiffness(gx, 1.0);
        EXPECT_LE((ff::viscous_stiffness(gy, 1.0) - s * kx).norm(), tol * s * kx.norm());
        EXPECT_LE((ff::viscous_stiffness(gx, 4.5) - 4.5 * kx).norm(), tol * 4.5 * kx.norm());
        const ff::Mat4 lx = ff::laplacian(gx);
        EXPECT_LE((ff::laplacian(gy) - s * lx).norm(), tol * s * lx.norm());
        const ff::DivergenceMatrix dx = ff::divergence(gx);
        EXPECT_LE((ff::divergence(gy) - s * s * dx).norm(), tol * s * s * dx.norm());
        EXPECT_NEAR(ff::lumped_mass(gy, 1.0), s * s * s * ff::lumped_mass(gx, 1.0),
                    tol * s * s * s * ff::lumped_mass(gx, 1.0));
    }
}

// Row-wise kernels, which the step's assembly calls inside its row sums: each equals the
// corresponding row of the whole-element kernel (same tolerance as above).

namespace {

struct RowCase {
    ff::TetGeometry g;
    ff::ElementVector u;
    ff::Vec4 p;
    real mu = 0;
};

/// Random tets near the unit one, with random nodal velocities and pressures.
std::vector<RowCase> row_cases() {
    std::mt19937 rng(20261225);
    std::uniform_real_distribution<real> w(-0.2, 0.2), s(-1, 1), m(0.5, 2);
    std::vector<RowCase> out;
    for (int n = 0; n < 20; ++n) {
        std::array<Vec3, 4> x{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
        for (auto& v : x) v += Vec3(w(rng), w(rng), w(rng));
        RowCase c;
        c.g = ff::tet_geometry(x[0], x[1], x[2], x[3]);
        for (int i = 0; i < 12; ++i) c.u[i] = s(rng);
        for (int a = 0; a < 4; ++a) c.p[a] = s(rng);
        c.mu = m(rng);
        out.push_back(c);
    }
    return out;
}

} // namespace

TEST(TetRowKernels, FractionalStepRowIsRowAOfTheWholeElementKernels) {
    const real rho = 1000, dt = 1e-3, weight = 1e-3 + 0.02;
    for (const RowCase& c : row_cases()) {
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

TEST(TetRowKernels, DivergenceTransposeRowIsTheElementPressureForce) {
    for (const RowCase& c : row_cases()) {
        const ff::ElementVector f = ff::divergence_transpose(c.g, c.p);
        for (int a = 0; a < 4; ++a) {
            const Vec3 row = ff::divergence_transpose_row(c.g, c.p.sum(), a);
            EXPECT_LE((row - f.segment<3>(3 * a)).norm(), tol * f.norm());
        }
    }
}

TEST(TetRowKernels, GradientLoadIsTheWeakFormOfAConstantVector) {
    // integral grad N_a . w = |V| grad N_a . w; the four entries sum to zero (sum N_a = 1).
    const Vec3 w(0.3, -1.2, -9.81);
    for (const RowCase& c : row_cases()) {
        const ff::Vec4 load = ff::gradient_load(c.g, w);
        for (int a = 0; a < 4; ++a)
            EXPECT_NEAR(load[a], ff::measure(c.g) * ff::gradient_dot(c.g, a, w),
                        tol * w.norm() * ff::measure(c.g) * c.g.grad.norm());
        EXPECT_NEAR(load.sum(), 0.0, tol * load.norm());
    }
}

TEST(TetRowKernels, NodalShareAndElementLength) {
    for (const RowCase& c : row_cases()) {
        EXPECT_NEAR(4 * ff::nodal_share(c.g), ff::measure(c.g), tol * ff::measure(c.g));
        // The regular tet of edge L has volume L^3 / (6 sqrt 2).
        const real L = ff::element_length(c.g);
        EXPECT_NEAR(L * L * L / (6 * std::sqrt(2.0)), ff::measure(c.g), tol * ff::measure(c.g));
    }
}
