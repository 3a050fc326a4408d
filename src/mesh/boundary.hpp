#pragma once
// What follows from the kept tets: the boundary of the domain and the state of every node.
#include <span>
#include <vector>

#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::mesh {

/// Finds the faces of kept tets that face the outside and sets mesh.boundary_faces and
/// mesh.free_surface_face. Across a boundary face lies either air (the hull, or a tet dropped
/// as too large) or a solid (a tet dropped as fixed-only or as inside a solid). A dropped
/// sliver is a flat gap, not outside: it takes the side of what it touches, air before solid
/// (through chains of slivers too), and is inside if it touches neither. Free-surface faces
/// are the faces against air that have a moving node: a gap between the fluid and a wall must
/// not set p = 0 on the fluid, and a face of wall nodes only is the wall, whatever lies beyond.
void find_boundary_faces(TetMesh& mesh, std::span<const model::Flags> flags);

/// Sets the mesh-state flags and the nodal volumes of every node from the kept tets:
/// `active` = in a kept tet; `isolated` = moving node in no kept tet; `free_surface` = node on
/// a face against air, moving or fixed (a wall node at a contact line, or above the water in a
/// contact-line wedge, is in the air: p = 0 there too). Nodal volume = a quarter of the volume of
/// each kept tet around it; an isolated node keeps the nodal volume it had (the volume it carries
/// in flight, counted as its material's by the volume ledger).
void update_node_state(const TetMesh& mesh, model::ParticleCloud& cloud);

/// Drops the contact-line wedges. Where the fluid meets a wall, the alpha shape bridges the gap
/// between the surface nodes and the dry wall nodes above the fluid with tets that lie in the
/// air: no pressure holds their mass up (their moving nodes have p = 0) and they add volume. A
/// wedge is a kept tet whose moving nodes are all on the free surface and which has a wall or
/// basal node more than `air_gap` on the air side of one of them, along the outward normal of
/// the free surface there. Tets of a thin film on the floor stay (the floor is on the fluid
/// side of the film), and so do the tets at the contact line itself. Dropped tets face the
/// air: call find_boundary_faces and update_node_state afterwards. Returns the number dropped.
index_t drop_contact_wedges(TetMesh& mesh, std::span<const Vec3> x,
                            std::span<const model::Flags> flags, real air_gap);

/// Volume of the kept tets, split by the material of their moving nodes (a tet of mixed
/// materials shares its volume equally among its moving nodes). Indexed by material id.
[[nodiscard]] std::vector<real>
kept_volume_by_material(const TetMesh& mesh, const model::ParticleCloud& cloud, index_t materials);

/// Total volume of the kept tets.
[[nodiscard]] real kept_volume(const TetMesh& mesh, std::span<const Vec3> x);

} // namespace frana::mesh
