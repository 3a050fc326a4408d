#include "solve/correction.hpp"

#include "core/parallel.hpp"
#include "fem/tet_kernels.hpp"

namespace frana::solve {

void VelocityCorrection::apply(StepState& state, const ElementStates& elements,
                               const EulerianNodes& eulerian, bool gradient_at_surface) {
    const fem::P1Pattern& pattern = state.pattern;
    const real dt = state.dt;
    dp_sum_.resize(static_cast<std::size_t>(elements.size()));
    dp_gradient_.resize(dp_sum_.size());
    parallel_for(elements.size(), [&](index_t k) {
        const auto& eqs = pattern.tet_equations(k);
        real sum = 0;
        fem::Vec4 dp;
        for (int a = 0; a < 4; ++a) {
            dp[a] = state.dp[eqs[a]];
            sum += dp[a];
        }
        dp_sum_[k] = sum;
        dp_gradient_[k] = elements.tet(k).geometry.grad.transpose() * dp;
    });
    pattern.gather_rows(
        [&](index_t k, index_t a) -> Vec3 {
            const fem::TetGeometry& g = elements.tet(k).geometry;
            const index_t eq = pattern.tet_equations(k)[a];
            if (eulerian.is_eulerian(eq) || (gradient_at_surface && state.free_surface[eq]))
                return -fem::nodal_share(g) * dp_gradient_[k];
            return fem::divergence_transpose_row(g, dp_sum_[k], a);
        },
        [&](index_t eq, const Vec3& f) {
            Vec3 correction = Vec3::Zero();
            if (!state.dirichlet[eq]) {
                correction = (dt / state.mass[eq]) * f;
                if (const index_t b = eulerian.slot(eq); b != invalid_index)
                    correction -= eulerian.node(b).held * correction;
            }
            for (int i = 0; i < 3; ++i) state.v_new[i][eq] = state.v_pred[i][eq] + correction[i];
        });
}

} // namespace frana::solve
