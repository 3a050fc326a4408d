#pragma once
// GDAL/OGR helpers of the postprocess/ translation units (a private header: only
// postprocess/*.cpp include it, nothing outside gis/ and postprocess/ includes GDAL).
#include <memory>
#include <string>
#include <vector>

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include "gis/gdal_support.hpp"
#include "postprocess/geometry.hpp"

namespace frana::post::detail {

// The ownership wrappers, the quiet error handler and the error text are gis/'s.
using gis::detail::Dataset;
using gis::detail::gdal_reason;
using gis::detail::Geometry;
using gis::detail::QuietGdal;

/// The driver `name`; throws std::runtime_error if this GDAL lacks it.
[[nodiscard]] GDALDriver* driver(const char* name);

/// An empty in-memory vector dataset.
[[nodiscard]] Dataset memory_vectors();

/// A single-band Float64 in-memory raster of `r`'s grid (north row first), NaN as nodata.
[[nodiscard]] Dataset memory_raster(const Raster& r);

/// `r`'s values back from band 1 of a raster of the same size (north row first).
void read_band(GDALRasterBand* band, Raster& r);

/// A CRS from WKT in x = easting, y = northing order; an empty CRS for an empty string.
[[nodiscard]] OGRSpatialReference srs_from_wkt(const std::string& wkt);

/// Owning conversions between the plain geometry types of geometry.hpp and OGR geometries.
[[nodiscard]] Geometry to_ogr(const Lines& lines);
[[nodiscard]] Geometry to_ogr(const Polygons& polygons);
[[nodiscard]] Geometry to_ogr_points(const std::vector<Point>& points);
/// Appends the lines (with z where the geometry has it, else NaN) of any geometry.
void collect_lines(const OGRGeometry* g, Lines& out);
/// Appends the polygons of any geometry (other parts are ignored).
void collect_polygons(const OGRGeometry* g, Polygons& out);

} // namespace frana::post::detail
