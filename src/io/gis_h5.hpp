#pragma once
// The georeferenced part of a GIS case in OUT/case.h5, beside the particle state of state_h5.hpp
// (whose root attributes crs_wkt and origin already say where the local coordinates are):
//
//   /gis/                     group, attributes nx, ny (int64), spacing (double, m),
//                             x0, y0 (double: node (0, 0) in local coordinates, m)
//     terrain           ny x nx double, m: the pre-event DEM on the node grid (NaN outside the AOI)
//     sliding_surface   ny x nx double, m: the DEM outside the releases, the rupture under them
//     bodies/           one group per body, in order "0", "1", ...: attributes name, material,
//                       kind ("release" | "reservoir"), volume_raster, volume_particles (m3)
//     observations/     attributes source (string), and one double attribute per figure
//                       (runout_length, max_runup_elevation, deposit_area, duration)
//       trimline, deposit   groups with points (n x 2 double, local x, y) and parts (int64:
//                           the first point of each line or ring, then n)
//
// Rows run northwards (row j holds y = y0 + j spacing). Readers ignore what they do not know.
#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"
#include "model/HeightField.hpp"

namespace frana::io {

struct GisBody {
    std::string name;
    std::string material;
    std::string kind;          ///< "release" | "reservoir"
    real volume_raster = 0;    ///< m3, integral of the thickness on the node grid
    real volume_particles = 0; ///< m3, particles x h^3
    bool operator==(const GisBody&) const = default;
};

/// Lines or polygon rings in local coordinates.
using LocalPaths = std::vector<std::vector<std::array<real, 2>>>;

struct GisObservationData {
    LocalPaths trimline;
    LocalPaths deposit;
    std::vector<std::pair<std::string, real>> figures;
    std::string source;
    bool operator==(const GisObservationData&) const = default;
};

struct GisData {
    model::HeightField terrain;
    model::HeightField sliding_surface;
    std::vector<GisBody> bodies;
    GisObservationData observations;
};

/// Adds /gis to an existing state file (written by write_state, e.g. to the temporary name of
/// a write_atomically call, so that the final file appears complete). Throws InputError
/// "FILE: cannot write OBJECT (REASON)".
void append_gis_data(const std::filesystem::path& file, const GisData& data);

/// Reads /gis back. Throws InputError "FILE: ..." if it is missing or malformed.
[[nodiscard]] GisData read_gis_data(const std::filesystem::path& file);

} // namespace frana::io
