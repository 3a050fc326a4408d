#include "sim/Simulation.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "core/exit_codes.hpp"
#include "core/stop_signal.hpp"
#include "frana/version.hpp"
#include "mesh/boundary.hpp"
#include "sim/divergence.hpp"
#include "sim/domain.hpp"
#include "sim/move_particles.hpp"
#include "sim/volume_ledger.hpp"
#include "sim/volume_relaxation.hpp"

namespace frana::sim {

namespace fsys = std::filesystem;

solve::FractionalStepParams fractional_step_params(const model::CaseSpec& spec) {
    solve::FractionalStepParams p;
    p.dt = spec.time.dt;
    p.gravity = spec.gravity;
    p.picard_max = spec.numerics.picard_max;
    p.picard_tol = spec.numerics.picard_tol;
    p.regularisation = spec.numerics.N;
    p.slip_regularisation = spec.numerics.N_slip;
    p.penalty = spec.numerics.penalty;
    p.basal_convection = spec.numerics.basal_convection;
    p.extrapolate = spec.numerics.extrapolate;
    // "auto": CG + Jacobi for the momentum systems (cheap to set up, few iterations from the
    // last iterate), CG + BoomerAMG for the pressure (iterations independent of the mesh
    // size), as bench/bench_solvers measured at 100k nodes.
    if (spec.numerics.solver == "auto") {
        p.solver = "cg_jacobi";
        p.pressure_solver = "cg_amg";
    } else {
        p.solver = p.pressure_solver = spec.numerics.solver;
    }
    p.incremental = spec.numerics.scheme != "fractional_step_seed";
    p.stabilisation = spec.numerics.stabilisation;
    p.surface_release = spec.numerics.surface_release;
    p.weak_free_surface = spec.numerics.free_surface == "weak";
    return p;
}

Simulation::Simulation(model::CaseSpec spec, model::ParticleCloud cloud, model::Solids solids,
                       mesh::Mesher mesher, RunOptions options)
    : spec_(std::move(spec)), cloud_(std::move(cloud)), solids_(std::move(solids)),
      mesher_(std::move(mesher)), options_(std::move(options)),
      end_(options_.end_time.value_or(spec_.time.end)),
      add_remove_{spec_.numerics.spacing,       spec_.numerics.r_min,       spec_.numerics.r_max,
                  spec_.numerics.r_min_surface, spec_.numerics.node_budget, {}},
      progress_(options_.progress, options_.progress_terminal) {
    if (spec_.numerics.scheme == "monolithic")
        throw_input_error(spec_.file.string(), "numerics.scheme", "\"monolithic\" is not available",
                          "\"fractional_step\" (or \"fractional_step_seed\")");
    if (spec_.numerics.solver != "auto") {
        const auto names = solve::linear_solver_names();
        if (std::find(names.begin(), names.end(), spec_.numerics.solver) == names.end())
            throw_input_error(spec_.file.string(), "numerics.solver",
                              fmt::format("unknown solver \"{}\"", spec_.numerics.solver),
                              fmt::format("\"auto\" or one of {}", fmt::join(names, ", ")));
    }
    if (options_.end_time && !(*options_.end_time > 0))
        throw InputError(fmt::format("--end-time: must be > 0 (got {})", *options_.end_time));
}

RunSummary Simulation::run() {
    wall_.restart();
    start();
    RunSummary summary;
    try {
        while (state_.time < end_ * (1 - 1e-12) && step()) {
        }
        summary = finish();
    } catch (const InputError& e) {
        // Everything the run reads was read before the loop: what fails now is a write.
        throw OutputFailure(
            fmt::format("{}; {}", e.what(),
                        state_.checkpoint_time
                            ? fmt::format("the last complete checkpoint {} (t = {:.6g} s) is kept",
                                          checkpoint_file().string(), *state_.checkpoint_time)
                            : std::string("no checkpoint was written yet")));
    }
    if (summary.status == "diverged") throw RuntimeFailure(summary.failure);
    return summary;
}

// --- the parts of run() --------------------------------------------------------------------------

/// The state at the first step: a fresh one, or the checkpoint's; the outputs; the first mesh,
/// the scheme, and at t = 0 the initial pressure and the first record and output.
void Simulation::start() {
    std::optional<Checkpoint> resumed;
    if (options_.restart) resumed = resume();
    {
        std::error_code ec;
        fsys::create_directories(options_.out / "vtk", ec);
        if (ec)
            throw OutputFailure(fmt::format("{}: cannot create the output folder ({})",
                                            (options_.out / "vtk").string(), ec.message()));
    }
    if (!resumed) state_ = fresh_state();
    recorder_.emplace(spec_, options_.out, options_.georeference, cloud_,
                      resumed ? &*resumed : nullptr);
    if (recorder_->lost_earlier_rows())
        state_.warnings.push_back(fmt::format(
            "resumed at t = {:.6g} s without the earlier probes.csv or steps.csv: their rows "
            "before that time are missing",
            state_.time));
    resumed.reset();

    const Stopwatch clock;
    mesh_ = &mesher_.remesh(cloud_, solids_);
    state_.timings.tessellation += clock.seconds();
    const index_t materials = spec_.materials.size();
    if (state_.resumed_from) {
        // A checkpoint without a ledger: the ledger starts from the volumes at t = 0, and what
        // changed up to the checkpoint counts as the remeshing's.
        if (state_.ledger.empty()) {
            state_.ledger = VolumeLedger(state_.volume_start, std::vector<real>(materials, 0.0));
            state_.ledger.close(mesh::kept_volume_by_material(*mesh_, cloud_, materials),
                                flying_volume(cloud_, materials), state_.outflow);
        }
        take_step(nullptr); // the scheme
        return;
    }
    state_.volume_start = mesh::kept_volume_by_material(*mesh_, cloud_, materials);
    state_.ledger = VolumeLedger(state_.volume_start, flying_volume(cloud_, materials));
    take_step(nullptr); // the scheme and the initial pressure
    state_.courant_h = mesh_->h;
    record();
    output();
}

/// A resumed run takes the cloud and the run's state from the checkpoint; the case, its solids
/// and the mesher are the case's (the hash says they are the same). Returns the checkpoint, its
/// cloud moved out.
Checkpoint Simulation::resume() {
    Checkpoint c = read_checkpoint(checkpoint_file(), spec_, options_.case_hash);
    cloud_ = std::move(c.cloud);
    state_ = c.state;
    ++state_.restarts;
    state_.resumed_from = state_.checkpoint_time = state_.time;
    if (c.frana_version != version_string)
        state_.warnings.push_back(
            fmt::format("resumed from a checkpoint of frana {} (this is {}): the result may "
                        "differ from an unbroken run",
                        c.frana_version, version_string));
    if (c.advected && mesher_.params().alpha_shape.uses_last_mesh())
        mesher_.restore_domain(std::move(*c.advected));
    return c;
}

RunState Simulation::fresh_state() const {
    RunState s;
    s.dt = spec_.time.dt;
    const real every = spec_.output.checkpoint_every;
    s.next_checkpoint = every > 0 ? every : std::numeric_limits<real>::infinity();
    s.speed_limit = speed_limit(cloud_, spec_);
    s.outflow.assign(static_cast<std::size_t>(spec_.materials.size()), 0);
    return s;
}

/// One step: the time step, the mesh, the solve and its checks, the outputs, the particles
/// added and removed, the steps.csv row and the checkpoint. False if the run ends with it
/// (diverged or stopped).
bool Simulation::step() {
    StepRecord r;
    r.dt = choose_time_step();
    const Stopwatch clock;
    if (!remesh_for_step()) return false;
    r.t_mesh = clock.seconds();
    state_.timings.tessellation += r.t_mesh;
    state_.courant_h = mesh_->h;
    // Volume of the step's mesh before and after the move: the change is the solver's
    // (incompressibility), the change from one step's "moved" to the next one's "remeshed" is
    // the remeshing's and the add/remove's.
    r.volume_remeshed = mesh::kept_volume(*mesh_, cloud_.position());
    r.remeshed = mesh::kept_volume_by_material(*mesh_, cloud_, spec_.materials.size());

    const std::optional<solve::StepReport> report = take_step(&r.dt);
    if (!report) return false;
    r.report = *report;
    r.moved = move_particles(cloud_, *mesh_, solids_, r.dt, spec_.gravity);
    count_step(r);
    if (!check_step(r.report)) return false;

    // A stop request ends the run after this step, with the outputs of a last step.
    const bool last = state_.time >= end_ * (1 - 1e-12) || stop_requested();
    r.t_output = record_outputs(last);
    add_and_remove(r);
    recorder_->write_step(r);
    state_.wall_seconds = state_.wall_earlier + wall_.seconds();

    // The checkpoint holds the state the next step starts from.
    if (state_.time >= state_.next_checkpoint - 1e-9 * spec_.output.checkpoint_every || last)
        checkpoint();
    show_progress(false);
    if (last && state_.time < end_ * (1 - 1e-12)) {
        state_.status = "stopped";
        return false;
    }
    return true;
}

/// The end: the volumes on a fresh mesh (on the last one of a run that diverged), the last
/// outputs, the timings, and summary.json.
RunSummary Simulation::finish() {
    if (state_.status != "diverged") {
        // The state at the end on a fresh mesh: volumes as the next step would see them.
        const Stopwatch clock;
        mesh_ = &mesher_.remesh(cloud_, solids_);
        state_.timings.tessellation += clock.seconds();
    }
    const index_t materials = spec_.materials.size();
    auto volume_end = mesh::kept_volume_by_material(*mesh_, cloud_, materials);
    std::vector<real> flying_end = flying_volume(cloud_, materials);
    state_.ledger.close(volume_end, flying_end, state_.outflow);
    // The envelope at the end: also of a run that diverged (its steps up to the last good
    // one), unless the last output wrote it already.
    state_.timings.output += recorder_->finish();
    state_.wall_seconds = state_.wall_earlier + wall_.seconds();
    RunTimings& tm = state_.timings;
    tm.other =
        std::max(0.0, state_.wall_seconds - tm.tessellation - tm.assembly - tm.solve - tm.output);
    show_progress(true);
    RunSummary summary = RunSummary::of(state_, std::move(volume_end), std::move(flying_end));
    write_summary(options_.out / "summary.json", spec_, summary, recorder_->probes(),
                  recorder_->envelope(), options_.threads);
    return summary;
}

// --- the parts of a step -------------------------------------------------------------------------

/// Time step: fixed, or the Courant limit on h / |v| capped by dt_max (the controller's, kept
/// in the state). The step's is shortened to end on the end time, unless it is within rounding
/// of a full one: a run to T/2 then takes the same steps as the first half of a run to T.
real Simulation::choose_time_step() {
    if (spec_.time.adaptive) {
        const real vmax = std::max(worst_node(cloud_).speed, 1e-12);
        state_.dt = std::min(spec_.time.dt_max, spec_.time.courant * state_.courant_h / vmax);
    }
    const real t = state_.time;
    return end_ - t < state_.dt * (1 - 1e-9) ? end_ - t : state_.dt;
}

/// The step's mesh: a new one after particles were added or removed, at every step without a
/// distortion bound, else when the mesh is too distorted. False if the run diverged there.
bool Simulation::remesh_for_step() {
    if (!remesh_ && spec_.numerics.remesh_beta > 0 &&
        mesher_.distortion(cloud_) <= spec_.numerics.remesh_beta)
        return true;
    // Particles that coincide are bad input at t = 0, but a flow that piles them up (pushed out
    // of a wall into the same corner) has diverged.
    try {
        mesh_ = &mesher_.remesh(cloud_, solids_);
    } catch (const InputError& e) {
        diverge(
            state_.step + 1, state_.time,
            fmt::format("{}; fastest node: {}", e.what(), fastest_node(cloud_, spec_.materials)));
        return false;
    }
    return true;
}

/// Every call into the solver is made here and nowhere else. The first call makes the scheme.
/// `dt_step` null: the start of the run, where a fresh one (not resumed) solves the initial
/// pressure on the mesh. Else the step of *dt_step on the step's mesh, with the volume
/// relaxation's rates: a failed linear solve (an element turned inside out by the iteration's
/// move, a preconditioner breaking down) leaves the cloud as it was, and the step is taken
/// again on the same mesh at half the dt (*dt_step halved), up to time.retries times. Returns
/// the step's report; nothing at the start, or if the step failed (the run diverged).
std::optional<solve::StepReport> Simulation::take_step(real* dt_step) {
    if (!scheme_)
        scheme_.emplace(fractional_step_params(spec_), spec_.materials, spec_.walls, spec_.basal);
    solve::FractionalStep& scheme = *scheme_;
    if (dt_step == nullptr) {
        if (!state_.resumed_from) scheme.initial_pressure(cloud_, *mesh_);
        return std::nullopt;
    }
    real& dt = *dt_step;
    // The rates are those of the step as asked, also when a retry halves it.
    std::vector<real> dilatation;
    if (spec_.numerics.volume_relaxation > 0)
        dilatation =
            volume_relaxation_rates(*mesh_, cloud_, spec_.materials.size(), state_.volume_start,
                                    state_.outflow, spec_.numerics.volume_relaxation, dt);
    for (int attempt = 0;; ++attempt) {
        try {
            return scheme.advance(cloud_, *mesh_, {dt, dilatation});
        } catch (const RuntimeFailure& e) {
            const index_t at = state_.step + 1;
            if (attempt >= spec_.time.retries) {
                diverge(at, state_.time + dt,
                        fmt::format("{}{}; fastest node: {}", e.what(),
                                    attempt > 0
                                        ? fmt::format(" (also at {} halvings of dt)", attempt)
                                        : std::string(),
                                    fastest_node(cloud_, spec_.materials)));
                return std::nullopt;
            }
            ++state_.retries;
            state_.warn(fmt::format("step {} (t = {:.6g} s): {} at dt = {:.3g} s; taken again at "
                                    "dt = {:.3g} s",
                                    at, state_.time, e.what(), dt, 0.5 * dt));
            dt *= 0.5;
        }
    }
}

/// The step taken: the time, the step count and the counters.
void Simulation::count_step(StepRecord& r) {
    state_.time += r.dt;
    ++state_.step;
    state_.timings.assembly += r.report.assembly_seconds;
    state_.timings.solve += r.report.solve_seconds;
    const auto active = static_cast<index_t>(mesh_->tessellated_nodes);
    state_.nodes_max = std::max(state_.nodes_max, active);
    state_.node_steps += active;
    r.step = state_.step;
    r.time = state_.time;
    r.nodes = active;
}

/// The divergence watch after the step; false if the run diverged.
bool Simulation::check_step(const solve::StepReport& report) {
    StepDiagnosis d = diagnose_step(cloud_, spec_.materials, report, state_.speed_limit,
                                    state_.step, state_.time, spec_.numerics.picard_tol);
    if (d.divergence) {
        diverge(state_.step, state_.time, *d.divergence);
        return false;
    }
    if (d.warning) state_.warn(std::move(*d.warning));
    return true;
}

/// The step's record, and its output when one is due (or it is the last step); returns the
/// seconds of both.
double Simulation::record_outputs(bool last) {
    const double before = state_.timings.output;
    record();
    if (state_.time >= state_.next_output - 1e-9 * spec_.output.every || last) output();
    return state_.timings.output - before;
}

/// Add and remove particles on this step's mesh (the next step retessellates), and those that
/// left the domain; the volumes after the move, in `r`.
void Simulation::add_and_remove(StepRecord& r) {
    r.volumes = mesh::kept_volume_by_material(*mesh_, cloud_, spec_.materials.size());
    r.volume_moved = mesh::kept_volume(*mesh_, cloud_.position());
    r.isolated = cloud_.count(model::NodeFlag::isolated);
    if (spec_.numerics.volume_control)
        add_remove_.surface_quota = mesh::surface_quota(cloud_, r.volumes, state_.volume_start);
    mesher_.remember_domain(cloud_.position());
    const auto counts = mesh::add_remove_particles(cloud_, *mesh_, solids_, add_remove_);
    mesher_.follow_domain(counts.new_index, cloud_.size());
    std::vector<index_t> after_leaving;
    const index_t left =
        spec_.domain ? leave_domain(cloud_, *spec_.domain, state_.outflow, &after_leaving) : 0;
    if (left > 0) mesher_.follow_domain(after_leaving, cloud_.size());
    state_.left_domain += left;
    remesh_ = counts.added > 0 || counts.removed > 0 || left > 0;
    // Removal compacts the cloud: the envelope finds its basal nodes again.
    if (counts.removed > 0 || left > 0) recorder_->reindex(cloud_);
    r.added = counts.added;
    r.removed = counts.removed;
    r.added_by_material = counts.added_by_material;
    r.removed_by_material = counts.removed_by_material;
    r.advected_kept = mesh_->advected_kept;
    r.remembered_kept = mesh_->remembered_kept;
    r.splash_dropped = mesh_->splash_dropped;
    const index_t materials = spec_.materials.size();
    r.added_by_material.resize(static_cast<std::size_t>(materials), 0);
    r.removed_by_material.resize(static_cast<std::size_t>(materials), 0);
    r.outflow = state_.outflow;
    state_.ledger.count_nodes(r.added_by_material, r.removed_by_material);
    r.ledger =
        state_.ledger.step(r.remeshed, r.volumes, flying_volume(cloud_, materials), state_.outflow);
}

// --- outputs and bookkeeping ---------------------------------------------------------------------

/// The probes and the envelope on the state at the current time.
void Simulation::record() {
    state_.timings.output += recorder_->record(state_.time, cloud_, *mesh_);
}

/// The output of the current step; the next one is due output.every later.
void Simulation::output() {
    state_.timings.output += recorder_->output(state_.time, state_.step, cloud_, *mesh_);
    const real every = spec_.output.every;
    while (state_.next_output <= state_.time + 1e-9 * every) state_.next_output += every;
}

/// OUT/checkpoint.h5 with the state the next step starts from; the next periodic one is due
/// output.checkpoint_every later.
void Simulation::checkpoint() {
    const Stopwatch c;
    state_.wall_seconds = state_.wall_earlier + wall_.seconds();
    const std::optional<EnvelopeState> e = recorder_->envelope_state();
    write_checkpoint(checkpoint_file(), spec_, options_.case_hash, cloud_, state_,
                     recorder_->probes().state(), e ? &*e : nullptr,
                     &mesher_.advected_domain().data());
    state_.checkpoint_time = state_.time;
    const real every = spec_.output.checkpoint_every;
    while (state_.next_checkpoint <= state_.time + 1e-9 * every) state_.next_checkpoint += every;
    state_.timings.output += c.seconds();
}

void Simulation::diverge(index_t at_step, real at_time, const std::string& what) {
    state_.status = "diverged";
    state_.failure = divergence_failure(at_step, at_time, what, recorder_->last_output_time(),
                                        checkpoint_file(), state_.checkpoint_time);
}

void Simulation::show_progress(bool final) {
    progress_.show(state_, end_, mesh_->tessellated_nodes, wall_.seconds(), final);
}

fsys::path Simulation::checkpoint_file() const {
    return options_.out / "checkpoint.h5";
}

} // namespace frana::sim
