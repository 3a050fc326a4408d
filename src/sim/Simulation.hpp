#pragma once
// The driver of `frana run` (docs/design.md section 3): per step remesh, solve and move, record
// (probes, output), add and remove particles; with the time-step control, the divergence
// watch and the bookkeeping that ends in OUT/summary.json (docs/design.md section 7).
//
// Files written to the output folder:
//   results.pvd, vtk/step_NNNNN.vtu   the state every output.every seconds (and at the end)
//   probes.csv                        time and one row per step (probes.csv.part while running)
//   steps.csv                         per step: dt, Picard iterations, linear iterations, nodes,
//                                     volume per material, timings (steps.csv.part while running)
//   summary.json                      written once at the end, also when the run diverged
//                                     or was stopped
//   checkpoint.h5                     the state to resume from (sim/checkpoint.hpp), every
//                                     output.checkpoint_every seconds and at the end
//   envelope.h5, envelope.vtu         the envelopes on the basal nodes (sim/Envelope.hpp,
//                                     io/envelope_h5.hpp), at every output and at the end;
//                                     only for a case with basal nodes
//
// Reliability (docs/reliability.md): every file is written under a temporary name and
// renamed; a stop request (core/stop_signal.hpp) ends the run after the current step with a
// checkpoint; a run with RunOptions::restart continues from OUT/checkpoint.h5 and, with
// remesh_beta = 0 and one thread, reproduces an unbroken run bitwise.
//
// The pieces: the run's state (sim/RunState.hpp, what a checkpoint carries), the outputs
// (sim/recorder.hpp, steps.csv's columns in sim/step_table.hpp), the divergence watch
// (sim/divergence.hpp), the volume relaxation (sim/volume_relaxation.hpp), the progress line
// (sim/progress_line.hpp) and the summary (sim/run_summary.hpp).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/Stopwatch.hpp"
#include "io/vtk_output.hpp"
#include "mesh/Mesher.hpp"
#include "mesh/add_remove.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"
#include "sim/RunState.hpp"
#include "sim/checkpoint.hpp"
#include "sim/progress_line.hpp"
#include "sim/recorder.hpp"
#include "sim/run_summary.hpp"
#include "sim/step_table.hpp"
#include "solve/FractionalStep.hpp"

namespace frana::sim {

struct RunOptions {
    std::filesystem::path out;     ///< output folder (created)
    int threads = 1;               ///< for the record; the caller sets the thread limit
    std::optional<real> end_time;  ///< overrides time.end
    bool progress = true;          ///< progress lines on stderr
    bool progress_terminal = true; ///< one self-overwriting line with ETA (a terminal)
    std::string case_hash; ///< of the case file: stored in and checked against the checkpoint
    bool restart = false;  ///< continue from out/checkpoint.h5
    /// Origin and CRS of a georeferenced ([gis]) case: written into every vtk/step_NNNNN.vtu as
    /// in OUT/initial.vtu, so that the steps can be placed back in the CRS.
    std::optional<io::Georeference> georeference;
};

/// The scheme's parameters from the case: time step, gravity, Picard, regularisation, solver.
[[nodiscard]] solve::FractionalStepParams fractional_step_params(const model::CaseSpec& spec);

class Simulation {
public:
    /// Takes the prepared state (app/initial_state): the case, its particles and solids, and
    /// the mesher. Throws InputError for settings the solver does not support.
    Simulation(model::CaseSpec spec, model::ParticleCloud cloud, model::Solids solids,
               mesh::Mesher mesher, RunOptions options);

    /// Runs to the end time and writes the outputs. A diverged run (NaN or Inf, a velocity far
    /// beyond what the case can produce, a linear solve that fails, a Picard iteration whose
    /// change is not finite) stops at that step, keeps the outputs written so far and the last
    /// checkpoint intact, writes summary.json with status "diverged" and throws RuntimeFailure
    /// naming the step, the time and the worst node with its material and position.
    /// A stop request (core/stop_signal.hpp) ends the run after the current step with its
    /// outputs and a checkpoint; the summary's status is then "stopped".
    /// With RunOptions::restart, continues from out/checkpoint.h5 (InputError if it is missing,
    /// corrupt or of another case). An output that cannot be written throws OutputFailure
    /// naming the file and the checkpoint kept. A Simulation runs once.
    RunSummary run();

    [[nodiscard]] const model::ParticleCloud& cloud() const { return cloud_; }
    [[nodiscard]] const model::CaseSpec& spec() const { return spec_; }

private:
    // The parts of run(), in order.
    void start();
    [[nodiscard]] Checkpoint resume();
    [[nodiscard]] RunState fresh_state() const;
    bool step();
    RunSummary finish();

    // The parts of a step.
    [[nodiscard]] real choose_time_step();
    bool remesh_for_step();
    std::optional<solve::StepReport> take_step(real* dt_step);
    void count_step(StepRecord& record);
    bool check_step(const solve::StepReport& report);
    double record_outputs(bool last);
    void add_and_remove(StepRecord& record);

    void record();
    void output();
    void checkpoint();
    void diverge(index_t at_step, real at_time, const std::string& what);
    void show_progress(bool final);
    [[nodiscard]] std::filesystem::path checkpoint_file() const;

    model::CaseSpec spec_;
    model::ParticleCloud cloud_;
    model::Solids solids_;
    mesh::Mesher mesher_;
    RunOptions options_;
    real end_ = 0; ///< the end time of the run
    mesh::AddRemoveParams add_remove_;
    ProgressLine progress_;

    // The run's state and what run() makes.
    RunState state_;
    Stopwatch wall_;                              ///< this segment's wall time
    std::optional<solve::FractionalStep> scheme_; ///< made by take_step()
    std::optional<Recorder> recorder_;
    const mesh::TetMesh* mesh_ = nullptr; ///< the mesh of the current step
    bool remesh_ = false; ///< the next step remeshes: particles were added, removed or left
};

} // namespace frana::sim
