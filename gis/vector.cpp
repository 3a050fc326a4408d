#include "gis/vector.hpp"

#include <algorithm>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>
#include <gdal_alg.h>
#include <ogrsf_frmts.h>

#include "core/error.hpp"
#include "gis/gdal_support.hpp"

namespace frana::gis {

using detail::Dataset;
using detail::Geometry;

namespace {

[[noreturn]] void fail(const Source& src, const std::string& problem,
                       const std::string& valid = {}) {
    throw_input_error(src.case_file, src.key, fmt::format("{}: {}", src.file.string(), problem),
                      valid);
}

std::string_view describe(Shape shape) {
    return shape == Shape::polygons ? "polygons"
           : shape == Shape::lines  ? "lines"
                                    : "lines or polygons";
}

bool wanted(OGRwkbGeometryType type, Shape shape) {
    const auto flat = wkbFlatten(type);
    const bool polygon = flat == wkbPolygon || flat == wkbMultiPolygon;
    const bool line = flat == wkbLineString || flat == wkbMultiLineString;
    return shape == Shape::polygons ? polygon : shape == Shape::lines ? line : polygon || line;
}

/// Every geometry of the wanted shape in the file (all layers), reprojected into `crs_wkt`.
std::vector<Geometry> load(const Source& src, const std::string& crs_wkt, Shape shape) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(src.file, ec))
        fail(src, "cannot read (no such file)", "an existing vector file");
    Dataset ds = detail::open_vector(src.file.string());
    if (!ds)
        fail(src, fmt::format("cannot read as a vector file ({})", detail::gdal_reason()),
             "a file OGR reads (GeoJSON, GeoPackage, Shapefile, ...)");
    const OGRSpatialReference target = detail::srs_from(crs_wkt);
    std::vector<Geometry> out;
    for (OGRLayer* layer : ds->GetLayers()) {
        const OGRSpatialReference* layer_srs = layer->GetSpatialRef();
        if (layer_srs == nullptr || layer_srs->IsEmpty())
            fail(src, fmt::format("layer \"{}\" has no CRS", layer->GetName()),
                 "a file that carries its CRS (a Shapefile needs its .prj file beside it)");
        OGRSpatialReference from = *layer_srs;
        from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        detail::Transform ct;
        try {
            ct = detail::transform(from, target);
        } catch (const std::runtime_error& e) {
            fail(src, fmt::format("cannot transform its CRS ({})", e.what()));
        }
        for (auto& feature : *layer) {
            const OGRGeometry* g = feature->GetGeometryRef();
            if (g == nullptr || !wanted(g->getGeometryType(), shape)) continue;
            Geometry copy(g->clone());
            if (copy->transform(ct.get()) != OGRERR_NONE)
                fail(src, fmt::format("cannot reproject feature {} ({})", feature->GetFID(),
                                      detail::gdal_reason()));
            out.push_back(std::move(copy));
        }
    }
    if (out.empty()) fail(src, fmt::format("holds no {}", describe(shape)), describe(shape).data());
    return out;
}

void add_paths(const OGRGeometry& g, Paths& out) {
    const auto flat = wkbFlatten(g.getGeometryType());
    if (flat == wkbLineString || flat == wkbLinearRing) {
        const auto& line = *g.toLineString();
        std::vector<std::array<double, 2>> path;
        for (const OGRPoint& p : line) path.push_back({p.getX(), p.getY()});
        out.push_back(std::move(path));
    } else if (flat == wkbPolygon) {
        for (const OGRLinearRing* ring : *g.toPolygon()) add_paths(*ring, out);
    } else if (OGR_GT_IsSubClassOf(flat, wkbGeometryCollection)) {
        for (const OGRGeometry* part : *g.toGeometryCollection()) add_paths(*part, out);
    }
}

} // namespace

std::vector<char> rasterize(const Source& src, const NodeGrid& grid, Shape shape,
                            double line_width) {
    const detail::QuietGdal quiet;
    std::vector<Geometry> shapes = load(src, grid.crs_wkt, shape);
    std::vector<OGRGeometryH> handles;
    for (Geometry& g : shapes) {
        const auto flat = wkbFlatten(g->getGeometryType());
        if (flat == wkbLineString || flat == wkbMultiLineString) {
            if (!(line_width > 0))
                fail(src, "holds lines, which need a width",
                     "thickness > 0, or polygons for the footprint");
            Geometry buffered(g->Buffer(0.5 * line_width));
            if (!buffered)
                fail(src, fmt::format("cannot buffer a line ({})", detail::gdal_reason()));
            g = std::move(buffered);
        }
        handles.push_back(OGRGeometry::ToHandle(g.get()));
    }
    GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
    Dataset ds(mem->Create("", grid.nx, grid.ny, 1, GDT_Byte, nullptr));
    double geo[6] = {grid.x0 - 0.5 * grid.h, grid.h, 0, grid.y_max() + 0.5 * grid.h, 0, -grid.h};
    ds->SetGeoTransform(geo);
    ds->SetProjection(grid.crs_wkt.c_str());
    int band = 1;
    double burn = 1;
    if (GDALRasterizeGeometries(GDALDataset::ToHandle(ds.get()), 1, &band,
                                static_cast<int>(handles.size()), handles.data(), nullptr, nullptr,
                                &burn, nullptr, nullptr, nullptr) != CE_None)
        fail(src, fmt::format("cannot be rasterized ({})", detail::gdal_reason()));
    std::vector<unsigned char> rows(grid.size());
    if (ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, grid.nx, grid.ny, rows.data(), grid.nx,
                                       grid.ny, GDT_Byte, 0, 0, nullptr) != CE_None)
        fail(src, fmt::format("cannot be rasterized ({})", detail::gdal_reason()));
    std::vector<char> mask(grid.size(), 0);
    for (index_t row = 0; row < grid.ny; ++row)
        for (index_t i = 0; i < grid.nx; ++i)
            mask[grid.at(i, grid.ny - 1 - row)] = rows[grid.at(i, row)] != 0 ? 1 : 0;
    return mask;
}

std::array<double, 4> polygon_envelope(const Source& src, const std::string& crs_wkt) {
    const detail::QuietGdal quiet;
    OGREnvelope env;
    for (const Geometry& g : load(src, crs_wkt, Shape::polygons)) {
        OGREnvelope e;
        g->getEnvelope(&e);
        env.Merge(e);
    }
    return {env.MinX, env.MinY, env.MaxX, env.MaxY};
}

std::array<double, 2> centre_lonlat(const Source& src) {
    const detail::QuietGdal quiet;
    OGREnvelope env;
    for (const Geometry& g :
         load(src, detail::to_wkt(detail::lonlat_srs()), Shape::lines_or_polygons)) {
        OGREnvelope e;
        g->getEnvelope(&e);
        env.Merge(e);
    }
    return {0.5 * (env.MinX + env.MaxX), 0.5 * (env.MinY + env.MaxY)};
}

Paths read_paths(const Source& src, const std::string& crs_wkt, Shape shape) {
    const detail::QuietGdal quiet;
    Paths out;
    for (const Geometry& g : load(src, crs_wkt, shape)) add_paths(*g, out);
    return out;
}

} // namespace frana::gis
