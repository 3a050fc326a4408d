#pragma once
// Volume relaxation (numerics.volume_relaxation, docs/solver.md): each material's
// continuity equation asks for the rate that restores 1 / volume_relaxation of its missing
// volume in the step, against its volume at t = 0 less what has left the domain, flying nodes
// counted, measured on the step's fresh mesh, so that a resumed run asks for what the unbroken
// one did.
#include <vector>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::sim {

/// Per material id, the volume rate (1/s) for solve::StepInputs::dilatation over a step
/// of `dt` on `mesh`: missing / (volume * relaxation * dt) for a material with active nodes,
/// zero for one without. `volume_start` and `outflow` are RunState's, per material.
[[nodiscard]] std::vector<real>
volume_relaxation_rates(const mesh::TetMesh& mesh, const model::ParticleCloud& cloud,
                        index_t materials, const std::vector<real>& volume_start,
                        const std::vector<real>& outflow, real relaxation, real dt);

} // namespace frana::sim
