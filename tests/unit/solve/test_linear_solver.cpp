#include <gtest/gtest.h>

#include <cmath>

#include "common/error_message.hpp"
#include "core/error.hpp"
#include "solve/LinearSolver.hpp"

namespace fe = frana::fem;
namespace fs = frana::solve;
using frana::index_t;
using frana::real;

namespace {
/// The 1D Laplacian tridiag(-1, 2, -1) of size n: SPD, condition number ~ n^2.
fe::CsrMatrix laplacian_1d(index_t n) {
    fe::CsrMatrix A;
    A.rows = n;
    A.row_start.push_back(0);
    for (index_t i = 0; i < n; ++i) {
        for (index_t j = std::max<index_t>(0, i - 1); j <= std::min(n - 1, i + 1); ++j) {
            A.column.push_back(j);
            A.value.push_back(i == j ? 2.0 : -1.0);
        }
        A.row_start.push_back(static_cast<index_t>(A.column.size()));
    }
    return A;
}

/// The 5-point Laplacian of an m x m grid plus `shift` on the diagonal: SPD, and a problem
/// where AMG coarsens over several levels (unlike the 1D one).
fe::CsrMatrix laplacian_2d(index_t m, real shift = 0) {
    fe::CsrMatrix A;
    A.rows = m * m;
    A.row_start.push_back(0);
    for (index_t y = 0; y < m; ++y)
        for (index_t x = 0; x < m; ++x) {
            const index_t i = y * m + x;
            const auto add = [&](index_t j, real v) {
                A.column.push_back(j);
                A.value.push_back(v);
            };
            if (y > 0) add(i - m, -1);
            if (x > 0) add(i - 1, -1);
            add(i, 4 + shift);
            if (x + 1 < m) add(i + 1, -1);
            if (y + 1 < m) add(i + m, -1);
            A.row_start.push_back(static_cast<index_t>(A.column.size()));
        }
    return A;
}

/// |b - A x| / |b|.
real relative_residual(const fe::CsrMatrix& A, const std::vector<real>& b,
                       const std::vector<real>& x) {
    std::vector<real> r(b.size());
    A.multiply(x, r);
    real res = 0, nb = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        res += (r[i] - b[i]) * (r[i] - b[i]);
        nb += b[i] * b[i];
    }
    return std::sqrt(res / nb);
}

std::vector<real> smooth_rhs(index_t n) {
    std::vector<real> b(static_cast<std::size_t>(n));
    for (index_t i = 0; i < n; ++i) b[i] = 1.0 + std::sin(0.01 * i);
    return b;
}

/// Every backend gets the same checks.
class EverySolver : public testing::TestWithParam<std::string> {};

} // namespace

TEST_P(EverySolver, MeetsItsToleranceOnAnSpdSystem) {
    const index_t n = 400;
    const fe::CsrMatrix A = laplacian_1d(n);
    const std::vector<real> b(n, 1.0);
    auto solver = fs::make_linear_solver(GetParam());
    EXPECT_EQ(solver->name(), GetParam());
    solver->setup(A);
    std::vector<real> x(n, 0.0);
    fs::SolveControls c;
    c.relative_tolerance = 1e-10;
    const auto report = solver->solve(b, x, c);
    EXPECT_TRUE(report.converged);
    // CG's own residual estimate, plus round-off of the condition number (~1e5) times eps.
    EXPECT_LT(relative_residual(A, b, x), 1e-9);
    EXPECT_LE(report.relative_residual, 1e-9);
    EXPECT_GE(report.setup_seconds, 0);
    EXPECT_GE(report.solve_seconds, 0);
}

TEST_P(EverySolver, MeetsItsToleranceOnA2dLaplacian) {
    const fe::CsrMatrix A = laplacian_2d(60);
    const std::vector<real> b = smooth_rhs(A.rows);
    auto solver = fs::make_linear_solver(GetParam());
    solver->setup(A);
    for (const real tol : {1e-4, 1e-8}) {
        std::vector<real> x(b.size(), 0.0);
        fs::SolveControls c;
        c.relative_tolerance = tol;
        const auto report = solver->solve(b, x, c);
        EXPECT_TRUE(report.converged) << tol;
        // The reported residual is CG's recursive one; the true one agrees to round-off.
        EXPECT_LT(relative_residual(A, b, x), 1.01 * tol) << tol;
    }
}

