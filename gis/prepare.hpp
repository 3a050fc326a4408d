#pragma once
// The GIS pipeline (docs/design.md section 6): from the [gis] section of a case to georeferenced
// node sets. The DEM and the body rasters are resampled to the node grid, releases and reservoirs
// are filled with particles, walls become wall nodes and the sliding surface becomes basal nodes;
// every position is local, relative to the origin (node (0, 0) of the grid at elevation 0).
#include <array>
#include <string>
#include <vector>

#include "gis/NodeGrid.hpp"
#include "io/gis_h5.hpp"
#include "model/CaseSpec.hpp"
#include "model/ParticleCloud.hpp"

namespace frana::gis {

/// Rupture surfaces may lie above the DEM by this much before it is an error: resampling two
/// rasters that coincide outside the body (the usual way to make a rupture raster) leaves
/// round-off-sized differences, while a real mistake is metres.
inline constexpr real rupture_above_tolerance = 0.01; // m

/// Amplitude of the deterministic jitter of the particles, in units of h (as [[block]]s): a
/// regular lattice has degenerate (cospherical) Delaunay cells.
inline constexpr real particle_jitter = 0.1;

struct PhaseTime {
    std::string name;
    double seconds = 0;
};

struct PreparedCase {
    std::string crs_wkt;
    std::string crs_name;
    std::array<double, 3> origin{0, 0, 0}; ///< local (0, 0, 0) in the working CRS
    NodeGrid grid;
    model::ParticleCloud cloud;
    io::GisData data;      ///< terrain, sliding surface (local coordinates), bodies, observations
    std::vector<char> aoi; ///< per grid node: inside the area of interest
    std::vector<index_t> release_of_node;   ///< per grid node: release index, or -1
    std::vector<index_t> reservoir_of_node; ///< per grid node: reservoir index, or -1
    index_t basal_nodes = 0;
    index_t wall_nodes = 0;
    real area = 0;             ///< m2 of the area of interest
    real z_min = 0, z_max = 0; ///< elevation range of the DEM in the area of interest
    std::vector<std::string> warnings;
    std::vector<PhaseTime> timings;
};

/// Runs the pipeline on a case with a [gis] section. Throws InputError (one line naming the case
/// file, the key, the file and what is wrong) on bad input; writes nothing.
[[nodiscard]] PreparedCase prepare_case(const model::CaseSpec& spec);

/// A GeoJSON FeatureCollection in the working CRS with the outline of every release (kind
/// "release") or reservoir (kind "reservoir") on the node grid: polygons around the pixels of
/// their nodes, with properties name, material and kind.
[[nodiscard]] std::string outlines_geojson(const PreparedCase& prepared,
                                           const model::CaseSpec& spec, bool releases);

} // namespace frana::gis
