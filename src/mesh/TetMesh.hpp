#pragma once
// The finite-element domain of one step: the Delaunay tetrahedra of the tessellated nodes, the
// verdict of the alpha shape on each, and what follows from the kept ones (boundary faces).
#include <array>
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace frana::mesh {

/// Why a Delaunay tet was kept or dropped (alpha_shape.hpp).
enum class TetStatus : std::uint8_t {
    kept,
    too_large,  ///< circumradius > alpha h
    fixed_only, ///< all four nodes are wall and/or basal nodes
    in_solid,   ///< centroid inside a wall or below a sliding surface
    sliver,     ///< volume < sliver_fraction * mean volume
    /// a contact-line wedge: wall/basal nodes and moving nodes, all of them on the free
    /// surface (boundary.hpp, drop_contact_wedges)
    contact_wedge,
    /// new, all its nodes moving free-surface or isolated ones, their velocities pulling it
    /// apart (AlphaShapeParams::drop_splash)
    splash,
};

struct TetMesh {
    /// All finite Delaunay tets, as particle indices, positively oriented.
    std::vector<Tet> tets;
    /// neighbours[e][i]: the tet across the face opposite vertex i, invalid_index on the hull.
    std::vector<std::array<index_t, 4>> neighbours;
    std::vector<TetStatus> status;
    /// Indices into `tets` of the kept ones: the elements of the FE domain.
    std::vector<index_t> kept;
    /// Faces of kept tets exposed to the outside, oriented with outward normals.
    std::vector<Tri> boundary_faces;
    /// For each boundary face: 1 if it faces air (the free surface), 0 if it faces a solid
    /// (a wall or the sliding surface: a dropped fixed-only or in-solid tet).
    std::vector<char> free_surface_face;
    /// For each boundary face: the position in `kept` of the tet it is a face of.
    std::vector<index_t> boundary_face_element;
    /// Length scale of the alpha shape: the mean over tessellated nodes of the shortest edge.
    real h = 0;
    /// Tets kept although too large for the alpha test, because they lie in the last step's
    /// advected domain (AlphaShapeParams::advected_alpha).
    index_t advected_kept = 0;
    /// Tets kept although too large for the alpha test, because the last step's mesh had all
    /// their edges (AlphaShapeParams::memory_alpha).
    index_t remembered_kept = 0;
    /// Tets dropped as a splash bridging air (AlphaShapeParams::drop_splash).
    index_t splash_dropped = 0;
    /// Number of nodes that were tessellated.
    index_t tessellated_nodes = 0;

    [[nodiscard]] index_t kept_count() const { return static_cast<index_t>(kept.size()); }
    [[nodiscard]] const Tet& kept_tet(index_t k) const { return tets[kept[k]]; }
};

} // namespace frana::mesh
