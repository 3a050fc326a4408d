#include "postprocess/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gdal_alg.h>

#include "postprocess/gdal_helpers.hpp"

namespace frana::post {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
/// Stands for "no data" in the rasters handed to GDAL's contour generator.
constexpr double no_data = -1.0e300;

double hypot2(double dx, double dy) {
    return std::sqrt(dx * dx + dy * dy);
}

/// The features of a contour layer of `raster` made by GDALContourGenerateEx with `options`.
detail::Dataset contour(const Raster& r, const std::vector<std::string>& options,
                        OGRwkbGeometryType type) {
    Raster sentinel = r;
    for (double& v : sentinel.v)
        if (!std::isfinite(v)) v = no_data;
    detail::Dataset raster = detail::memory_raster(sentinel);
    detail::Dataset vectors = detail::memory_vectors();
    OGRLayer* layer = vectors->CreateLayer("contour", nullptr, type, nullptr);
    for (const char* name : {"ID", "ELEV", "ELEV_MIN", "ELEV_MAX"}) {
        OGRFieldDefn f(name, std::string(name) == "ID" ? OFTInteger : OFTReal);
        layer->CreateField(&f);
    }
    std::vector<const char*> opts;
    for (const std::string& o : options) opts.push_back(o.c_str());
    opts.push_back(nullptr);
    if (GDALContourGenerateEx(GDALRasterBand::ToHandle(raster->GetRasterBand(1)),
                              OGRLayer::ToHandle(layer), opts.data(), nullptr, nullptr) != CE_None)
        throw std::runtime_error("contouring failed: " + detail::gdal_reason());
    return vectors;
}

/// The lines without repeated consecutive vertices and without lines of fewer than 2 vertices.
Lines tidy(Lines lines) {
    Lines out;
    for (Line& l : lines) {
        const auto last = std::unique(l.begin(), l.end(), [](const Point& a, const Point& b) {
            return a.x == b.x && a.y == b.y;
        });
        l.erase(last, l.end());
        if (l.size() >= 2) out.push_back(std::move(l));
    }
    return out;
}

/// Joins lines whose end is the start of another (GEOS splits lines at the nodes of an overlay)
/// so that each continuous line is one piece again.
Lines join_pieces(Lines pieces) {
    const auto same = [](const Point& a, const Point& b) { return a.x == b.x && a.y == b.y; };
    bool joined = true;
    while (joined) {
        joined = false;
        for (std::size_t a = 0; a < pieces.size() && !joined; ++a)
            for (std::size_t b = 0; b < pieces.size() && !joined; ++b) {
                if (a == b || pieces[a].empty() || pieces[b].empty()) continue;
                Line& la = pieces[a];
                Line& lb = pieces[b];
                if (same(la.back(), lb.front())) {
                    la.insert(la.end(), lb.begin() + 1, lb.end());
                } else if (same(la.back(), lb.back())) {
                    la.insert(la.end(), lb.rbegin() + 1, lb.rend());
                } else {
                    continue;
                }
                pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(b));
                joined = true;
            }
    }
    return tidy(std::move(pieces));
}

} // namespace

double sample(const Raster& r, double x, double y) {
    const Grid& g = r.grid;
    if (g.nx < 1 || g.ny < 1) return nan;
    const double u = (x - g.x0) / g.h, w = (y - g.y0) / g.h;
    if (u < 0 || w < 0 || u > g.nx - 1 || w > g.ny - 1) return nan;
    const auto i = std::min<index_t>(static_cast<index_t>(u), std::max(g.nx - 2, 0));
    const auto j = std::min<index_t>(static_cast<index_t>(w), std::max(g.ny - 2, 0));
    const double s = u - i, t = w - j;
    const index_t i1 = std::min(i + 1, g.nx - 1), j1 = std::min(j + 1, g.ny - 1);
    return (1 - s) * (1 - t) * r.at(i, j) + s * (1 - t) * r.at(i1, j) + (1 - s) * t * r.at(i, j1) +
           s * t * r.at(i1, j1);
}

double length(const Lines& lines) {
    double sum = 0;
    for (const Line& l : lines)
        for (std::size_t k = 1; k < l.size(); ++k)
            sum += hypot2(l[k].x - l[k - 1].x, l[k].y - l[k - 1].y);
    return sum;
}

