#include "solve/FractionalStep.hpp"

#include <cmath>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>

#include "core/Stopwatch.hpp"
#include "core/parallel.hpp"
#include "solve/assembly.hpp"

namespace frana::solve {

namespace {

/// |a|^2 and |a - b|^2 over the three components, summed in an order that does not depend on
/// the thread count.
std::pair<real, real> squared_norms(const Fields& a, const Fields& b) {
    using Sums = std::pair<real, real>;
    const auto n = static_cast<index_t>(a[0].size());
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<index_t>(0, n, 4096), Sums{0, 0},
        [&](const tbb::blocked_range<index_t>& r, Sums s) {
            for (int i = 0; i < 3; ++i)
                for (index_t eq = r.begin(); eq != r.end(); ++eq) {
                    s.first += a[i][eq] * a[i][eq];
                    s.second += (a[i][eq] - b[i][eq]) * (a[i][eq] - b[i][eq]);
                }
            return s;
        },
        [](Sums x, Sums y) {
            return Sums{x.first + y.first, x.second + y.second};
        });
}

} // namespace

FractionalStep::FractionalStep(FractionalStepParams params, const model::MaterialTable& materials,
                               const std::vector<model::Wall>& walls,
                               const std::vector<model::SlidingSurface>& surfaces)
    : params_(std::move(params)), materials_(materials), walls_(walls),
      slip_(model::basal_slip_table(surfaces, materials)),
      stabilised_(params_.incremental && params_.stabilisation > 0), eulerian_(walls_, slip_),
      momentum_(params_.solver),
      pressure_(params_.pressure_solver.empty() ? params_.solver : params_.pressure_solver,
                params_.weak_free_surface) {}

SolveReport FractionalStep::initial_pressure(model::ParticleCloud& cloud,
                                             const mesh::TetMesh& mesh) {
    return pressure_.hydrostatic(cloud, mesh, state_, materials_, params_.gravity,
                                 params_.pressure);
}

StepReport FractionalStep::advance(model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                                   const StepInputs& inputs) {
    StepReport report;
    Stopwatch clock;
    begin_step(cloud, mesh, inputs.dt);
    prepare_iterations(cloud, mesh, inputs.dilatation, report);
    report.assembly_seconds += clock.seconds();
    for (int it = 1; it <= params_.picard_max; ++it)
        if (iterate(cloud, it, report)) break;
    report.capped_nodes = eulerian_.cap_speeds(state_);
    write_back(cloud);
    mark_solved(cloud);
    return report;
}

void FractionalStep::begin_step(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                                real dt) {
    StepState& s = state_;
    s.dt = dt;
    s.dofs.assign(mesh, cloud.size());
    s.pattern.build(mesh, s.dofs, fem::P1Pattern::TetOrder::by_equation);
    s.resize(s.dofs.size());
    pressure_.begin(s.size());
    parallel_for(s.size(), [&](index_t eq) {
        const index_t node = s.dofs.node(eq);
        for (int i = 0; i < 3; ++i) s.v_old[i][eq] = s.v_iter[i][eq] = cloud.velocity()[node][i];
        s.p[eq] = cloud.pressure()[node];
        s.fixed[eq] = cloud.is_fixed(node);
        s.dirichlet[eq] = cloud.has(node, model::NodeFlag::wall);
        s.free_surface[eq] = cloud.has(node, model::NodeFlag::free_surface);
        const bool moving_wall =
            cloud.has(node, model::NodeFlag::wall) && cloud.boundary()[node] >= 0;
        for (int i = 0; i < 3; ++i)
            s.wall_velocity[i][eq] = moving_wall ? walls_[cloud.boundary()[node]].velocity[i] : 0.0;
    });
}

