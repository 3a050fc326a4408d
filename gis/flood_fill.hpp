#pragma once
// The basin of a reservoir: the nodes below the water level connected to a seed. Connectivity
// is 4-neighbour (water passes between nodes that share a grid edge, not across a diagonal), so
// two basins that touch only at a corner node pair stay apart; a diagonal saddle one node wide
// does not leak.
#include <span>
#include <vector>

#include "gis/NodeGrid.hpp"

namespace frana::gis {

struct Basin {
    std::vector<char> wet;     ///< per node: 1 = filled
    std::size_t nodes = 0;     ///< number of wet nodes
    bool reaches_edge = false; ///< a wet node lies on the grid's edge or next to a NaN node
};

/// Flood fill from `seeds` (node indices) over nodes with ground < level (NaN ground is dry and
/// blocks). Seeds that are not below the level are skipped.
[[nodiscard]] Basin flood_below(const NodeGrid& grid, std::span<const real> ground, real level,
                                std::span<const std::size_t> seeds);

} // namespace frana::gis
