#include "postprocess/gdal_helpers.hpp"

#include <cmath>
#include <stdexcept>

#include <cpl_conv.h>

namespace frana::post::detail {

GDALDriver* driver(const char* name) {
    GDALDriver* d = GetGDALDriverManager()->GetDriverByName(name);
    if (d == nullptr) throw std::runtime_error(std::string("GDAL has no ") + name + " driver");
    return d;
}

Dataset memory_vectors() {
    Dataset d(driver("Memory")->Create("", 0, 0, 0, GDT_Unknown, nullptr));
    if (!d) throw std::runtime_error("cannot create an in-memory vector dataset: " + gdal_reason());
    return d;
}

Dataset memory_raster(const Raster& r) {
    const Grid& g = r.grid;
    Dataset d(driver("MEM")->Create("", g.nx, g.ny, 1, GDT_Float64, nullptr));
    if (!d) throw std::runtime_error("cannot create an in-memory raster: " + gdal_reason());
    double geo[6] = {g.x0 - 0.5 * g.h, g.h, 0, g.y(g.ny - 1) + 0.5 * g.h, 0, -g.h};
    d->SetGeoTransform(geo);
    std::vector<double> rows(g.size());
    for (index_t j = 0; j < g.ny; ++j)
        for (index_t i = 0; i < g.nx; ++i) rows[g.index(i, g.ny - 1 - j)] = r.at(i, j);
    GDALRasterBand* band = d->GetRasterBand(1);
    band->SetNoDataValue(std::nan(""));
    if (band->RasterIO(GF_Write, 0, 0, g.nx, g.ny, rows.data(), g.nx, g.ny, GDT_Float64, 0, 0,
                       nullptr) != CE_None)
        throw std::runtime_error("cannot fill an in-memory raster: " + gdal_reason());
    return d;
}

void read_band(GDALRasterBand* band, Raster& r) {
    const Grid& g = r.grid;
    std::vector<double> rows(g.size());
    if (band->RasterIO(GF_Read, 0, 0, g.nx, g.ny, rows.data(), g.nx, g.ny, GDT_Float64, 0, 0,
                       nullptr) != CE_None)
        throw std::runtime_error("cannot read a raster band: " + gdal_reason());
    r.v.resize(g.size());
    for (index_t j = 0; j < g.ny; ++j)
        for (index_t i = 0; i < g.nx; ++i) r.at(i, j) = rows[g.index(i, g.ny - 1 - j)];
}

OGRSpatialReference srs_from_wkt(const std::string& wkt) {
    OGRSpatialReference srs;
    if (!wkt.empty() && srs.SetFromUserInput(wkt.c_str()) != OGRERR_NONE)
        throw std::runtime_error("not a coordinate reference system: " + wkt.substr(0, 60));
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    return srs;
}

namespace {

OGRLineString* line_string(const std::vector<Point>& pts) {
    auto* l = new OGRLineString();
    l->setNumPoints(static_cast<int>(pts.size()));
    for (std::size_t k = 0; k < pts.size(); ++k)
        l->setPoint(static_cast<int>(k), pts[k].x, pts[k].y, pts[k].z);
    return l;
}

OGRLinearRing* linear_ring(const Ring& pts) {
    auto* l = new OGRLinearRing();
    l->setNumPoints(static_cast<int>(pts.size()));
    for (std::size_t k = 0; k < pts.size(); ++k)
        l->setPoint(static_cast<int>(k), pts[k].x, pts[k].y);
    l->closeRings();
    return l;
}

Line points_of(const OGRSimpleCurve* c) {
    Line line;
    const bool has_z = c->Is3D() != 0;
    line.reserve(static_cast<std::size_t>(c->getNumPoints()));
    for (int k = 0; k < c->getNumPoints(); ++k)
        line.push_back({c->getX(k), c->getY(k), has_z ? c->getZ(k) : std::nan("")});
    return line;
}

} // namespace

Geometry to_ogr(const Lines& lines) {
    auto* m = new OGRMultiLineString();
    Geometry g(m);
    for (const Line& l : lines)
        if (l.size() >= 2) m->addGeometryDirectly(line_string(l));
    return g;
}

Geometry to_ogr(const Polygons& polygons) {
    auto* m = new OGRMultiPolygon();
    Geometry g(m);
    for (const Polygon& p : polygons) {
        if (p.outer.size() < 3) continue;
        auto* poly = new OGRPolygon();
        poly->addRingDirectly(linear_ring(p.outer));
        for (const Ring& h : p.holes)
            if (h.size() >= 3) poly->addRingDirectly(linear_ring(h));
        m->addGeometryDirectly(poly);
    }
    return g;
}

Geometry to_ogr_points(const std::vector<Point>& points) {
    auto* m = new OGRMultiPoint();
    Geometry g(m);
    for (const Point& p : points) m->addGeometryDirectly(new OGRPoint(p.x, p.y));
    return g;
}

void collect_lines(const OGRGeometry* g, Lines& out) {
    if (g == nullptr || g->IsEmpty()) return;
    switch (wkbFlatten(g->getGeometryType())) {
    case wkbLineString:
    case wkbLinearRing:
        out.push_back(points_of(g->toLineString()));
        break;
    case wkbPolygon:
        for (const OGRLinearRing* r : *g->toPolygon()) out.push_back(points_of(r));
        break;
    case wkbMultiLineString:
    case wkbMultiPolygon:
    case wkbGeometryCollection:
        for (const OGRGeometry* part : *g->toGeometryCollection()) collect_lines(part, out);
        break;
    default:
        break;
    }
}

void collect_polygons(const OGRGeometry* g, Polygons& out) {
    if (g == nullptr || g->IsEmpty()) return;
    switch (wkbFlatten(g->getGeometryType())) {
    case wkbPolygon: {
        const OGRPolygon* p = g->toPolygon();
        Polygon poly;
        bool first = true;
        for (const OGRLinearRing* r : *p) {
            Ring ring = points_of(r);
            for (Point& q : ring) q.z = 0;
            if (first)
                poly.outer = std::move(ring);
            else
                poly.holes.push_back(std::move(ring));
            first = false;
        }
        out.push_back(std::move(poly));
        break;
    }
    case wkbMultiPolygon:
    case wkbGeometryCollection:
        for (const OGRGeometry* part : *g->toGeometryCollection()) collect_polygons(part, out);
        break;
    default:
        break;
    }
}

} // namespace frana::post::detail
