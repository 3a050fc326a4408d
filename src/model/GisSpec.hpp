#pragma once
// The [gis] section of a case (docs/design.md sections 5 and 6): which rasters and vector files
// make the terrain, the landslide bodies, the reservoirs, the walls and the observations. Paths are
// absolute here (io/case_toml resolves them from the case file's folder); coordinates are in the
// working CRS unless a field says otherwise. The files themselves are read by gis/.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace frana::model {

/// [[gis.release]]: a landslide body between a sliding surface and the pre-event DEM.
struct GisRelease {
    enum class Kind { rupture, thickness, polygon };
    std::string name; ///< for messages and outputs; "release[k]" unless given
    index_t material = invalid_index;
    Kind kind = Kind::rupture;
    std::filesystem::path raster;       ///< rupture: sliding-surface elevation; thickness: depth
    std::filesystem::path polygon;      ///< polygon: the outline of the body
    real depth = 0;                     ///< polygon: constant depth below the DEM, m (> 0) ...
    std::filesystem::path depth_raster; ///< ... or a raster of it (when not empty)
};

/// [[gis.reservoir]]: water below `level` in the basin connected to the seed or the polygon.
struct GisReservoir {
    std::string name; ///< "reservoir[k]" unless given
    index_t material = invalid_index;
    real level = 0;                                 ///< water surface elevation, m a.s.l.
    std::optional<std::array<real, 2>> seed;        ///< a point in the working CRS ...
    std::optional<std::array<real, 2>> seed_lonlat; ///< ... or as longitude, latitude (degrees)
    std::filesystem::path polygon;                  ///< ... or an area the basin is seeded from
};

/// [[gis.wall]]: a dam or obstacle, its footprint a polyline (buffered by thickness / 2) or a
/// polygon, rising from the terrain to the crest elevation.
struct GisWall {
    std::filesystem::path file;
    real crest = 0;     ///< m a.s.l.
    real thickness = 0; ///< m, > 0 for polylines (polygons have their own width)
    bool slip = false;
};

/// [gis.observations]: what the event left, for the postprocessor to compare with.
struct GisObservations {
    std::filesystem::path trimline;                    ///< lines
    std::filesystem::path deposit;                     ///< polygons
    std::vector<std::pair<std::string, real>> figures; ///< runout_length, ... in SI units
    std::string source;
};

struct GisSpec {
    std::filesystem::path dem;
    std::string crs = "auto"; ///< "EPSG:...", a PROJ string or WKT; "auto" = UTM of the centre
    std::optional<std::array<real, 4>> aoi_box; ///< xmin, ymin, xmax, ymax in the working CRS
    std::filesystem::path aoi_polygon;          ///< or a polygon file; neither = the whole DEM
    real spacing = 0;                           ///< node spacing h, m (= numerics.spacing)
    std::vector<GisRelease> releases;
    std::vector<GisReservoir> reservoirs;
    std::vector<GisWall> walls;
    GisObservations observations;
};

} // namespace frana::model
