#pragma once
// The move after a step (docs/design.md section 3): the Lagrangian particles go to x + dt v with
// the velocity the step solved (active nodes) or in free flight under gravity (isolated nodes,
// in no kept tet), and any that ended inside a solid is put back in front of it. Eulerian nodes
// (basal, free-slip wall) never move; one that the flow has left keeps no velocity.
#include <vector>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"

namespace frana::sim {

struct MoveReport {
    index_t pushed_out_of_walls = 0;    ///< particles put back onto a wall
    index_t pushed_out_of_surfaces = 0; ///< particles put back above a sliding surface
};

/// Moves the cloud by dt after a step on `mesh` (whose NodeFlag::active nodes the step solved).
/// Back in front of a wall a tenth of a spacing off its nodes; above the terrain half a
/// spacing: a particle put back 0.1 h above the basal nodes makes only slivers with them
/// (circumradius 1.7 h for a lattice triangle of side h, above alpha h), so it would stay
/// isolated and slide on without friction; at h/2 (0.58 h) the alpha shape takes it back into
/// the flow.
MoveReport move_particles(model::ParticleCloud& cloud, const mesh::TetMesh& mesh,
                          const model::Solids& solids, real dt, const Vec3& gravity);

} // namespace frana::sim
