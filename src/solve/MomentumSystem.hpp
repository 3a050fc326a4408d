#pragma once
// The momentum predictor of the step (docs/design.md section 4):
//   (M/dt + K) v~ = M (v^n / dt + g) + D^T p^n - (lagged coupling) [- K_c v^k]
// as one node-major system of three unknowns per node. K is the symmetric viscous form with its
// i != j coupling lagged (on the right-hand side), so each node's three rows hold the three
// scalar matrices M/dt + K_ii; at an Eulerian node the 3x3 slip block K_slip
// (solve/EulerianNodes.hpp) couples them, implicit. Dirichlet velocities (walls, no-slip basal
// nodes) are eliminated row by row.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "fem/CsrMatrix.hpp"
#include "solve/EulerianNodes.hpp"
#include "solve/LinearSolver.hpp"
#include "solve/StepState.hpp"

namespace frana::solve {

class MomentumSystem {
public:
    explicit MomentumSystem(const std::string& solver);

    /// The pattern of the node-major system of the step and its Dirichlet values.
    void build(const StepState& state, const EulerianNodes& eulerian);
    /// The three scalar matrices M/dt + K_ii, for the rows pass to fill (P1Pattern shape).
    [[nodiscard]] std::array<fem::CsrMatrix, 3>& scalar_matrices() { return scalar_; }
    /// Row eq of the node-major system from the three scalar rows, the slip block and the
    /// right-hand side `rhs` (per component), with the Dirichlet velocities eliminated.
    void fill_rows(index_t eq, const Vec3& rhs, const EulerianNodes& eulerian);
    /// Solves for v~ (state.v_pred) from the iterate state.v_iter; returns its iterations.
    /// Throws RuntimeFailure if the solve does not converge.
    int solve(StepState& state, const SolveControls& controls);

private:
    std::unique_ptr<LinearSolver> solver_;
    std::array<fem::CsrMatrix, 3> scalar_; ///< per component, the scalar pattern
    fem::CsrMatrix system_;                ///< node-major, 3 unknowns per node
    std::vector<real> rhs_, solution_, dirichlet_value_;
    std::vector<char> dirichlet_;
};

} // namespace frana::solve
