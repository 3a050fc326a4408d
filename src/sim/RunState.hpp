#pragma once
// The state of a run of `frana run` besides the particles, the probes and the envelope: where
// the run is, the time-step control, the counters and volumes that end in OUT/summary.json.
// OUT/checkpoint.h5 writes and reads it as it is (sim/checkpoint.hpp says which fields it
// carries); the summary is made from it at the end (sim/run_summary.hpp).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"
#include "sim/volume_ledger.hpp"

namespace frana::sim {

struct RunTimings {
    double tessellation = 0; ///< remeshing: Delaunay, alpha shape, boundary
    double assembly = 0;
    double solve = 0;
    double output = 0; ///< VTK, probes, CSV
    double other = 0;  ///< the rest of the wall time (add/remove, bookkeeping)
};

struct RunState {
    /// At most this many warnings of the steps are kept (summary.json).
    static constexpr std::size_t max_step_warnings = 20;

    // Where the run is, and what the next step starts from (in the checkpoint).
    real time = 0;
    index_t step = 0;
    real dt = 0;              ///< the controller's time step (before clipping to the end time)
    real next_output = 0;     ///< time of the next VTK output, s
    real next_checkpoint = 0; ///< time of the next periodic checkpoint, s (inf: none)
    real courant_h = 0;       ///< mesh size h the next adaptive time step uses, m
    real speed_limit = 0;     ///< the divergence bound on |v| of this run, m/s

    // Counters and volumes (in the checkpoint).
    double node_steps = 0; ///< sum over steps of the active nodes
    index_t nodes_max = 0; ///< most active nodes in a step
    /// Wall seconds of all the run's segments up to now (the checkpoint stores it) ...
    double wall_seconds = 0;
    /// ... of which those of the segments before this one (a checkpoint read sets it).
    double wall_earlier = 0;
    index_t restarts = 0; ///< times the run was resumed
    RunTimings timings;
    std::vector<real> volume_start; ///< kept mesh volume per material at t = 0, m3
    /// Nodal volume per material of the particles that left the case's domain, m3, and their
    /// number (CaseSpec::domain; zero without one).
    std::vector<real> outflow;
    index_t left_domain = 0;
    /// Where each material's volume went, step by step (sim/volume_ledger.hpp).
    VolumeLedger ledger;
    std::vector<std::string> warnings;

    // Of this segment only (not in the checkpoint).
    index_t retries = 0; ///< steps taken again at half the dt (since this process started)
    std::optional<real> resumed_from;    ///< time of the checkpoint this run continued from
    std::optional<real> checkpoint_time; ///< time of the last checkpoint written or kept
    std::string status = "completed";    ///< "completed", "stopped" or "diverged"
    std::string failure;                 ///< what went wrong when status is "diverged"

    /// Keeps a warning of a step, up to max_step_warnings of them.
    void warn(std::string warning) {
        if (warnings.size() < max_step_warnings) warnings.push_back(std::move(warning));
    }
    [[nodiscard]] double us_per_node_step() const {
        return node_steps > 0 ? 1e6 * wall_seconds / node_steps : 0;
    }
};

} // namespace frana::sim
