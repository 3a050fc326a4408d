#pragma once
// Nodes of a GIS case in local coordinates: basal nodes on the sliding surface, wall nodes,
// particle columns of the bodies. Not a public header.
#include <cstdint>
#include <vector>

#include "gis/bodies.hpp"
#include "gis/prepare.hpp"
#include "gis/vector.hpp"

namespace frana::gis::pipeline {

/// Fills node column (i, j) with particles of `material`: round(depth / h) of them, the top one
/// on `top_surface` at its jittered x, y (or at `top_level` if `flat_top`), the others h apart
/// below it. Returns the particles added.
index_t fill_column(model::ParticleCloud& cloud, const NodeGrid& grid,
                    const model::HeightField& top_surface, real top_level, bool flat_top, index_t i,
                    index_t j, real depth, index_t material, std::uint64_t body);

/// One basal node per grid node with a sliding-surface elevation, with its area-weighted normal.
void add_basal_nodes(PreparedCase& p);

/// Wall nodes: a layer at the crest over each footprint, columns down to the terrain along its
/// rim, with normals pointing out of the wall.
void add_wall_nodes(PreparedCase& p, const std::vector<WallFootprint>& walls);

/// Paths in the working CRS to local coordinates.
[[nodiscard]] io::LocalPaths to_local(const Paths& paths, const NodeGrid& grid);

} // namespace frana::gis::pipeline