void FractionalStep::prepare_iterations(const model::ParticleCloud& cloud,
                                        const mesh::TetMesh& mesh, std::span<const real> dilatation,
                                        StepReport& report) {
    StepState& s = state_;
    const index_t n = s.size();
    eulerian_.classify(cloud, s, mesh.h);
    new_nodes_.carry_state(cloud, s, eulerian_);
    if (!params_.basal_convection) eulerian_.transport(cloud, mesh, s);
    momentum_.build(s, eulerian_);
    // The iterations start from the velocity extrapolated with the last step's rate,
    // v^n + dt a^n: the mesh of the first iteration then sits within O(dt^2) of the converged
    // one, and a smooth flow meets picard_tol in one iteration. An Eulerian node solved in the
    // last step extrapolates its tangential velocity too: the friction threshold is
    // linearised at the iterate's slip speed, and a sliding block whose base started each
    // step from v^n felt its friction's lag as drag (-22.6 % of Coulomb's displacement at
    // 45/30 deg; -15.6 % with it).
    if (params_.extrapolate) {
        const auto a = cloud.acceleration();
        parallel_for(n, [&](index_t eq) {
            const index_t node = s.dofs.node(eq);
            if (s.dirichlet[eq]) return;
            Vec3 rate(a[node][0], a[node][1], a[node][2]);
            if (s.fixed[eq]) {
                const index_t b = eulerian_.slot(eq);
                if (b == invalid_index || !cloud.has(node, model::NodeFlag::solved)) return;
                rate -= eulerian_.node(b).held * rate;
            }
            for (int i = 0; i < 3; ++i) s.v_iter[i][eq] = s.v_old[i][eq] + s.dt * rate[i];
        });
    }
    report.basal_nodes = 0;
    for (index_t eq = 0; eq < n; ++eq)
        report.basal_nodes += cloud.has(s.dofs.node(eq), model::NodeFlag::basal) ? 1 : 0;
    report.slipping_nodes = eulerian_.size();
    // Non-incremental (seed 4.50-4.52): the predictor sees no pressure and the pressure is
    // solved afresh. The incremental form keeps p^n in the predictor.
    parallel_for(n, [&](index_t eq) { s.p_old[eq] = params_.incremental ? s.p[eq] : 0.0; });
    report.pinned_pressures =
        constraints_.impose(s, params_.surface_release, params_.weak_free_surface);
    pressure_.prepare_surface(mesh, cloud, s);
    elements_.prepare(cloud, mesh, s, materials_);
    source_.spread(cloud, s, elements_, dilatation);
}

bool FractionalStep::iterate(const model::ParticleCloud& cloud, int it, StepReport& report) {
    StepState& s = state_;
    Stopwatch clock;
    elements_.update(cloud, s, materials_,
                     {params_.regularisation, stabilised_ ? params_.stabilisation : 0.0});
    eulerian_.update_blocks(s, elements_,
                            {params_.regularisation, params_.slip_regularisation, params_.penalty,
                             params_.incremental, params_.basal_convection});
    assemble_systems(s, elements_, eulerian_, constraints_, params_.gravity, momentum_, pressure_);
    report.assembly_seconds += clock.seconds();

    predict(it, report);
    eulerian_.record_reactions(s);

    clock.restart();
    Stopwatch solve_clock;
    const SolveReport r = pressure_.solve(s, constraints_, it, params_.pressure);
    report.pressure_solve_seconds += solve_clock.seconds();
    report.pressure_iterations += r.iterations;
    report.pressure_setup_seconds += r.setup_seconds;
    report.solve_seconds += clock.seconds();

    clock.restart();
    correction_.apply(s, elements_, eulerian_, params_.weak_free_surface);
    report.assembly_seconds += clock.seconds();

    const auto [vn2, diff2] = squared_norms(s.v_new, s.v_iter);
    report.picard_change = vn2 > 0 ? std::sqrt(diff2) / std::sqrt(vn2) : 0;
    report.picard_iterations = it;
    std::swap(s.v_iter, s.v_new);
    report.picard_converged = report.picard_change <= params_.picard_tol;
    return report.picard_converged;
}

void FractionalStep::predict(int it, StepReport& report) {
    // The pressure matrix is complete: its preconditioner is set up on this thread while the
    // momentum predictor and the pressure right-hand side are computed by the others. hypre's
    // setup is serial (docs/solver.md, "Performance"), so on two threads this hides the
    // shorter of the two.
    Stopwatch clock;
    double momentum_seconds = 0, pressure_rhs_seconds = 0;
    tbb::task_group overlap;
    overlap.run([&] {
        Stopwatch task_clock;
        report.momentum_iterations += momentum_.solve(state_, params_.momentum);
        momentum_seconds = task_clock.seconds();
        task_clock.restart();
        pressure_.assemble_rhs(state_, elements_, eulerian_, source_, constraints_, stabilised_);
        pressure_rhs_seconds = task_clock.seconds();
    });
    try {
        pressure_.prepare(it);
    } catch (...) {
        // The task refers to this frame: wait for it, and report the setup's failure rather
        // than the task's.
        try {
            overlap.wait();
        } catch (...) {
        }
        throw;
    }
    overlap.wait();
    report.momentum_seconds += momentum_seconds;
    report.assembly_seconds += pressure_rhs_seconds;
    report.solve_seconds += clock.seconds() - pressure_rhs_seconds;
}

void FractionalStep::write_back(model::ParticleCloud& cloud) const {
    const StepState& s = state_;
    const real dt = s.dt;
    parallel_for(s.size(), [&](index_t eq) {
        const index_t node = s.dofs.node(eq);
        for (int i = 0; i < 3; ++i) {
            cloud.acceleration()[node][i] = (s.v_iter[i][eq] - s.v_old[i][eq]) / dt;
            cloud.velocity()[node][i] = s.v_iter[i][eq];
        }
        cloud.pressure_rate()[node] = s.free_surface[eq] ? 0.0 : (s.p[eq] - s.p_old[eq]) / dt;
        cloud.pressure()[node] = s.p[eq];
    });
}

} // namespace frana::solve
