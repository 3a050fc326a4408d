#pragma once
// The driver of `frana run` (DESIGN.md section 3): per step remesh, solve and move, record
// (probes, output), add and remove particles; with the time-step control, the divergence
// watch and the bookkeeping that ends in OUT/summary.json (DESIGN.md section 7).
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
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/vtk_output.hpp"
#include "mesh/Mesher.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"
#include "sim/RunState.hpp"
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

struct RunSummary {
    std::string status = "completed"; ///< "completed", "stopped" or "diverged"
    real end_time = 0;                ///< time reached
    index_t steps = 0;
    index_t nodes_max = 0; ///< most active nodes in a step
    double node_steps = 0; ///< sum over steps of the active nodes
    double wall_seconds = 0;
    RunTimings timings;
    std::vector<real> volume_start; ///< kept mesh volume per material, m3
    std::vector<real> volume_end;
    /// Nodal volume per material of the particles that left the case's domain, m3, and their
    /// number (CaseSpec::domain; zero without one).
    std::vector<real> outflow;
    index_t left_domain = 0;
    std::vector<std::string> warnings;
    std::string failure;              ///< what went wrong when status is "diverged"
    std::optional<real> resumed_from; ///< time of the checkpoint this run continued from
    index_t restarts = 0;             ///< times the run was resumed
    index_t retries = 0; ///< steps taken again at half the dt (since this process started)
    std::optional<real> checkpoint_time; ///< time of the last checkpoint written or kept

    [[nodiscard]] double us_per_node_step() const {
        return node_steps > 0 ? 1e6 * wall_seconds / node_steps : 0;
    }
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
    /// naming the file and the checkpoint kept.
    RunSummary run();

    [[nodiscard]] const model::ParticleCloud& cloud() const { return cloud_; }
    [[nodiscard]] const model::CaseSpec& spec() const { return spec_; }

private:
    model::CaseSpec spec_;
    model::ParticleCloud cloud_;
    model::Solids solids_;
    mesh::Mesher mesher_;
    RunOptions options_;
};

} // namespace frana::sim
