#pragma once
// The force of the flow on each rigid wall, for the force probes (docs/design.md sections 5 and 7):
// the material's traction integrated over the wall faces that the step's mesh wets.
#include <vector>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/Material.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::sim {

/// Force (N) that the material exerts on each wall, indexed by 0-based wall id (wall_count
/// entries; wall nodes whose id is not below wall_count are ignored):
///   F_w = sum over the wetted faces f of wall w of  A_f (p_f n_f - sigma_D n_f),
/// - wetted face: a boundary face of the domain (mesh.boundary_faces, so a face between two
///   kept tets, inside the domain, never is one) whose three nodes are wall nodes of wall w
///   (NodeFlag::wall, cloud.boundary() == w);
/// - n_f: its unit normal pointing out of the tet (out of the material, into the wall);
/// - p_f: the mean of its three nodal pressures (exact for a pressure linear on the face);
/// - sigma_D = 2 mu_e d of the tet, d = fem::strain_rate of the tet at the cloud's positions
///   and velocities (wall nodes carry their wall's velocity), mu_e = the mean over the tet's
///   moving nodes of model::effective_viscosity(material, regularisation_N, d:d, mean p of the
///   tet), as the solver evaluates it (docs/design.md section 4).
/// Geometry from the cloud's current positions: right after a step, the step's mesh with its
/// moving nodes moved, the geometry the fractional step solves on (wall nodes never move, so
/// the wetted faces themselves are those of the remesh).
[[nodiscard]] std::vector<Vec3> wall_forces(const model::ParticleCloud& cloud,
                                            const mesh::TetMesh& mesh,
                                            const model::MaterialTable& materials,
                                            index_t wall_count, real regularisation_N);

} // namespace frana::sim