double area(const Polygons& polygons) {
    const auto ring_area = [](const Ring& r) {
        double a = 0;
        for (std::size_t k = 1; k < r.size(); ++k) a += r[k - 1].x * r[k].y - r[k].x * r[k - 1].y;
        return std::abs(0.5 * a);
    };
    double sum = 0;
    for (const Polygon& p : polygons) {
        sum += ring_area(p.outer);
        for (const Ring& h : p.holes) sum -= ring_area(h);
    }
    return sum;
}

std::vector<Sample> resample(const Lines& lines, double step) {
    if (!(step > 0)) throw std::invalid_argument("resample: the step must be positive");
    std::vector<Sample> out;
    for (std::size_t n = 0; n < lines.size(); ++n) {
        const Line& l = lines[n];
        if (l.empty()) continue;
        double along = 0, next = 0;
        for (std::size_t k = 1; k < l.size(); ++k) {
            const Point& a = l[k - 1];
            const Point& b = l[k];
            const double d = hypot2(b.x - a.x, b.y - a.y);
            while (next <= along + d && d > 0) {
                const double f = (next - along) / d;
                out.push_back(
                    {{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.z + f * (b.z - a.z)},
                     next,
                     n});
                next += step;
            }
            along += d;
        }
        if (out.empty() || out.back().line != n || along - out.back().along > 1e-9 * step)
            out.push_back({l.back(), along, n});
    }
    return out;
}

Lines boundaries(const Polygons& polygons) {
    Lines out;
    for (const Polygon& p : polygons) {
        out.push_back(p.outer);
        for (const Ring& h : p.holes) out.push_back(h);
    }
    return out;
}

Lines contour_lines(const Raster& r, double level) {
    const detail::QuietGdal quiet;
    const detail::Dataset d =
        contour(r,
                {fmt::format("FIXED_LEVELS={:.17g}", level), fmt::format("NODATA={:.17g}", no_data),
                 "ID_FIELD=0", "ELEV_FIELD=1"},
                wkbLineString);
    Lines out;
    OGRLayer* layer = d->GetLayer(0);
    for (auto& f : *layer) detail::collect_lines(f->GetGeometryRef(), out);
    for (Line& l : out)
        for (Point& p : l) p.z = nan;
    return tidy(std::move(out));
}

Polygons threshold_polygons(const Raster& r, double threshold) {
    const detail::QuietGdal quiet;
    // Nodes without data and a frame of one node around the grid take a value below the
    // threshold (the lowest value, or just below the threshold), so that every area above it
    // is closed by a contour line within the grid or its frame.
    double low = threshold - 1e-6 * (std::abs(threshold) + 1);
    for (const double v : r.v)
        if (std::isfinite(v)) low = std::min(low, v);
    Raster framed;
    framed.grid = {r.grid.nx + 2, r.grid.ny + 2, r.grid.x0 - r.grid.h, r.grid.y0 - r.grid.h,
                   r.grid.h};
    framed.v.assign(framed.grid.size(), low);
    for (index_t j = 0; j < r.grid.ny; ++j)
        for (index_t i = 0; i < r.grid.nx; ++i) {
            const double v = r.at(i, j);
            framed.at(i + 1, j + 1) = std::isfinite(v) ? v : low;
        }
    const detail::Dataset d =
        contour(framed,
                {fmt::format("FIXED_LEVELS={:.17g}", threshold), "POLYGONIZE=YES", "ID_FIELD=0",
                 "ELEV_FIELD_MIN=2", "ELEV_FIELD_MAX=3"},
                wkbMultiPolygon);
    Polygons out;
    OGRLayer* layer = d->GetLayer(0);
    for (auto& f : *layer)
        if (f->GetFieldAsDouble(2) >= threshold) detail::collect_polygons(f->GetGeometryRef(), out);
    return out;
}

Lines lines_away_from(const Lines& lines, const Lines& away_from, double distance) {
    if (away_from.empty() || lines.empty()) return lines;
    const detail::QuietGdal quiet;
    const detail::Geometry a = detail::to_ogr(lines);
    const detail::Geometry b = detail::to_ogr(away_from);
    const detail::Geometry zone(b->Buffer(distance, 8));
    if (!zone) throw std::runtime_error("cannot buffer a line: " + detail::gdal_reason());
    const detail::Geometry rest(a->Difference(zone.get()));
    if (!rest) throw std::runtime_error("cannot subtract from a line: " + detail::gdal_reason());
    Lines out;
    detail::collect_lines(rest.get(), out);
    return join_pieces(std::move(out));
}

