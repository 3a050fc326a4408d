#include "solve/PressureSystem.hpp"

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "fem/dirichlet.hpp"
#include "fem/tet_kernels.hpp"

namespace frana::solve {

void mark_solved(model::ParticleCloud& cloud) {
    parallel_for(cloud.size(), [&](index_t node) {
        cloud.set(node, model::NodeFlag::solved, cloud.has(node, model::NodeFlag::active));
    });
}

PressureSystem::PressureSystem(const std::string& solver, bool weak_surface)
    : solver_(make_linear_solver(solver)), weak_(weak_surface) {}

void PressureSystem::finish_row(index_t eq, const PressureConstraints& constraints,
                                const StepState& state, const ElementStates& elements) {
    lift_[eq] = 0;
    if (weak_ && surface_.on_surface(eq)) {
        // The Robin term acts on p = p^n + dp: its part at p^n goes to the right-hand side.
        const real dt = state.dt;
        lift_[eq] = -surface_.add_row(matrix_, eq, state.p_old, [&](index_t k) {
            const TetState& e = elements.tet(k);
            return 1.0 / e.rho + e.tau / dt;
        });
    }
    constraints.apply_row(matrix_, eq, lift_);
}

void PressureSystem::prepare(int iteration) {
    // A new hierarchy/preconditioner per step; later Picard iterations change the matrix only
    // through the geometry and keep it (update()).
    if (iteration == 1)
        solver_->setup(matrix_);
    else
        solver_->update(matrix_);
}

/// The tau term is the stabilisation of the incremental form: it vanishes for a pressure whose
/// gradient is continuous (a linear one, hydrostatic included), so it does not disturb the
/// state it is meant to keep.
///
/// The divergence is that of the mesh's velocity, in which the Eulerian basal nodes stand
/// still: the Lagrangian elements then keep their volume, which is the material's. With the
/// material's velocity there (the slip velocity), a flow spreading over the surface
/// (div_s v_t > 0) shrank the elements on it by dt div_s v_t per step, although its velocity
/// was divergence-free: a slumping block lost 15 % in 0.5 s.
void PressureSystem::assemble_rhs(const StepState& state, const ElementStates& elements,
                                  const EulerianNodes& eulerian, const VolumeSource& source,
                                  const PressureConstraints& constraints, bool stabilised) {
    const index_t n = state.size();
    const real dt = state.dt;
    const fem::P1Pattern& pattern = state.pattern;
    node_load_.resize(static_cast<std::size_t>(n));
    load_.resize(static_cast<std::size_t>(elements.size()));
    parallel_for(n, [&](index_t eq) {
        const bool is_eulerian = eulerian.is_eulerian(eq);
        for (int i = 0; i < 3; ++i) {
            node_load_[eq].v[i] = is_eulerian ? 0.0 : state.v_pred[i][eq];
            node_load_[eq].pi[i] = state.projection[i][eq];
        }
    });
    parallel_for(elements.size(), [&](index_t k) {
        const auto& eqs = pattern.tet_equations(k);
        const std::array<const NodeLoad*, 4> q{&node_load_[eqs[0]], &node_load_[eqs[1]],
                                               &node_load_[eqs[2]], &node_load_[eqs[3]]};
        const TetState& e = elements.tet(k);
        ElementLoad& l = load_[k];
        const real vol = fem::measure(e.geometry);
        fem::ElementVector u;
        for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = q[a]->v;
        // The volume source as a source of the continuity equation: integral N_a (div v - s).
        const real s = source.at(k);
        l.divergence = -0.25 * (fem::integral_divergence(e.geometry, u) - s * vol) / dt;
        if (stabilised) {
            Vec3 pi = Vec3::Zero();
            for (int a = 0; a < 4; ++a)
                for (int i = 0; i < 3; ++i) pi[i] += 0.25 * q[a]->pi[i];
            l.stabilisation = e.tau / dt * vol;
            l.gradient_jump = elements.loads(k).grad_p_old - pi;
        } else {
            l.stabilisation = 0;
            l.gradient_jump.setZero();
        }
    });
    pattern.gather_rows(
        [&](index_t k, index_t a) -> Eigen::Matrix<real, 1, 1> {
            const ElementLoad& l = load_[k];
            return Eigen::Matrix<real, 1, 1>(
                l.divergence -
                l.stabilisation * fem::gradient_dot(elements.tet(k).geometry, a, l.gradient_jump));
        },
        [&](index_t eq, const Eigen::Matrix<real, 1, 1>& s) {
            // With the known rows' part from the rows pass (finish_row). The solve is for dp
            // less its known values (the lift): zero on those rows, so that the residual the
            // solve stops on is that of the continuity rows.
            rhs_[eq] = constraints.known(eq) ? 0.0 : s[0] + lift_[eq];
        });
}

/// The first iteration starts from dp = 0, the later ones from the last iterate's dp. Not from
/// the last step's increment: the solve stops at a residual relative to the right-hand side,
/// which a smooth error hardly shows (its Laplacian is small), so an error of the last
/// increment that the start carries over is kept and added again at every step. The dam break
/// at h = L/25 then had -3 kPa at the bottom of the back wall at t = 0.14 s where the exact
/// solve gives +2.3 kPa, and at L/35 the error grew until the run diverged (t = 0.174 s); from
/// dp = 0 it takes no more iterations.
///
/// The known rows are identities, dp = -p^n on the free surface, and the continuity rows carry
/// their part as a lift. The solve is for the rest: zero on the known rows, which it then
/// leaves alone (their rows and columns are decoupled). With those values in the system
/// instead, the norm of the right-hand side was that of the pressures of the nodes that had
/// just come to the surface (hundreds of pascals on unit rows) against continuity rows of
/// order h^3 div(v) / dt: the start met the relative tolerance at once, and the step kept its
/// predictor's velocity (docs/solver.md, "The pressure solve's stopping test").
SolveReport PressureSystem::solve(StepState& state, const PressureConstraints& constraints,
                                  int iteration, const SolveControls& controls) {
    const index_t n = state.size();
    parallel_for(n, [&](index_t eq) {
        if (constraints.known(eq) || iteration == 1) state.dp[eq] = 0.0;
    });
    const auto r = solver_->solve(rhs_, state.dp, controls);
    parallel_for(n, [&](index_t eq) {
        if (constraints.known(eq)) state.dp[eq] = constraints.increment(eq);
        state.p[eq] = state.p_old[eq] + state.dp[eq];
    });
    if (!r.converged)
        throw RuntimeFailure("pressure solve did not converge: " + std::to_string(r.iterations) +
                             " iterations, residual " + std::to_string(r.relative_residual));
    return r;
}

SolveReport PressureSystem::hydrostatic(model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                                        StepState& state, const model::MaterialTable& materials,
                                        const Vec3& gravity, const SolveControls& controls) {
    state.dofs.assign(mesh, cloud.size());
    state.pattern.build(mesh, state.dofs);
    const index_t n = state.dofs.size();
    const auto x = cloud.position();
    std::vector<fem::TetGeometry> geometry(static_cast<std::size_t>(mesh.kept_count()));
    std::vector<real> rho(geometry.size());
    parallel_for(mesh.kept_count(), [&](index_t k) {
        const auto& t = mesh.kept_tet(k);
        geometry[k] = fem::tet_geometry(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
        rho[k] = element_density(cloud, t, materials);
    });
    state.pattern.assemble_matrix(
        matrix_, [&](index_t k) -> fem::Mat4 { return fem::laplacian(geometry[k]) / rho[k]; },
        mat_buffer_);
    std::vector<real> rhs(static_cast<std::size_t>(n)), p(rhs.size(), 0.0);
    state.pattern.assemble_vector(
        rhs, [&](index_t k) -> fem::Vec4 { return fem::gradient_load(geometry[k], gravity); },
        vec_buffer_);
    std::vector<char> surface(rhs.size(), 0);
    if (weak_) {
        surface_.prepare(mesh, cloud, state);
        parallel_for(n, [&](index_t eq) {
            if (surface_.on_surface(eq))
                (void)surface_.add_row(matrix_, eq, p, [&](index_t k) { return 1.0 / rho[k]; });
        });
    } else {
        for (index_t eq = 0; eq < n; ++eq)
            surface[eq] = cloud.has(state.dofs.node(eq), model::NodeFlag::free_surface);
    }
    fem::apply_dirichlet(matrix_, rhs, surface, p);
    solver_->setup(matrix_);
    const auto r = solver_->solve(rhs, p, controls);
    if (!r.converged)
        throw RuntimeFailure("initial pressure solve did not converge: " +
                             std::to_string(r.iterations) + " iterations");
    for (index_t eq = 0; eq < n; ++eq) cloud.pressure()[state.dofs.node(eq)] = p[eq];
    mark_solved(cloud);
    return r;
}

} // namespace frana::solve
