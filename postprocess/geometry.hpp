#pragma once
// The plain types the postprocessor computes with (no GDAL in this header): rasters on a
// regular grid of nodes, lines and polygons. Everything is in the local coordinates of the
// case (io/envelope_h5.hpp: local + origin = CRS coordinates); the writers add the origin.
#include <array>
#include <cstddef>
#include <vector>

#include "core/types.hpp"

namespace frana::post {

/// A regular grid of nodes: node (i, j) at (x0 + i h, y0 + j h), index i + j nx (rows run
/// northwards). In a GeoTIFF the nodes are the pixel centres.
struct Grid {
    index_t nx = 0, ny = 0;
    double x0 = 0, y0 = 0, h = 1;
    [[nodiscard]] std::size_t size() const {
        return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    }
    [[nodiscard]] std::size_t index(index_t i, index_t j) const {
        return static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nx;
    }
    [[nodiscard]] double x(index_t i) const { return x0 + i * h; }
    [[nodiscard]] double y(index_t j) const { return y0 + j * h; }
    bool operator==(const Grid&) const = default;
};

/// Values at the nodes of a grid; NaN = no data.
struct Raster {
    Grid grid;
    std::vector<double> v;
    [[nodiscard]] double at(index_t i, index_t j) const { return v[grid.index(i, j)]; }
    [[nodiscard]] double& at(index_t i, index_t j) { return v[grid.index(i, j)]; }
};

/// Bilinear value at (x, y); NaN outside the grid or next to a node without data.
[[nodiscard]] double sample(const Raster& r, double x, double y);

struct Point {
    double x = 0, y = 0, z = 0; ///< z: NaN where unknown
};
using Line = std::vector<Point>;
using Lines = std::vector<Line>;
/// A closed ring (first point = last point).
using Ring = std::vector<Point>;
struct Polygon {
    Ring outer;
    std::vector<Ring> holes;
};
using Polygons = std::vector<Polygon>;

/// Total length of the lines (horizontal).
[[nodiscard]] double length(const Lines& lines);
/// Total area of the polygons (holes subtracted).
[[nodiscard]] double area(const Polygons& polygons);

/// Points along the lines (or rings) every `step` (horizontal distance), both ends included,
/// with the distance along the line from its start: {point, distance}. Each line starts at 0.
struct Sample {
    Point p;
    double along = 0;
    std::size_t line = 0;
};
[[nodiscard]] std::vector<Sample> resample(const Lines& lines, double step);

/// The polygons' boundaries (outer rings and holes) as lines.
[[nodiscard]] Lines boundaries(const Polygons& polygons);

/// The areas where r >= threshold, as polygons: the contour of r at `threshold` closed along
/// the grid's edge (GDALContourGenerateEx with POLYGONIZE=YES; nodes without data count as
/// below the threshold).
[[nodiscard]] Polygons threshold_polygons(const Raster& r, double threshold);

/// The lines where r = level (GDALContourGenerateEx), z = NaN; nodes without data are left out.
[[nodiscard]] Lines contour_lines(const Raster& r, double level);

/// `lines` without their parts closer than `distance` to `away_from` (OGR/GEOS: the lines minus
/// a buffer of the other lines); all lines when `away_from` is empty.
[[nodiscard]] Lines lines_away_from(const Lines& lines, const Lines& away_from, double distance);

/// The polygons of `a` and `b` as OGR/GEOS sees them: areas of a, b, their intersection and
/// union.
struct Overlap {
    double a = 0, b = 0, intersection = 0, union_area = 0;
};
[[nodiscard]] Overlap overlap(const Polygons& a, const Polygons& b);

/// Horizontal distance from each point to the nearest segment of `lines` (OGR/GEOS Distance).
[[nodiscard]] std::vector<double> distances(const std::vector<Point>& points, const Lines& lines);

/// The point of `lines` nearest to p (horizontal), with z interpolated along the segment.
[[nodiscard]] Point nearest_point(const Lines& lines, const Point& p);

/// 1 at the grid nodes inside the polygons, 0 elsewhere (GDALRasterizeGeometries, a node is
/// inside when it is: the pixel-centre rule).
[[nodiscard]] Raster rasterize(const Grid& grid, const Polygons& polygons);

/// Polygons from rings whose nesting is not recorded (an outline stored as rings): a ring
/// inside another is its hole (OGRGeometryFactory::organizePolygons).
[[nodiscard]] Polygons organize_rings(const std::vector<Ring>& rings);

/// Centroid of the polygons (area-weighted, OGR/GEOS).
[[nodiscard]] Point centroid(const Polygons& polygons);

} // namespace frana::post
