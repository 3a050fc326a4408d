#pragma once
// The files of OUT/post/ that GIS tools read: GeoTIFF rasters and GeoJSON lines and polygons
// in the case CRS (local coordinates + origin), and the observations read back from any vector
// file OGR reads. Every file is written to a temporary name and renamed (io/atomic_file).
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "postprocess/geometry.hpp"

namespace frana::post {

/// Where local coordinates are: CRS coordinates = local + origin (empty WKT: a local case).
struct Georeference {
    std::string crs_wkt;
    std::array<double, 3> origin{0, 0, 0};
    int decimals = 6; ///< of the coordinates in GeoJSON files
};

/// Decimals that keep a thousandth of the spacing h in coordinates (2 to 9).
[[nodiscard]] int coordinate_decimals(double h);

/// Writes `r` as a single-band Float32 GeoTIFF (DEFLATE) whose pixel centres are the grid's
/// nodes, NaN as nodata, with `metadata` as dataset metadata items. `elevation`: the values
/// are local z and get origin z added. Throws InputError "FILE: cannot write (REASON)".
void write_geotiff(const std::filesystem::path& file, const Raster& r, const Georeference& geo,
                   const std::map<std::string, std::string>& metadata, bool elevation = false);

/// One feature per line (LineString with z = the vertices' z + origin z), with the properties
/// `number` (1-based), `length_m`, `z_min`, `z_max`.
void write_lines_geojson(const std::filesystem::path& file, const std::string& layer,
                         const Lines& lines, const Georeference& geo);

/// One Polygon feature per polygon, with the properties `number`, `area_m2` and the given
/// numeric properties.
void write_polygons_geojson(const std::filesystem::path& file, const std::string& layer,
                            const Polygons& polygons, const Georeference& geo,
                            const std::map<std::string, double>& properties);

/// The lines (LineString, MultiLineString, and polygon boundaries) or the polygons of every
/// layer of a vector file, reprojected to the case CRS and made local. A file without a CRS
/// is taken to be in the case CRS. Throws InputError "FILE: problem (expected ...)", with
/// `option` naming where the file came from.
[[nodiscard]] Lines read_lines(const std::filesystem::path& file, const std::string& option,
                               const Georeference& geo);
[[nodiscard]] Polygons read_polygons(const std::filesystem::path& file, const std::string& option,
                                     const Georeference& geo);

/// A short name of the CRS (e.g. "WGS 84 / UTM zone 33N"), empty for a local case.
[[nodiscard]] std::string crs_name(const std::string& wkt);

} // namespace frana::post
