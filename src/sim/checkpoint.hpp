#pragma once
// OUT/checkpoint.h5: everything `frana run --restart` needs to continue a run as if it had not
// stopped (docs/reliability.md). It is an io/state_h5 file (header + every particle array with
// its raw flags) whose /solver group holds the driver's state (sim/RunState.hpp) and /text the
// run's warnings:
//
//   /solver/run.next_output       1    time of the next VTK output, s
//   /solver/run.next_checkpoint   1    time of the next periodic checkpoint, s (inf: none)
//   /solver/run.courant_h         1    mesh size h the next adaptive time step uses, m
//   /solver/run.speed_limit       1    the divergence bound on |v| of this run, m/s
//   /solver/run.counters          4    node-steps, most active nodes, wall seconds, restarts
//   /solver/run.timings           5    tessellation, assembly, solve, output, other, s
//   /solver/run.volume_start      k    kept mesh volume per material at t = 0, m3
//   /solver/run.outflow           k+1  volume per material that left the domain, m3, and
//                                      the number of particles (absent: none left)
//   /solver/probes.state          2    samples taken, time of the last one
//   /solver/probes.row / .min / .max   one value per probes.csv column
//   /solver/envelope.state        3    1 once the first update was done, time of the last
//                                      update, still-water level (sim/Envelope.hpp)
//   /solver/envelope.NAME         n x c  the envelope arrays of the n basal nodes in cloud
//                                      order: initial_water_elevation, max_surface_elevation,
//                                      max_speed, wetted (c = 1), max_flow_height,
//                                      flow_height, arrival_time (c = k materials)
//   /solver/mesh.advected_positions  m x 3  the last step's domain carried to the next remesh
//   /solver/mesh.advected_tets       k x 4  (numerics.advected_alpha > 0; mesh/advected_domain):
//   /solver/mesh.advected_index      n      its nodes' positions, its tets on them, and for each
//                                      node of the cloud its row there (-1: a node added since)
//   /text/warnings                     the warnings so far (summary.json)
//
// The header's time, step and dt are the run's (RunState::time, step, dt); case_hash ties the
// file to its case file. The fields of RunState that belong to one segment of the run (retries,
// resumed_from, checkpoint_time, status, failure) are not stored.
// The envelope arrays are there only when the case has basal nodes. Later state (material
// state) goes in as more /solver arrays or groups: readers ignore what they do not know, and a
// checkpoint without them (the envelope included) starts them afresh.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mesh/advected_domain.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"
#include "sim/Envelope.hpp"
#include "sim/Probes.hpp"
#include "sim/RunState.hpp"

namespace frana::sim {

struct Checkpoint {
    model::ParticleCloud cloud;
    /// The run's state as the checkpoint left it: wall_earlier is its wall_seconds, and the
    /// fields it does not store are as a fresh RunState has them.
    RunState state;
    ProbeState probes;
    std::optional<EnvelopeState> envelope; ///< absent in a checkpoint without basal nodes
    std::optional<mesh::AdvectedDomainData> advected; ///< absent unless advected_alpha > 0
    std::string frana_version;                        ///< that wrote it
};

/// Writes the checkpoint atomically (the previous file stays until the new one is complete).
/// `envelope` (may be null) has one row per basal node of `cloud`; std::invalid_argument if
/// not. Throws InputError "FILE: cannot write ..." if it cannot be written.
void write_checkpoint(const std::filesystem::path& file, const model::CaseSpec& spec,
                      const std::string& case_hash, const model::ParticleCloud& cloud,
                      const RunState& state, const ProbeState& probes,
                      const EnvelopeState* envelope = nullptr,
                      const mesh::AdvectedDomainData* advected = nullptr);

/// Reads a checkpoint of `spec`'s case. Throws InputError, one line naming the file, if it is
/// missing, not a checkpoint, corrupt or truncated, written for another case file (its case
/// hash is not `case_hash`) or for other materials or probes, or whose envelope arrays do not
/// have one row per basal node.
[[nodiscard]] Checkpoint read_checkpoint(const std::filesystem::path& file,
                                         const model::CaseSpec& spec, const std::string& case_hash);

} // namespace frana::sim
