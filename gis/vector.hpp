#pragma once
// Vector files (GeoJSON, GeoPackage, Shapefile, anything OGR reads): outlines of bodies, areas of
// interest, walls and observations, reprojected into the working CRS. A file must carry its CRS
// (a Shapefile needs its .prj): coordinates in an unknown CRS are refused, not guessed.
#include <array>
#include <vector>

#include "gis/NodeGrid.hpp"
#include "gis/raster.hpp"

namespace frana::gis {

/// Lines (or polygon rings) as vertex lists in the working CRS, m.
using Paths = std::vector<std::vector<std::array<double, 2>>>;

enum class Shape { polygons, lines, lines_or_polygons };

/// Nodes of the grid covered by the file's shapes: inside a polygon (the node, i.e. pixel
/// centre, inside it: GDALRasterizeGeometries without ALL_TOUCHED), or within line_width / 2 of
/// a line (lines are buffered into polygons first; line_width must then be > 0). 1 = covered.
[[nodiscard]] std::vector<char> rasterize(const Source& src, const NodeGrid& grid, Shape shape,
                                          double line_width = 0);

/// Bounding box xmin, ymin, xmax, ymax of the file's polygons in the CRS `crs_wkt`.
[[nodiscard]] std::array<double, 4> polygon_envelope(const Source& src, const std::string& crs_wkt);

/// Centre of the bounding box of the file's shapes, as longitude, latitude.
[[nodiscard]] std::array<double, 2> centre_lonlat(const Source& src);

/// The file's lines (shape = lines) or polygon rings (shape = polygons) in the CRS `crs_wkt`.
[[nodiscard]] Paths read_paths(const Source& src, const std::string& crs_wkt, Shape shape);

} // namespace frana::gis
