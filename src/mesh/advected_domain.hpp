#pragma once
// The last step's domain carried to the next tessellation: its kept tets on the nodes' moved
// positions. The alpha test alone forgets where the fluid was: a tet of the new Delaunay
// tessellation whose circumradius has grown past alpha h is dropped even if it lies inside the
// body the flow has just moved there, and a sheet that stretches loses its volume that way at
// every remesh. With the advected domain as a predicate (Leyssens, Lambrechts and Remacle,
// "Three-dimensional mesh adaptation in PFEM", 2025) such a tet is kept, up to a looser bound on
// its circumradius, so that a body can still tear.
#include <span>
#include <vector>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/flags.hpp"

namespace frana::mesh {

/// What an advected domain holds: enough to rebuild it (a checkpoint carries it).
struct AdvectedDomainData {
    std::vector<Vec3> x;              ///< captured positions, by captured index
    std::vector<Tet> tets;            ///< captured kept tets, captured indices
    std::vector<index_t> captured_of; ///< current node index -> captured index (or invalid)
};

class AdvectedDomain {
public:
    /// Takes the kept tets of `mesh` on the positions `x` (the nodes after the step's move).
    void capture(const TetMesh& mesh, std::span<const Vec3> x);

    /// Follows the cloud through add/remove: `new_index` maps each captured node to its index
    /// after the removal (invalid_index if removed; empty when nothing was removed), and the
    /// cloud now has `size` nodes (those beyond the survivors are new and were not captured).
    void renumber(std::span<const index_t> new_index, index_t size);

    void clear();
    [[nodiscard]] bool empty() const { return d_.tets.empty(); }

    [[nodiscard]] const AdvectedDomainData& data() const { return d_; }
    /// Rebuilds the domain from data() of another (a checkpoint's). std::invalid_argument if
    /// an index is out of range.
    void restore(AdvectedDomainData data);

    /// True if the point p lies in one of the captured tets around a vertex of `t` (current
    /// node indices). The tets around the vertices are where a point of a tet with edges of a
    /// few h can be; a point beyond them counts as outside.
    [[nodiscard]] bool contains(const Tet& t, const Vec3& p) const;

    /// True if nodes a and b (current indices) were joined by an edge of a captured tet.
    [[nodiscard]] bool has_edge(index_t a, index_t b) const;
    /// True if all six edges of `t` (current node indices) were edges of captured tets: the
    /// tet joins only nodes the last mesh already joined.
    [[nodiscard]] bool has_all_edges(const Tet& t) const;

    /// Finds, with the nodes' flags (current indices), the moving nodes that touched a fixed
    /// (wall or basal) node in the captured tets, for has_all_contacts. Call after the last
    /// renumber and before has_all_contacts.
    void find_contacts(std::span<const model::Flags> flags);
    /// has_all_edges with the fixed nodes taken as one body: the flow slides past Eulerian
    /// wall and basal nodes, so the partner of a moving node on them changes every step while
    /// the contact does not. An edge between two fixed nodes counts as known, and one between
    /// a moving and a fixed node if the moving node touched a fixed node in the captured tets
    /// (find_contacts).
    [[nodiscard]] bool has_all_contacts(const Tet& t, std::span<const model::Flags> flags) const;

private:
    void build_stars();

    AdvectedDomainData d_;
    std::vector<index_t> star_offset_; ///< CSR: tets around each captured node
    std::vector<index_t> star_;        ///< indices into d_.tets
    std::vector<char> touched_fixed_;  ///< by current index (find_contacts)
};

} // namespace frana::mesh
