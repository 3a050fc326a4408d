#pragma once
// The envelope of a run (io/envelope_h5.hpp) as rasters on the node grid: the maps that
// `frana post` writes as GeoTIFF, and the fields the run-up line is traced on.
#include <string>
#include <vector>

#include "io/envelope_h5.hpp"
#include "postprocess/geometry.hpp"

namespace frana::post {

/// Which basal node sits at each node of a grid (-1: none).
struct NodeRaster {
    Grid grid;
    std::vector<index_t> node;
    /// True for a [gis] case (the envelope's own node grid); false when the basal nodes were
    /// rasterised (nearest node in plan within h) for a case without a grid.
    bool case_grid = false;
};

/// The node grid of a [gis] envelope, or for other cases a grid of spacing h over the basal
/// nodes' plan extent (nodes at multiples of h), each grid node taking the nearest basal node
/// in plan within h (the lowest index among equally near ones).
[[nodiscard]] NodeRaster node_raster(const io::EnvelopeData& env);

/// A per-node quantity on the raster: values[node] at each grid node with a node, else NaN.
[[nodiscard]] Raster gather(const NodeRaster& nr, const std::vector<double>& values);
/// Column m of an n x k per-node array.
[[nodiscard]] std::vector<double> column(const std::vector<double>& table, index_t k, index_t m);

/// One map of the envelope.
struct Field {
    std::string name;     ///< file stem, e.g. "max_flow_height_rock"
    std::string title;    ///< e.g. "max flow height, rock"
    std::string unit;     ///< e.g. "m"
    std::string material; ///< the material of a per-material map, else empty
    Raster raster;        ///< elevations in local z (the writer adds origin z)
    bool elevation = false;
};

/// Elevation of the sliding surface at the basal nodes (the terrain the flows ran on).
[[nodiscard]] Raster surface_elevation(const io::EnvelopeData& env, const NodeRaster& nr);

/// Final deposit thickness: the sum of the flow heights of the materials that are not water.
[[nodiscard]] Raster deposit_thickness(const io::EnvelopeData& env, const NodeRaster& nr);

/// Max wave height above still water: max_surface_elevation - still_water_level where wetted
/// (NaN elsewhere, or everywhere when the case has no water).
[[nodiscard]] Raster max_wave_height(const io::EnvelopeData& env, const NodeRaster& nr);

/// Every map, in this order: max flow height per material, max water-surface elevation, max
/// wave height, max speed, arrival time per material, deposit thickness.
[[nodiscard]] std::vector<Field> envelope_fields(const io::EnvelopeData& env, const NodeRaster& nr);

/// The signed water depth whose zero contour is the edge of the wetted area: at a wetted node
/// the highest water surface minus the ground (>= 0); at a dry node within 2 h of wetted ones,
/// the water surface extended over it (the least-squares plane through the surface over the
/// wetted nodes within 2 h, their mean where they do not span a plane) minus its ground, capped
/// below zero so that the contour always runs between a wetted and a dry node; -h at other dry
/// nodes; NaN without a node. `surface[b]`: the water surface over node b (NaN: dry),
/// `ground`: the node elevations.
[[nodiscard]] Raster wet_depth(const NodeRaster& nr, const std::vector<double>& surface,
                               const Raster& ground);

/// The run-up line: the edge of the area the water ever wetted, minus its parts within h of the
/// initial shoreline (where the water stood before the wave), z = the ground elevation there.
/// Also returns the initial shoreline.
struct RunupLines {
    Lines runup;
    Lines shoreline;
};
[[nodiscard]] RunupLines runup_lines(const io::EnvelopeData& env, const NodeRaster& nr,
                                     const Raster& ground);

} // namespace frana::post