TEST_P(EverySolver, WarmStartFromTheSolutionNeedsNoIteration) {
    const fe::CsrMatrix A = laplacian_2d(40);
    const std::vector<real> b = smooth_rhs(A.rows);
    std::vector<real> x(b.size(), 0.0);
    auto solver = fs::make_linear_solver(GetParam());
    solver->setup(A);
    fs::SolveControls c;
    c.relative_tolerance = 1e-10;
    const auto cold = solver->solve(b, x, c);
    const auto warm = solver->solve(b, x, c);
    if (GetParam() != "cholmod") {
        EXPECT_GT(cold.iterations, 3);
    }
    EXPECT_EQ(warm.iterations, 0);
    EXPECT_TRUE(warm.converged);
    EXPECT_LT(relative_residual(A, b, x), 1e-9);
}

TEST_P(EverySolver, WarmStartNearTheSolutionNeedsFewerIterations) {
    const fe::CsrMatrix A = laplacian_2d(60);
    const std::vector<real> b = smooth_rhs(A.rows);
    auto solver = fs::make_linear_solver(GetParam());
    solver->setup(A);
    fs::SolveControls c;
    c.relative_tolerance = 1e-10;
    std::vector<real> exact(b.size(), 0.0);
    const auto cold = solver->solve(b, exact, c);
    std::vector<real> x = exact;
    for (index_t i = 0; i < A.rows; ++i) x[i] *= 1.0 + 0.01 * std::sin(0.05 * i);
    c.relative_tolerance = 1e-6;
    const auto warm = solver->solve(b, x, c);
    EXPECT_TRUE(warm.converged);
    EXPECT_LT(relative_residual(A, b, x), 1.01e-6);
    if (GetParam() != "cholmod") {
        EXPECT_LT(warm.iterations, cold.iterations);
    }
}

TEST_P(EverySolver, ZeroRightHandSideGivesZero) {
    const fe::CsrMatrix A = laplacian_1d(50);
    const std::vector<real> b(50, 0.0);
    std::vector<real> x(50, 1.0);
    auto solver = fs::make_linear_solver(GetParam());
    solver->setup(A);
    const auto report = solver->solve(b, x, fs::SolveControls{});
    EXPECT_TRUE(report.converged);
    for (const real v : x) EXPECT_EQ(v, 0.0);
}

TEST_P(EverySolver, OneObjectServesSuccessiveSetups) {
    // New values on the same pattern (a Picard iteration), then another size and pattern (a
    // remesh), then the first again: every solve meets its tolerance for its own matrix.
    auto solver = fs::make_linear_solver(GetParam());
    fs::SolveControls c;
    c.relative_tolerance = 1e-9;
    fe::CsrMatrix A = laplacian_2d(40);
    const fe::CsrMatrix other = laplacian_1d(300);
    for (int round = 0; round < 4; ++round) {
        const fe::CsrMatrix& M = round == 2 ? other : A;
        solver->setup(M);
        const std::vector<real> b = smooth_rhs(M.rows);
        std::vector<real> x(b.size(), 0.0);
        const auto report = solver->solve(b, x, c);
        EXPECT_TRUE(report.converged) << round;
        EXPECT_LT(relative_residual(M, b, x), 1e-8) << round;
        for (real& v : A.value) v *= 1.5; // same pattern, new values
    }
}

