#include "sim/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <system_error>
#include <variant>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/Stopwatch.hpp"
#include "core/error.hpp"
#include "core/exit_codes.hpp"
#include "core/log.hpp"
#include "core/stop_signal.hpp"
#include "frana/version.hpp"
#include "io/atomic_file.hpp"
#include "io/envelope_h5.hpp"
#include "io/envelope_vtu.hpp"
#include "io/vtk_output.hpp"
#include "mesh/add_remove.hpp"
#include "mesh/boundary.hpp"
#include "sim/Envelope.hpp"
#include "sim/Probes.hpp"
#include "sim/checkpoint.hpp"
#include "sim/domain.hpp"
#include "sim/growing_csv.hpp"
#include "sim/step_table.hpp"
#include "sim/wall_force.hpp"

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
    return p;
}

namespace {

std::string clock_string(double seconds) {
    const auto s = static_cast<long>(std::max(0.0, seconds));
    return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
}

/// The largest speed the case can reach without something being wrong: free fall over the
/// height of everything in it, the initial and wall speeds, with a wide margin. A velocity
/// above it is a diverging run, not a fast flow.
real speed_limit(const model::ParticleCloud& cloud, const model::CaseSpec& spec) {
    Eigen::AlignedBox<real, 3> box;
    real v0 = 0;
    for (index_t i = 0; i < cloud.size(); ++i) {
        box.extend(cloud.position()[i]);
        v0 = std::max(v0, cloud.velocity()[i].norm());
    }
    for (const auto& w : spec.walls) v0 = std::max(v0, w.velocity.norm());
    const real extent = box.isEmpty() ? 0 : box.diagonal().norm();
    return 10 * (std::sqrt(2 * spec.gravity.norm() * extent) + v0) + 1.0;
}

struct Worst {
    index_t node = invalid_index;
    real speed = 0;
    bool finite = true;
};

Worst worst_node(const model::ParticleCloud& cloud) {
    Worst w;
    for (index_t i = 0; i < cloud.size(); ++i) {
        if (cloud.is_fixed(i)) continue;
        const real s = cloud.velocity()[i].norm();
        const bool finite = std::isfinite(s) && std::isfinite(cloud.pressure()[i]) &&
                            cloud.position()[i].allFinite();
        if (!finite) return {i, s, false};
        if (s > w.speed || w.node == invalid_index) w = {i, s, true};
    }
    return w;
}

/// "node N (MATERIAL) at (x, y, z), |v| = S m/s": the worst node for a divergence message.
std::string describe_node(const model::ParticleCloud& cloud, const model::MaterialTable& m,
                          index_t i) {
    if (i < 0 || i >= cloud.size()) return "no moving node";
    const Vec3& x = cloud.position()[i];
    const index_t k = cloud.material()[i];
    return fmt::format("node {} ({}) at ({:.4g}, {:.4g}, {:.4g}), |v| = {:.3g} m/s", i,
                       k >= 0 && k < m.size() ? m[k].name : std::string("no material"), x.x(),
                       x.y(), x.z(), cloud.velocity()[i].norm());
}

nlohmann::ordered_json volumes_json(const std::vector<real>& v, const model::MaterialTable& m) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (index_t k = 0; k < m.size(); ++k) j[m[k].name] = v[static_cast<std::size_t>(k)];
    return j;
}

