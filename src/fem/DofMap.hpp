#pragma once
// Equation numbering of a step: one scalar unknown per active node (a node used by a kept
// tet), numbered in cloud order so that spatial locality of the cloud carries over.
#include <span>
#include <vector>

#include "core/types.hpp"
#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::fem {

class DofMap {
public:
    DofMap() = default;
    /// Numbers the nodes of the kept tets of `mesh` (the `active` nodes).
    DofMap(const mesh::TetMesh& mesh, index_t node_count) { assign(mesh, node_count); }
    /// The same, reusing this map's memory.
    void assign(const mesh::TetMesh& mesh, index_t node_count);

    /// Number of unknowns per scalar field.
    [[nodiscard]] index_t size() const { return static_cast<index_t>(node_.size()); }
    /// Equation of a node, or invalid_index if the node is not in the domain.
    [[nodiscard]] index_t equation(index_t node) const { return equation_[node]; }
    /// Node of an equation.
    [[nodiscard]] index_t node(index_t eq) const { return node_[eq]; }
    [[nodiscard]] std::span<const index_t> nodes() const { return node_; }

private:
    std::vector<index_t> equation_;
    std::vector<index_t> node_;
};

} // namespace frana::fem