TEST_P(EverySolver, UpdateWithNewValuesStillMeetsTheTolerance) {
    // update() may keep the preconditioner of the first matrix: the answer must be that of
    // the new one all the same.
    fe::CsrMatrix A = laplacian_2d(50, 0.5);
    const std::vector<real> b = smooth_rhs(A.rows);
    auto solver = fs::make_linear_solver(GetParam());
    solver->setup(A);
    fs::SolveControls c;
    c.relative_tolerance = 1e-9;
    std::vector<real> x(b.size(), 0.0);
    (void)solver->solve(b, x, c);
    for (int k = 0; k < 3; ++k) {
        for (index_t i = 0; i < A.rows; ++i)
            for (index_t p = A.row_start[i]; p < A.row_start[i + 1]; ++p)
                if (A.column[p] == i) A.value[p] *= 1.3; // more diagonal weight
        solver->update(A);
        const auto report = solver->solve(b, x, c);
        EXPECT_TRUE(report.converged) << k;
        EXPECT_LT(relative_residual(A, b, x), 1e-8) << k;
    }
    // And update() after a change of size sets up for the new matrix.
    const fe::CsrMatrix small = laplacian_1d(100);
    solver->update(small);
    const std::vector<real> bs(100, 1.0);
    std::vector<real> xs(100, 0.0);
    EXPECT_TRUE(solver->solve(bs, xs, c).converged);
    EXPECT_LT(relative_residual(small, bs, xs), 1e-8);
}

TEST_P(EverySolver, ReportsNonConvergenceWithoutThrowing) {
    if (GetParam() == "cholmod") GTEST_SKIP() << "direct solver";
    const fe::CsrMatrix A = laplacian_2d(60);
    const std::vector<real> b = smooth_rhs(A.rows);
    std::vector<real> x(b.size(), 0.0);
    auto solver = fs::make_linear_solver(GetParam());
    solver->setup(A);
    fs::SolveControls c;
    c.relative_tolerance = 1e-14;
    c.max_iterations = 1;
    const auto report = solver->solve(b, x, c);
    EXPECT_FALSE(report.converged);
    EXPECT_LE(report.iterations, 1);
}

INSTANTIATE_TEST_SUITE_P(LinearSolver, EverySolver, testing::ValuesIn(fs::linear_solver_names()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(LinearSolver, CgAmgIsListed) {
    const auto names = fs::linear_solver_names();
    EXPECT_NE(std::find(names.begin(), names.end(), "cg_amg"), names.end());
}

TEST(LinearSolver, CgAmgObjectsComeAndGo) {
    // MPI and hypre are initialised once for the process; solvers can be made, used and
    // destroyed any number of times, and several can live at once.
    const fe::CsrMatrix A = laplacian_2d(30);
    const std::vector<real> b = smooth_rhs(A.rows);
    for (int k = 0; k < 3; ++k) {
        auto first = fs::make_linear_solver("cg_amg");
        auto second = fs::make_linear_solver("cg_amg");
        first->setup(A);
        second->setup(A);
        std::vector<real> x1(b.size(), 0.0), x2(b.size(), 0.0);
        EXPECT_TRUE(first->solve(b, x1, fs::SolveControls{}).converged);
        EXPECT_TRUE(second->solve(b, x2, fs::SolveControls{}).converged);
        EXPECT_EQ(x1, x2);
    }
}

TEST(LinearSolver, CgAmgNeedsFewIterationsOnA2dLaplacian) {
    // Jacobi-CG needs O(m) iterations here; one V-cycle per iteration keeps AMG's count small
    // and nearly independent of the size.
    for (const index_t m : {40, 120}) {
        const fe::CsrMatrix A = laplacian_2d(m);
        const std::vector<real> b = smooth_rhs(A.rows);
        auto solver = fs::make_linear_solver("cg_amg");
        solver->setup(A);
        std::vector<real> x(b.size(), 0.0);
        const auto report = solver->solve(b, x, fs::SolveControls{});
        EXPECT_TRUE(report.converged) << m;
        EXPECT_LT(report.iterations, 30) << m;
    }
}

TEST(LinearSolver, UnknownNameIsAnInputErrorListingTheValidOnes) {
    const std::string what =
        frana::test::input_error_of([] { return fs::make_linear_solver("pardiso"); });
    EXPECT_NE(what.find("numerics.solver"), std::string::npos) << what;
    EXPECT_NE(what.find("cg_jacobi"), std::string::npos) << what;
    EXPECT_NE(what.find("cg_amg"), std::string::npos) << what;
}
