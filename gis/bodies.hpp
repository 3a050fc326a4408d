#pragma once
// The bodies of a GIS case on the node grid: release thickness, wall footprints, reservoir
// basins, each checked against the DEM (InputError on bad input). Not a public header.
#include <cstddef>
#include <vector>

#include "gis/flood_fill.hpp"
#include "gis/pipeline.hpp"

namespace frana::gis::pipeline {

/// Thickness of release r on the grid (0 outside it), checked against the DEM: no nodata under
/// it, a rupture not above the DEM, some thickness inside the area of interest.
[[nodiscard]] std::vector<real> release_thickness(const Context& c, const NodeGrid& grid,
                                                  const std::vector<real>& terrain,
                                                  const std::vector<char>& aoi, std::size_t r);

struct WallFootprint {
    std::vector<char> cells; ///< per node: 1 = under the wall
    real crest = 0;
};

/// The footprints of the case's walls; each must cover a node.
[[nodiscard]] std::vector<WallFootprint> wall_footprints(const Context& c, const NodeGrid& grid);

/// The basin of reservoir r below its level over `ground`; an empty one is an error.
[[nodiscard]] Basin reservoir_basin(const Context& c, const NodeGrid& grid,
                                    const std::vector<real>& ground, const std::vector<char>& aoi,
                                    std::size_t r);

} // namespace frana::gis::pipeline
