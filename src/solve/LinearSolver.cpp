#include "solve/LinearSolver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <fmt/format.h>

#include "core/Stopwatch.hpp"
#include "core/error.hpp"
#include "solve/HypreSolver.hpp"

namespace frana::solve {

namespace {

using RowMajor = Eigen::SparseMatrix<real, Eigen::RowMajor, index_t>;
using ColMajor = Eigen::SparseMatrix<real, Eigen::ColMajor, index_t>;
using Vector = Eigen::Matrix<real, Eigen::Dynamic, 1>;

/// Eigen's CG on the full (Lower|Upper) row-major matrix, whose product Eigen runs in parallel.
template <typename Preconditioner>
class EigenCg final : public LinearSolver {
public:
    explicit EigenCg(std::string_view name) : name_(name) {}
    void setup(const fem::CsrMatrix& A) override {
        Stopwatch clock;
        A_ = A.eigen();
        cg_.compute(A_);
        setup_seconds_ = clock.seconds();
    }
    SolveReport solve(std::span<const real> b, std::span<real> x,
                      const SolveControls& controls) override {
        Stopwatch clock;
        cg_.setTolerance(controls.relative_tolerance);
        cg_.setMaxIterations(controls.max_iterations);
        const Eigen::Map<const Vector> rhs(b.data(), static_cast<Eigen::Index>(b.size()));
        Eigen::Map<Vector> sol(x.data(), static_cast<Eigen::Index>(x.size()));
        sol = cg_.solveWithGuess(rhs, Vector(sol));
        SolveReport r;
        r.iterations = static_cast<int>(cg_.iterations());
        r.relative_residual = cg_.error();
        r.converged = cg_.info() == Eigen::Success;
        r.setup_seconds = setup_seconds_;
        r.solve_seconds = clock.seconds();
        return r;
    }
    [[nodiscard]] std::string_view name() const override { return name_; }

private:
    std::string_view name_;
    RowMajor A_;
    Eigen::ConjugateGradient<RowMajor, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
    double setup_seconds_ = 0;
};

/// CHOLMOD's supernodal Cholesky. A symmetric CSR matrix is its own CSC transpose, so the
/// arrays are handed over as they are. The symbolic analysis is redone only when the
/// pattern changes.
class Cholmod final : public LinearSolver {
public:
    void setup(const fem::CsrMatrix& A) override {
        Stopwatch clock;
        A_ = Eigen::Map<const ColMajor>(A.rows, A.rows, A.nonzeros(), A.row_start.data(),
                                        A.column.data(), A.value.data());
        if (A.row_start != row_start_ || A.column != column_) {
            llt_.analyzePattern(A_);
            row_start_ = A.row_start;
            column_ = A.column;
        }
        llt_.factorize(A_);
        if (llt_.info() != Eigen::Success)
            throw RuntimeFailure("cholmod: the matrix is not positive definite");
        setup_seconds_ = clock.seconds();
    }
    SolveReport solve(std::span<const real> b, std::span<real> x, const SolveControls&) override {
        Stopwatch clock;
        const Eigen::Map<const Vector> rhs(b.data(), static_cast<Eigen::Index>(b.size()));
        Eigen::Map<Vector> sol(x.data(), static_cast<Eigen::Index>(x.size()));
        sol = llt_.solve(rhs);
        SolveReport r;
        r.converged = llt_.info() == Eigen::Success;
        const real norm = rhs.norm();
        r.relative_residual = norm > 0 ? (rhs - A_ * sol).norm() / norm : 0;
        r.setup_seconds = setup_seconds_;
        r.solve_seconds = clock.seconds();
        return r;
    }
    [[nodiscard]] std::string_view name() const override { return "cholmod"; }

private:
    ColMajor A_;
    std::vector<index_t> row_start_, column_;
    Eigen::CholmodSupernodalLLT<ColMajor, Eigen::Lower> llt_;
    double setup_seconds_ = 0;
};

} // namespace

std::vector<std::string> linear_solver_names() {
    return {"cg_jacobi", "cg_ic", "cholmod", "cg_amg"};
}

std::unique_ptr<LinearSolver> make_linear_solver(std::string_view name) {
    if (name == "cg_jacobi")
        return std::make_unique<EigenCg<Eigen::DiagonalPreconditioner<real>>>("cg_jacobi");
    if (name == "cg_ic")
        return std::make_unique<
            EigenCg<Eigen::IncompleteCholesky<real, Eigen::Lower, Eigen::AMDOrdering<index_t>>>>(
            "cg_ic");
    if (name == "cholmod") return std::make_unique<Cholmod>();
    if (name == "cg_amg") return make_hypre_cg_amg();
    std::string names;
    for (const auto& n : linear_solver_names()) names += (names.empty() ? "" : ", ") + n;
    throw_input_error("", "numerics.solver", fmt::format("unknown solver '{}'", name),
                      "one of " + names);
}

} // namespace frana::solve
