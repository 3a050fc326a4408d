#pragma once
// What `frana run` returns and writes to OUT/summary.json at the end (docs/design.md section 7):
// made from the run's state (sim/RunState.hpp) and its volumes on the last mesh.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "model/CaseSpec.hpp"
#include "sim/Envelope.hpp"
#include "sim/Probes.hpp"
#include "sim/RunState.hpp"

namespace frana::sim {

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
    std::vector<real> flying_end; ///< volume the flying particles carry at the end, per material
    /// Nodal volume per material of the particles that left the case's domain, m3, and their
    /// number (CaseSpec::domain; zero without one).
    std::vector<real> outflow;
    index_t left_domain = 0;
    VolumeLedger ledger; ///< closed on the last mesh
    std::vector<std::string> warnings;
    std::string failure;              ///< what went wrong when status is "diverged"
    std::optional<real> resumed_from; ///< time of the checkpoint this run continued from
    index_t restarts = 0;             ///< times the run was resumed
    index_t retries = 0; ///< steps taken again at half the dt (since this process started)
    std::optional<real> checkpoint_time; ///< time of the last checkpoint written or kept
    /// Peak resident memory of this process, bytes (a resumed run: of the process that resumed).
    double peak_resident_bytes = 0;

    /// The summary of a run in `state` whose kept volume per material on its last mesh is
    /// `volume_end`, with `flying_end` in its isolated particles.
    [[nodiscard]] static RunSummary of(const RunState& state, std::vector<real> volume_end,
                                       std::vector<real> flying_end);

    [[nodiscard]] double us_per_node_step() const {
        return node_steps > 0 ? 1e6 * wall_seconds / node_steps : 0;
    }
};

/// OUT/summary.json (written atomically): the case, the summary, the probes' min, max and
/// final values and the envelope's counts.
void write_summary(const std::filesystem::path& file, const model::CaseSpec& spec,
                   const RunSummary& s, const ProbeSet& probes, const Envelope& envelope,
                   int threads);

} // namespace frana::sim