nlohmann::ordered_json json_number(real x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

/// The envelope's settings from the case: for a [gis] case the still-water level is its
/// highest reservoir level (in local z) and the rows get their node of the prepared grid.
EnvelopeOptions envelope_options(const model::CaseSpec& spec, const RunOptions& options) {
    EnvelopeOptions e;
    e.case_name = spec.info.name;
    e.spacing = spec.numerics.spacing;
    if (options.georeference) {
        e.origin = options.georeference->origin;
        e.crs_wkt = options.georeference->crs_wkt;
    }
    if (!spec.gis) return e;
    for (const model::GisReservoir& r : spec.gis->reservoirs)
        e.still_water_level =
            std::max(e.still_water_level.value_or(r.level - e.origin[2]), r.level - e.origin[2]);
    for (const model::SlidingSurface& b : spec.basal)
        if (const auto* f = std::get_if<model::HeightFieldSurface>(&b.geometry); f && f->field) {
            e.grid = f->field.get();
            break;
        }
    return e;
}

/// OUT/envelope.h5 and OUT/envelope.vtu, each written under a temporary name and renamed.
void write_envelope_files(const fsys::path& out, const Envelope& envelope) {
    io::write_atomically(out / "envelope.h5",
                         [&](const fsys::path& tmp) { io::write_envelope(tmp, envelope.data()); });
    io::write_envelope_vtu(out / "envelope.vtu", envelope.data());
}

void write_summary(const fsys::path& file, const model::CaseSpec& spec, const RunSummary& s,
                   const ProbeSet& probes, const Envelope& envelope, int threads) {
    nlohmann::ordered_json j;
    j["case"] = spec.info.name;
    j["resolution"] = spec.resolution.empty() ? nullptr : nlohmann::ordered_json(spec.resolution);
    j["version"] = version_string;
    j["status"] = s.status;
    j["end_time"] = s.end_time;
    j["steps"] = s.steps;
    j["nodes_max"] = s.nodes_max;
    j["threads"] = threads;
    j["wall_seconds"] = s.wall_seconds;
    j["us_per_node_step"] = s.us_per_node_step();
    j["timings"] = {{"tessellation", s.timings.tessellation},
                    {"assembly", s.timings.assembly},
                    {"solve", s.timings.solve},
                    {"output", s.timings.output},
                    {"other", s.timings.other}};
    j["volume_start"] = volumes_json(s.volume_start, spec.materials);
    j["volume_end"] = volumes_json(s.volume_end, spec.materials);
    nlohmann::ordered_json change = nlohmann::ordered_json::object();
    for (index_t k = 0; k < spec.materials.size(); ++k) {
        const real v0 = s.volume_start[static_cast<std::size_t>(k)];
        const real v1 = s.volume_end[static_cast<std::size_t>(k)];
        change[spec.materials[k].name] = json_number(v0 > 0 ? v1 / v0 - 1 : 0);
    }
    j["volume_change"] = change;
    // What left the domain is gone from the kept volume but was not lost by the scheme: the
    // balance adds it back.
    nlohmann::ordered_json outflow = nlohmann::ordered_json::object();
    nlohmann::ordered_json balance = nlohmann::ordered_json::object();
    for (index_t k = 0; k < spec.materials.size(); ++k) {
        const auto u = static_cast<std::size_t>(k);
        const real v0 = s.volume_start[u];
        const real out = u < s.outflow.size() ? s.outflow[u] : 0;
        outflow[spec.materials[k].name] = json_number(out);
        balance[spec.materials[k].name] =
            json_number(v0 > 0 ? (s.volume_end[u] + out) / v0 - 1 : 0);
    }
    j["outflow"] = outflow;
    j["left_domain"] = s.left_domain;
    j["volume_balance"] = balance;
    nlohmann::ordered_json pj = nlohmann::ordered_json::object();
    for (const auto& c : probes.summary())
        pj[c.column] = {{"min", json_number(c.min)},
                        {"max", json_number(c.max)},
                        {"final", json_number(c.final)}};
    j["probes"] = pj;
    if (!envelope.empty()) {
        const EnvelopeTimings& t = envelope.timings();
        j["envelope"] = {{"basal_nodes", envelope.rows()},
                         {"updates", t.updates},
                         {"us_per_update", t.updates > 0 ? 1e6 * t.seconds / t.updates : 0.0}};
    }
    j["warnings"] = s.warnings;
    if (!s.failure.empty()) j["failure"] = s.failure;
    if (s.resumed_from) j["resumed_from"] = *s.resumed_from;
    j["restarts"] = s.restarts;
    j["retries"] = s.retries;
    j["checkpoint_time"] = s.checkpoint_time ? json_number(*s.checkpoint_time) : nullptr;
    io::write_text_atomically(file, j.dump(2) + "\n");
}

} // namespace

