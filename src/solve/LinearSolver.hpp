#pragma once
// Linear solvers for the symmetric positive definite systems of a step (pressure Poisson,
// the scalar momentum systems), behind one small interface so that the scheme never knows
// which library solves them. A distributed backend (PETSc) fits the same interface.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"
#include "fem/CsrMatrix.hpp"

namespace frana::solve {

struct SolveControls {
    real relative_tolerance = 1e-8; ///< stop when |b - A x| <= tol |b| (iterative solvers)
    int max_iterations = 5000;
};

struct SolveReport {
    int iterations = 0;
    real relative_residual = 0;
    bool converged = false;
    double setup_seconds = 0;
    double solve_seconds = 0;
};

class LinearSolver {
public:
    virtual ~LinearSolver() = default;
    /// Prepares for A: preconditioner, factorisation or hierarchy. A must stay alive and
    /// unchanged until the next setup().
    virtual void setup(const fem::CsrMatrix& A) = 0;
    /// Like setup(A) for an A with the pattern of the last setup() and values close to its
    /// (the next Picard iteration): a backend may keep the preconditioner it built for the old
    /// values and only take the new matrix. cg_amg keeps its AMG hierarchy, and rebuilds it
    /// inside solve() if it converges at less than half the rate of a fresh one; the others
    /// set up anew. Solutions still meet the tolerance; only the iteration count may grow.
    virtual void update(const fem::CsrMatrix& A) { setup(A); }
    /// Solves A x = b for the A of the last setup(); x holds the initial guess on entry.
    virtual SolveReport solve(std::span<const real> b, std::span<real> x,
                              const SolveControls& controls) = 0;
    [[nodiscard]] virtual std::string_view name() const = 0;
};

/// "cg_jacobi" (Eigen CG, diagonal preconditioner), "cg_ic" (Eigen CG, incomplete Cholesky),
/// "cholmod" (SuiteSparse supernodal Cholesky), "cg_amg" (hypre CG, BoomerAMG V-cycle).
/// Throws InputError for any other name.
[[nodiscard]] std::unique_ptr<LinearSolver> make_linear_solver(std::string_view name);
[[nodiscard]] std::vector<std::string> linear_solver_names();

} // namespace frana::solve
