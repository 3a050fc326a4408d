#include "solve/MomentumSystem.hpp"

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "fem/dirichlet.hpp"

namespace frana::solve {

MomentumSystem::MomentumSystem(const std::string& solver) : solver_(make_linear_solver(solver)) {}

void MomentumSystem::build(const StepState& state, const EulerianNodes& eulerian) {
    const index_t n = state.size();
    state.pattern.shape(scalar_[0]);
    const fem::CsrMatrix& scalar = scalar_[0];
    fem::CsrMatrix& A = system_;
    A.rows = 3 * n;
    A.block_size = 3;
    A.row_start.resize(static_cast<std::size_t>(3 * n + 1));
    A.row_start[0] = 0;
    for (index_t eq = 0; eq < n; ++eq) {
        const index_t length =
            scalar.row_start[eq + 1] - scalar.row_start[eq] + (eulerian.is_eulerian(eq) ? 2 : 0);
        for (int i = 0; i < 3; ++i) A.row_start[3 * eq + i + 1] = A.row_start[3 * eq + i] + length;
    }
    A.column.resize(static_cast<std::size_t>(A.row_start[3 * n]));
    A.value.resize(A.column.size());
    parallel_for(n, [&](index_t eq) {
        const bool block = eulerian.is_eulerian(eq);
        for (int i = 0; i < 3; ++i) {
            index_t pos = A.row_start[3 * eq + i];
            for (index_t k = scalar.row_start[eq]; k < scalar.row_start[eq + 1]; ++k) {
                const index_t c = scalar.column[k];
                if (c == eq && block)
                    for (int j = 0; j < 3; ++j) A.column[pos++] = 3 * eq + j;
                else
                    A.column[pos++] = 3 * c + i;
            }
        }
    });
    rhs_.resize(static_cast<std::size_t>(3 * n));
    solution_.resize(rhs_.size());
    dirichlet_value_.resize(rhs_.size());
    dirichlet_.resize(rhs_.size());
    parallel_for(n, [&](index_t eq) {
        for (int i = 0; i < 3; ++i) {
            dirichlet_[3 * eq + i] = state.dirichlet[eq];
            dirichlet_value_[3 * eq + i] = state.wall_velocity[i][eq];
        }
    });
}

void MomentumSystem::fill_rows(index_t eq, const Vec3& rhs, const EulerianNodes& eulerian) {
    fem::CsrMatrix& A = system_;
    const index_t slot = eulerian.slot(eq);
    for (int i = 0; i < 3; ++i) {
        const fem::CsrMatrix& scalar = scalar_[i];
        const index_t r = 3 * eq + i;
        index_t pos = A.row_start[r];
        for (index_t k = scalar.row_start[eq]; k < scalar.row_start[eq + 1]; ++k) {
            if (scalar.column[k] == eq && slot != invalid_index) {
                const Eigen::Matrix3d& block = eulerian.node(slot).block;
                for (int j = 0; j < 3; ++j)
                    A.value[pos++] = (j == i ? scalar.value[k] : 0.0) + block(i, j);
            } else {
                A.value[pos++] = scalar.value[k];
            }
        }
        rhs_[r] = rhs[i];
        fem::apply_dirichlet_row(A, r, rhs_, dirichlet_, dirichlet_value_);
    }
}

int MomentumSystem::solve(StepState& state, const SolveControls& controls) {
    const index_t n = state.size();
    parallel_for(n, [&](index_t eq) {
        for (int i = 0; i < 3; ++i) solution_[3 * eq + i] = state.v_iter[i][eq];
    });
    solver_->setup(system_);
    const auto r = solver_->solve(rhs_, solution_, controls);
    if (!r.converged)
        throw RuntimeFailure("momentum solve did not converge: " + std::to_string(r.iterations) +
                             " iterations, residual " + std::to_string(r.relative_residual));
    parallel_for(n, [&](index_t eq) {
        for (int i = 0; i < 3; ++i) state.v_pred[i][eq] = solution_[3 * eq + i];
    });
    return r.iterations;
}

} // namespace frana::solve