Simulation::Simulation(model::CaseSpec spec, model::ParticleCloud cloud, model::Solids solids,
                       mesh::Mesher mesher, RunOptions options)
    : spec_(std::move(spec)), cloud_(std::move(cloud)), solids_(std::move(solids)),
      mesher_(std::move(mesher)), options_(std::move(options)) {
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
    const Stopwatch wall;
    RunSummary summary;
    const model::MaterialTable& materials = spec_.materials;
    const index_t nmat = materials.size();
    const real end = options_.end_time.value_or(spec_.time.end);
    const real h = spec_.numerics.spacing;
    const fsys::path checkpoint_file = options_.out / "checkpoint.h5";

    // A resumed run takes the cloud and the driver's state from the checkpoint; the case,
    // its solids and the mesher are the case's (the hash says they are the same).
    std::optional<Checkpoint> resumed;
    if (options_.restart) {
        resumed = read_checkpoint(checkpoint_file, spec_, options_.case_hash);
        cloud_ = std::move(resumed->cloud);
        summary.resumed_from = resumed->state.time;
        summary.restarts = resumed->state.restarts + 1;
        summary.checkpoint_time = resumed->state.time;
        summary.warnings = resumed->state.warnings;
        if (resumed->frana_version != version_string)
            summary.warnings.push_back(
                fmt::format("resumed from a checkpoint of frana {} (this is {}): the result may "
                            "differ from an unbroken run",
                            resumed->frana_version, version_string));
    }
    {
        std::error_code ec;
        fsys::create_directories(options_.out / "vtk", ec);
        if (ec)
            throw OutputFailure(fmt::format("{}: cannot create the output folder ({})",
                                            (options_.out / "vtk").string(), ec.message()));
    }

    solve::FractionalStep scheme(fractional_step_params(spec_), materials, spec_.walls,
                                 spec_.basal);
    ProbeSet probes(spec_);
    mesh::AddRemoveParams add_remove{h, spec_.numerics.r_min, spec_.numerics.r_max, {}};

    const StepTable step_table(materials);
    const std::string steps_header = step_table.header();

    real t = 0, dt = spec_.time.dt;
    index_t step = 0;
    real next_output = 0;
    const real checkpoint_every = spec_.output.checkpoint_every;
    real next_checkpoint =
        checkpoint_every > 0 ? checkpoint_every : std::numeric_limits<real>::infinity();
    real courant_h = 0;
    real v_limit = 0;
    double wall_before = 0; // wall seconds of the earlier segments of a resumed run
    std::optional<EnvelopeState> envelope_state;
    std::vector<io::PvdEntry> pvd_entries;
    if (resumed) {
        const RunState& p = resumed->state;
        t = p.time;
        step = p.step;
        dt = p.dt;
        next_output = p.next_output;
        next_checkpoint = p.next_checkpoint;
        courant_h = p.courant_h;
        v_limit = p.speed_limit;
        summary.steps = step;
        summary.end_time = t;
        summary.node_steps = p.node_steps;
        summary.nodes_max = p.nodes_max;
        summary.timings = p.timings;
        summary.volume_start = p.volume_start;
        summary.outflow = p.outflow;
        summary.left_domain = p.left_domain;
        wall_before = p.wall_seconds;
        probes.restore(resumed->probes);
        envelope_state = std::move(resumed->envelope);
        if (resumed->advected && spec_.numerics.advected_alpha > 0)
            mesher_.restore_domain(std::move(*resumed->advected));
        if (fsys::exists(options_.out / "results.pvd")) {
            pvd_entries = io::read_pvd(options_.out / "results.pvd");
            std::erase_if(pvd_entries, [t](const io::PvdEntry& e) { return e.time > t; });
        }
        resumed.reset(); // the cloud has moved out; the rest is copied
    } else {
        v_limit = speed_limit(cloud_, spec_);
        summary.outflow.assign(static_cast<std::size_t>(nmat), 0);
    }
    // The envelope's rows are the basal nodes of the cloud the run starts from (the resumed
    // one keeps their order); a checkpoint with an envelope continues its maxima.
    Envelope envelope(cloud_, materials, envelope_options(spec_, options_));
    if (envelope_state && !envelope.empty()) envelope.restore(*envelope_state);
    io::PvdSeries series(options_.out / "results.pvd", std::move(pvd_entries));
    GrowingCsv probes_csv =
        summary.resumed_from
            ? GrowingCsv::resume(options_.out / "probes.csv", probes.header(), 0, t)
            : GrowingCsv(options_.out / "probes.csv", probes.header());
    GrowingCsv steps_csv = summary.resumed_from
                               ? GrowingCsv::resume(options_.out / "steps.csv", steps_header, 1, t)
                               : GrowingCsv(options_.out / "steps.csv", steps_header);
    if (summary.resumed_from && (!probes_csv.found() || !steps_csv.found()))
        summary.warnings.push_back(fmt::format(
            "resumed at t = {:.6g} s without the earlier probes.csv or steps.csv: their rows "
            "before that time are missing",
            t));

    const auto progress_state = [&] {
        RunState p;
        p.time = t;
        p.step = step;
        p.dt = dt;
        p.next_output = next_output;
        p.next_checkpoint = next_checkpoint;
        p.courant_h = courant_h;
        p.speed_limit = v_limit;
        p.node_steps = summary.node_steps;
        p.nodes_max = summary.nodes_max;
        p.wall_seconds = wall_before + wall.seconds();
        p.restarts = summary.restarts;
        p.timings = summary.timings;
        p.volume_start = summary.volume_start;
        p.outflow = summary.outflow;
        p.left_domain = summary.left_domain;
        p.warnings = summary.warnings;
        return p;
    };
    const auto checkpoint = [&] {
        const Stopwatch c;
        const std::optional<EnvelopeState> e =
            envelope.empty() ? std::nullopt : std::optional(envelope.state());
        write_checkpoint(checkpoint_file, spec_, options_.case_hash, cloud_, progress_state(),
                         probes.state(), e ? &*e : nullptr, &mesher_.advected_domain().data());
        summary.checkpoint_time = t;
        while (next_checkpoint <= t + 1e-9 * checkpoint_every) next_checkpoint += checkpoint_every;
        summary.timings.output += c.seconds();
    };

    Stopwatch clock;
    const mesh::TetMesh* mesh = &mesher_.remesh(cloud_, solids_);
    summary.timings.tessellation += clock.seconds();

    const auto record = [&](real time) {
        Stopwatch c;
        std::vector<Vec3> forces;
        if (probes.needs_wall_forces())
            forces = wall_forces(cloud_, *mesh, materials, static_cast<index_t>(spec_.walls.size()),
                                 spec_.numerics.N);
        envelope.update(time, cloud_, *mesh);
        probes.sample(time, cloud_, *mesh, materials, forces, &envelope);
        probes_csv.write_line(probes.row());
        summary.timings.output += c.seconds();
    };
    index_t output_step = -1;
    std::optional<real> envelope_written; // time of the envelope last written
    const auto output = [&](real time, index_t at_step) {
        Stopwatch c;
        if (spec_.output.vtk) {
            const auto file = options_.out / "vtk" / fmt::format("step_{:05}.vtu", at_step);
            if (options_.georeference)
                io::write_vtu(file, cloud_, *mesh, time, *options_.georeference);
            else
                io::write_vtu(file, cloud_, *mesh, time);
            series.add(time, file);
        }
        if (!envelope.empty()) {
            write_envelope_files(options_.out, envelope);
            envelope_written = envelope.data().time;
        }
        while (next_output <= time + 1e-9 * spec_.output.every) next_output += spec_.output.every;
        output_step = at_step;
        summary.timings.output += c.seconds();
    };
    if (!summary.resumed_from) {
        summary.volume_start = mesh::kept_volume_by_material(*mesh, cloud_, nmat);
        scheme.initial_pressure(cloud_, *mesh);
        courant_h = mesh->h;
        record(0);
        output(0, 0);
    }

    // Volume relaxation: each material's continuity equation asks for the rate that restores
    // 1 / volume_relaxation of its missing volume in the step (against its volume at t = 0 less
    // what has left the domain, flying nodes counted), measured on the step's fresh mesh, so
    // that a resumed run asks for what the unbroken one did.
    const auto volume_rates = [&](const mesh::TetMesh& m, real step_dt) {
        const auto volumes = mesh::kept_volume_by_material(m, cloud_, nmat);
        std::vector<real> reference = summary.volume_start;
        for (std::size_t k = 0; k < reference.size() && k < summary.outflow.size(); ++k)
            reference[k] -= summary.outflow[k];
        const auto missing = mesh::missing_volume(cloud_, volumes, reference);
        std::vector<real> rate(missing.size(), 0.0);
        for (std::size_t k = 0; k < rate.size(); ++k)
            if (missing[k].per_node > 0)
                rate[k] =
                    missing[k].missing / (volumes[k] * spec_.numerics.volume_relaxation * step_dt);
        return rate;
    };

    bool remesh = false; // the first step uses the mesh just made
    double last_progress = -1;
    const auto progress = [&](bool final) {
        if (!options_.progress) return;
        const double elapsed = wall.seconds();
        if (!final && elapsed - last_progress < (options_.progress_terminal ? 0.5 : 30.0)) return;
        last_progress = elapsed;
        const real start = summary.resumed_from.value_or(0);
        const double eta = t > start ? elapsed * (end - t) / (t - start) : 0;
        const std::string line = fmt::format(
            "t = {:.4g} / {:.4g} s, step {}, dt {:.3g} s, {} nodes, {:.1f} us/node-step, "
            "elapsed {}, ETA {}",
            t, end, step, dt, mesh->tessellated_nodes, summary.us_per_node_step(),
            clock_string(elapsed), clock_string(eta));
        if (options_.progress_terminal)
            std::fprintf(stderr, "\r%-110s%s", line.c_str(), final ? "\n" : "");
        else
            std::fprintf(stderr, "%s\n", line.c_str());
        std::fflush(stderr);
    };

    const auto diverge = [&](index_t at_step, real at_time, const std::string& what) {
        summary.status = "diverged";
        summary.failure = fmt::format(
            "diverged at step {}, t = {:.6g} s: {}; the outputs up to t = {:.6g} s are kept{}",
            at_step, at_time, what, series.entries().empty() ? 0.0 : series.entries().back().time,
            summary.checkpoint_time
                ? fmt::format(", and {} (t = {:.6g} s)", checkpoint_file.string(),
                              *summary.checkpoint_time)
                : std::string());
    };

    try {
        while (t < end * (1 - 1e-12)) {
            // Time step: fixed, or the Courant limit on h / |v| capped by dt_max. The last
            // step is shortened to end on the end time, unless it is within rounding of a full
            // one: a run to T/2 then takes the same steps as the first half of a run to T.
            if (spec_.time.adaptive) {
                const real vmax = std::max(worst_node(cloud_).speed, 1e-12);
                dt = std::min(spec_.time.dt_max, spec_.time.courant * courant_h / vmax);
            }
            real dt_step = end - t < dt * (1 - 1e-9) ? end - t : dt;
            scheme.set_time_step(dt_step);

            clock.restart();
            if (remesh || spec_.numerics.remesh_beta <= 0 ||
                mesher_.distortion(cloud_) > spec_.numerics.remesh_beta) {
                // Particles that coincide are bad input at t = 0, but a flow that piles them
                // up (pushed out of a wall into the same corner) has diverged.
                try {
                    mesh = &mesher_.remesh(cloud_, solids_);
                } catch (const InputError& e) {
                    diverge(step + 1, t,
                            fmt::format("{}; fastest node: {}", e.what(),
                                        describe_node(cloud_, materials, worst_node(cloud_).node)));
                    break;
                }
            }
            const double t_mesh = clock.seconds();
            summary.timings.tessellation += t_mesh;
            courant_h = mesh->h;
            // Volume of the step's mesh before and after the move: the change is the
            // solver's (incompressibility), the change from one step's "moved" to the next
            // one's "remeshed" is the remeshing's and the add/remove's.
            const real volume_remeshed = mesh::kept_volume(*mesh, cloud_.position());
            if (spec_.numerics.volume_relaxation > 0)
                scheme.set_dilatation(volume_rates(*mesh, dt_step));

            // A failed linear solve (an element turned inside out by the iteration's move, a
            // preconditioner breaking down) leaves the cloud as it was: the step is taken again
            // on the same mesh at half the dt, up to time.retries times.
            solve::StepReport r;
            bool failed = false;
            for (int attempt = 0;; ++attempt) {
                try {
                    r = scheme.advance(cloud_, *mesh);
                    break;
                } catch (const RuntimeFailure& e) {
                    if (attempt < spec_.time.retries) {
                        ++summary.retries;
                        if (summary.warnings.size() < 20)
                            summary.warnings.push_back(fmt::format(
                                "step {} (t = {:.6g} s): {} at dt = {:.3g} s; taken again at "
                                "dt = {:.3g} s",
                                step + 1, t, e.what(), dt_step, 0.5 * dt_step));
                        dt_step *= 0.5;
                        scheme.set_time_step(dt_step);
                        continue;
                    }
                    diverge(step + 1, t + dt_step,
                            fmt::format("{}{}; fastest node: {}", e.what(),
                                        attempt > 0
                                            ? fmt::format(" (also at {} halvings of dt)", attempt)
                                            : std::string(),
                                        describe_node(cloud_, materials, worst_node(cloud_).node)));
                    failed = true;
                    break;
                }
            }
            if (failed) break;
            t += dt_step;
            ++step;
            summary.steps = step;
            summary.end_time = t;
            summary.timings.assembly += r.assembly_seconds;
            summary.timings.solve += r.solve_seconds;
            const index_t active = static_cast<index_t>(mesh->tessellated_nodes);
            summary.nodes_max = std::max(summary.nodes_max, active);
            summary.node_steps += active;

            const Worst w = worst_node(cloud_);
            if (!w.finite || w.speed > v_limit) {
                diverge(step, t,
                        fmt::format("{} at {}",
                                    w.finite ? fmt::format("|v| = {:.3g} m/s > {:.3g} m/s", w.speed,
                                                           v_limit)
                                             : std::string("non-finite velocity, pressure or "
                                                           "position"),
                                    describe_node(cloud_, materials, w.node)));
                break;
            }
            if (!r.picard_converged && !std::isfinite(r.picard_change)) {
                diverge(step, t,
                        fmt::format("Picard change {} after {} iterations; fastest node: {}",
                                    r.picard_change, r.picard_iterations,
                                    describe_node(cloud_, materials, w.node)));
                break;
            }
            if (!r.picard_converged && summary.warnings.size() < 20)
                summary.warnings.push_back(fmt::format(
                    "step {} (t = {:.6g} s): Picard stopped after {} iterations at change "
                    "{:.3g} (picard_tol {}); fastest node: {}",
                    step, t, r.picard_iterations, r.picard_change, spec_.numerics.picard_tol,
                    describe_node(cloud_, materials, w.node)));

            // A stop request ends the run after this step, with the outputs of a last step.
            const bool last = t >= end * (1 - 1e-12) || stop_requested();
            const double before_output = summary.timings.output;
            record(t);
            if (t >= next_output - 1e-9 * spec_.output.every || last) output(t, step);
            const double t_output = summary.timings.output - before_output;

            // Add and remove particles on this step's mesh; the next step retessellates.
            const auto volumes = mesh::kept_volume_by_material(*mesh, cloud_, nmat);
            const real volume_moved = mesh::kept_volume(*mesh, cloud_.position());
            const index_t isolated = cloud_.count(model::NodeFlag::isolated);
            if (spec_.numerics.volume_control)
                add_remove.surface_quota =
                    mesh::surface_quota(cloud_, volumes, summary.volume_start);
            mesher_.remember_domain(cloud_.position());
            const auto counts = mesh::add_remove_particles(cloud_, *mesh, solids_, add_remove);
            mesher_.follow_domain(counts.new_index, cloud_.size());
            std::vector<index_t> after_leaving;
            const index_t left =
                spec_.domain ? leave_domain(cloud_, *spec_.domain, summary.outflow, &after_leaving)
                             : 0;
            if (left > 0) mesher_.follow_domain(after_leaving, cloud_.size());
            summary.left_domain += left;
            remesh = counts.added > 0 || counts.removed > 0 || left > 0;
            // Removal compacts the cloud: the envelope finds its basal nodes again.
            if (counts.removed > 0 || left > 0) envelope.reindex(cloud_);

            StepRecord record_of_step{step,
                                      t,
                                      dt_step,
                                      r,
                                      active,
                                      isolated,
                                      counts.added,
                                      counts.removed,
                                      mesh->advected_kept,
                                      volume_remeshed,
                                      volume_moved,
                                      volumes,
                                      t_mesh,
                                      t_output};
            steps_csv.write_line(step_table.row(record_of_step));
            summary.wall_seconds = wall_before + wall.seconds();

            // The checkpoint holds the state the next step starts from.
            if (t >= next_checkpoint - 1e-9 * checkpoint_every || last) checkpoint();
            progress(false);
            if (last && t < end * (1 - 1e-12)) {
                summary.status = "stopped";
                break;
            }
        }

        if (summary.status != "diverged") {
            // The state at the end on a fresh mesh: volumes as the next step would see them.
            clock.restart();
            mesh = &mesher_.remesh(cloud_, solids_);
            summary.timings.tessellation += clock.seconds();
        }
        summary.volume_end = mesh::kept_volume_by_material(*mesh, cloud_, nmat);
        // The envelope at the end: also of a run that diverged (its steps up to the last good
        // one), unless the last output wrote it already.
        if (!envelope.empty() && envelope_written != envelope.data().time) {
            const Stopwatch c;
            write_envelope_files(options_.out, envelope);
            summary.timings.output += c.seconds();
        }
        probes_csv.close();
        steps_csv.close();
        summary.wall_seconds = wall_before + wall.seconds();
        const auto& tm = summary.timings;
        summary.timings.other = std::max(0.0, summary.wall_seconds - tm.tessellation - tm.assembly -
                                                  tm.solve - tm.output);
        progress(true);
        write_summary(options_.out / "summary.json", spec_, summary, probes, envelope,
                      options_.threads);
    } catch (const InputError& e) {
        // Everything the run reads was read before the loop: what fails now is a write.
        throw OutputFailure(
            fmt::format("{}; {}", e.what(),
                        summary.checkpoint_time
                            ? fmt::format("the last complete checkpoint {} (t = {:.6g} s) is kept",
                                          checkpoint_file.string(), *summary.checkpoint_time)
                            : std::string("no checkpoint was written yet")));
    }
    if (summary.status == "diverged") throw RuntimeFailure(summary.failure);
    return summary;
}

} // namespace frana::sim