Overlap overlap(const Polygons& a, const Polygons& b) {
    const detail::QuietGdal quiet;
    const auto valid = [](const Polygons& p) {
        detail::Geometry g = detail::to_ogr(p);
        if (!g->IsValid()) {
            OGRGeometry* fixed = g->MakeValid();
            if (fixed == nullptr)
                throw std::runtime_error("cannot repair a polygon: " + detail::gdal_reason());
            g.reset(fixed);
        }
        return g;
    };
    const detail::Geometry ga = valid(a), gb = valid(b);
    const auto area_of = [](const OGRGeometry* g) {
        if (g == nullptr || g->IsEmpty()) return 0.0;
        Polygons p;
        detail::collect_polygons(g, p);
        return area(p);
    };
    Overlap o;
    o.a = area_of(ga.get());
    o.b = area_of(gb.get());
    const detail::Geometry inter(ga->Intersection(gb.get()));
    const detail::Geometry uni(ga->Union(gb.get()));
    if (!inter || !uni)
        throw std::runtime_error("cannot intersect polygons: " + detail::gdal_reason());
    o.intersection = area_of(inter.get());
    o.union_area = area_of(uni.get());
    return o;
}

std::vector<double> distances(const std::vector<Point>& points, const Lines& lines) {
    std::vector<double> out(points.size(), nan);
    if (lines.empty()) return out;
    const detail::QuietGdal quiet;
    const detail::Geometry target = detail::to_ogr(lines);
    for (std::size_t k = 0; k < points.size(); ++k) {
        const OGRPoint p(points[k].x, points[k].y);
        out[k] = p.Distance(target.get());
    }
    return out;
}

Point nearest_point(const Lines& lines, const Point& p) {
    Point best{nan, nan, nan};
    double best_d = std::numeric_limits<double>::infinity();
    for (const Line& l : lines)
        for (std::size_t k = 0; k < l.size(); ++k) {
            const Point& a = l[k];
            const Point& b = k + 1 < l.size() ? l[k + 1] : l[k];
            const double dx = b.x - a.x, dy = b.y - a.y, dd = dx * dx + dy * dy;
            const double t =
                dd > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / dd, 0.0, 1.0) : 0.0;
            const Point q{a.x + t * dx, a.y + t * dy, a.z + t * (b.z - a.z)};
            const double d = hypot2(q.x - p.x, q.y - p.y);
            if (d < best_d) {
                best_d = d;
                best = q;
            }
        }
    return best;
}

Raster rasterize(const Grid& grid, const Polygons& polygons) {
    const detail::QuietGdal quiet;
    Raster r{grid, std::vector<double>(grid.size(), 0.0)};
    if (polygons.empty() || grid.size() == 0) return r;
    detail::Dataset d = detail::memory_raster(r);
    const detail::Geometry g = detail::to_ogr(polygons);
    OGRGeometryH handle = OGRGeometry::ToHandle(g.get());
    int band = 1;
    double burn = 1;
    if (GDALRasterizeGeometries(GDALDataset::ToHandle(d.get()), 1, &band, 1, &handle, nullptr,
                                nullptr, &burn, nullptr, nullptr, nullptr) != CE_None)
        throw std::runtime_error("cannot rasterize polygons: " + detail::gdal_reason());
    detail::read_band(d->GetRasterBand(1), r);
    return r;
}

Polygons organize_rings(const std::vector<Ring>& rings) {
    const detail::QuietGdal quiet;
    std::vector<OGRGeometry*> parts;
    for (const Ring& r : rings) {
        if (r.size() < 3) continue;
        detail::Geometry g = detail::to_ogr(Polygons{Polygon{r, {}}});
        OGRGeometry* single = g->toMultiPolygon()->getGeometryRef(0)->clone();
        parts.push_back(single);
    }
    Polygons out;
    if (parts.empty()) return out;
    int valid = 0;
    const detail::Geometry organized(OGRGeometryFactory::organizePolygons(
        parts.data(), static_cast<int>(parts.size()), &valid, nullptr));
    detail::collect_polygons(organized.get(), out);
    return out;
}

Point centroid(const Polygons& polygons) {
    const detail::QuietGdal quiet;
    const detail::Geometry g = detail::to_ogr(polygons);
    OGRPoint c;
    if (polygons.empty() || g->Centroid(&c) != OGRERR_NONE || c.IsEmpty()) return {nan, nan, nan};
    return {c.getX(), c.getY(), nan};
}

} // namespace frana::post
