#pragma once
// The volume ledger of a run (docs/solver.md, "The volume ledger"): per material, where its
// volume goes step by step. A material's volume is its kept mesh volume (mesh::
// kept_volume_by_material) plus the volume its flying (isolated) particles carry plus what left
// the case's domain:
//
//   total(n) = kept(n) + flying(n) + outflow(n),   measured after the move of step n
//
// and its change over a step is split into two parts that add up to it exactly:
//
//   solver(n) = kept after the move - kept before it, on the step's mesh: the velocity's
//               divergence (incompressibility not held);
//   remesh(n) = kept before the move - kept after the last step's move, plus the change of the
//               flying and outflow volumes: what the new mesh (alpha shape, particles added and
//               removed, particles leaving or rejoining the mesh) made or lost.
//
// So total(n) = total(0) + sum of solver + sum of remesh, to rounding, whatever the run does.
#include <span>
#include <vector>

#include "core/types.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::sim {

/// One step's parts, per material id.
struct LedgerStep {
    std::vector<real> solver;
    std::vector<real> remesh;
    std::vector<real> flying;
};

class VolumeLedger {
public:
    VolumeLedger() = default;
    /// A ledger of `materials` materials whose volume at t = 0 is `kept` on the mesh and
    /// `flying` in isolated particles.
    VolumeLedger(std::span<const real> kept, std::span<const real> flying);

    /// The step that moved the kept volume from `remeshed` (before the move) to `moved`, with
    /// `flying` and the cumulative `outflow` after it; all per material id.
    LedgerStep step(std::span<const real> remeshed, std::span<const real> moved,
                    std::span<const real> flying, std::span<const real> outflow);
    /// Particles added and removed after a step, per material id (shorter: none of the rest).
    void count_nodes(std::span<const index_t> added, std::span<const index_t> removed);
    /// The last remesh of a run (on the state at the end): its part goes to the remesh sum.
    void close(std::span<const real> kept, std::span<const real> flying,
               std::span<const real> outflow);

    /// Sums over the steps so far, per material id.
    [[nodiscard]] const std::vector<real>& solver() const { return solver_; }
    [[nodiscard]] const std::vector<real>& remesh() const { return remesh_; }
    [[nodiscard]] const std::vector<real>& added() const { return added_; }
    [[nodiscard]] const std::vector<real>& removed() const { return removed_; }
    /// Total at t = 0 and after the last step (or close), per material id.
    [[nodiscard]] const std::vector<real>& start() const { return start_; }
    [[nodiscard]] const std::vector<real>& total() const { return total_; }
    [[nodiscard]] bool empty() const { return start_.empty(); }

    /// Its state as one array (for the checkpoint) and back; from_values throws
    /// std::invalid_argument if `values` is not 6 x `materials` long.
    [[nodiscard]] std::vector<real> values() const;
    static VolumeLedger from_values(std::span<const real> values, index_t materials);

private:
    std::vector<real> start_;  ///< total at t = 0
    std::vector<real> total_;  ///< total after the last step
    std::vector<real> solver_; ///< sums
    std::vector<real> remesh_;
    std::vector<real> added_; ///< particles, as reals for the checkpoint's arrays
    std::vector<real> removed_;
};

/// Per material id, the volume the flying (isolated) moving particles carry (their nodal volume
/// when they left the mesh: mesh::update_node_state keeps it).
[[nodiscard]] std::vector<real> flying_volume(const model::ParticleCloud& cloud, index_t materials);

} // namespace frana::sim
