#pragma once
// Adding and removing particles (seed 4.6.4) to keep the node density near the target spacing
// as the flow compresses and stretches the cloud. Both act on the tessellation of the step.
#include <span>
#include <vector>

#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"
#include "model/Wall.hpp"

namespace frana::mesh {

struct AddRemoveParams {
    real spacing = 0; ///< target node spacing h (the case's), m
    real r_min = 0.4; ///< remove a moving node closer than r_min h to another node
    real r_max = 2.0; ///< add a node in a kept tet with an edge longer than r_max h
    /// A free-surface node goes only when closer than r_min_surface h (<= r_min): the outline
    /// of the body is what the alpha shape keeps, and a surface node removed takes its tets.
    real r_min_surface = 0.4;
    /// Re-add, per material, as many nodes as were removed, in its stretched tets on the free
    /// surface (those the refinement of the interior leaves alone), and remove no node of a
    /// sheet two layers thick or less: the node count of a thinning sheet then does not fall.
    bool node_budget = false;
    /// Per material id: how many nodes may be added in tets with a free-surface node (empty:
    /// none), on top of the node budget. The volume control of the simulation sets it from each
    /// material's volume deficit.
    std::vector<index_t> surface_quota;
};

struct AddRemoveCounts {
    index_t removed = 0;
    index_t added = 0;
    /// The same per material id (as long as the largest material id among the moving nodes).
    std::vector<index_t> removed_by_material;
    std::vector<index_t> added_by_material;
    /// Old index -> new index of each node (invalid_index if removed); empty if none was.
    std::vector<index_t> new_index;
};

/// Marks moving nodes to remove: for every Delaunay edge shorter than r_min h, one moving end.
/// A moving node next to a fixed (wall/basal) node goes; of two moving nodes, the one not on
/// the free surface goes (the outline is kept), else the one with the higher index. A node on
/// the free surface goes only if the edge is also shorter than r_min_surface h; with the node
/// budget, never if no kept tet around it has an interior moving node (a sheet two layers thick
/// or less: every node of it is on its surface, and each one removed thins it).
[[nodiscard]] std::vector<char> nodes_too_close(const model::ParticleCloud& cloud,
                                                const TetMesh& mesh, const AddRemoveParams& p);

/// New particles: one at the centroid of each kept tet with a moving node, no free-surface
/// node and an edge longer than r_max h, unless the centroid is inside a solid or within h of
/// a node already added (longest tets first; of the tets around one longest edge, the largest).
/// Velocity and pressure are the P1 interpolation at the centroid; the material is the most common
/// among the tet's moving nodes (lowest id on a tie). Tets with a free-surface node qualify too, up
/// to `surface_quota` of their material.
[[nodiscard]] std::vector<model::NodeInit> nodes_to_add(const model::ParticleCloud& cloud,
                                                        const TetMesh& mesh,
                                                        const model::Solids& solids,
                                                        const AddRemoveParams& p);

/// A material's kept mesh volume measured against a reference (its volume at t = 0).
struct MissingVolume {
    real missing = 0;  ///< reference - volume - the flying nodes' share; < 0: a gain, m3
    real per_node = 0; ///< the mesh volume per active node, m3 (0: no active node)
};

/// Per material id, the volume missing from `volumes` (the kept mesh volume by material) for
/// it to match `reference`, with each flying (isolated) node counted at the material's mean
/// volume per active node: a particle in flight carries its volume out of the mesh and back.
[[nodiscard]] std::vector<MissingVolume> missing_volume(const model::ParticleCloud& cloud,
                                                        std::span<const real> volumes,
                                                        std::span<const real> reference);

/// The volume control (docs/solver.md, "Volume control"): per material id, how many
/// nodes the refinement may add in tets on the free surface for the material's mesh volume
/// `volumes` (its flying nodes counted at its mean volume per active node) to return to
/// `reference`: the whole number of nodes' volumes missing, zero where none is.
[[nodiscard]] std::vector<index_t> surface_quota(const model::ParticleCloud& cloud,
                                                 std::span<const real> volumes,
                                                 std::span<const real> reference);

/// Applies both to the cloud; with the node budget, each material's free-surface quota is raised
/// by the nodes of it removed. The mesh no longer matches the cloud afterwards: re-tessellate.
AddRemoveCounts add_remove_particles(model::ParticleCloud& cloud, const TetMesh& mesh,
                                     const model::Solids& solids, const AddRemoveParams& p);

} // namespace frana::mesh
