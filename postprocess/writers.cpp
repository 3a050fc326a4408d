#include "postprocess/writers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <cpl_string.h>
#include <fmt/format.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "postprocess/gdal_helpers.hpp"

namespace frana::post {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void cannot_write(const fs::path& file, const std::string& reason) {
    throw InputError(fmt::format("{}: cannot write ({})", file.string(), reason));
}

/// Creates a vector file with one layer of `type` in the case CRS through OGR's GeoJSON driver.
template <typename Fill>
void write_geojson(const fs::path& file, const std::string& layer_name, OGRwkbGeometryType type,
                   const Georeference& geo, const Fill& fill) {
    io::write_atomically(file, [&](const fs::path& tmp) {
        const detail::QuietGdal quiet;
        OGRSpatialReference srs = detail::srs_from_wkt(geo.crs_wkt);
        {
            detail::Dataset out(
                detail::driver("GeoJSON")->Create(tmp.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
            if (!out) cannot_write(file, detail::gdal_reason());
            const std::string precision = fmt::format("COORDINATE_PRECISION={}", geo.decimals);
            const char* options[] = {precision.c_str(), nullptr};
            OGRLayer* layer =
                out->CreateLayer(layer_name.c_str(), geo.crs_wkt.empty() ? nullptr : &srs, type,
                                 const_cast<char**>(options));
            if (layer == nullptr) cannot_write(file, detail::gdal_reason());
            fill(layer);
            out->FlushCache();
        }
        if (CPLGetLastErrorType() >= CE_Failure) cannot_write(file, detail::gdal_reason());
    });
}

void add_field(OGRLayer* layer, const char* name, OGRFieldType type) {
    OGRFieldDefn f(name, type);
    if (layer->CreateField(&f) != OGRERR_NONE)
        throw std::runtime_error(std::string("cannot add the field ") + name);
}

void add_feature(OGRLayer* layer, OGRFeature* f, const fs::path& file) {
    if (layer->CreateFeature(f) != OGRERR_NONE) {
        OGRFeature::DestroyFeature(f);
        cannot_write(file, detail::gdal_reason());
    }
    OGRFeature::DestroyFeature(f);
}

/// The transformation from a file's CRS to the case's; none when either has no CRS or both
/// are the same.
struct Reprojection {
    std::unique_ptr<OGRCoordinateTransformation, void (*)(OGRCoordinateTransformation*)> t{
        nullptr, [](OGRCoordinateTransformation* p) { OGRCoordinateTransformation::DestroyCT(p); }};
};

/// Opens a vector file and hands each geometry, in the case CRS with the origin subtracted,
/// to `use`.
template <typename Use>
void read_geometries(const fs::path& file, const std::string& option, const Georeference& geo,
                     const Use& use) {
    const detail::QuietGdal quiet;
    const std::string expected =
        "a vector file OGR reads (GeoJSON, GeoPackage, Shapefile with its .prj, KML, ...)";
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw_input_error(option, file.string(),
                          fs::exists(file, ec) ? "not a regular file" : "no such file", expected);
    detail::Dataset d(GDALDataset::Open(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
    if (!d || d->GetLayerCount() == 0)
        throw_input_error(option, file.string(),
                          fmt::format("cannot read ({})", detail::gdal_reason("not a vector file")),
                          expected);
    const OGRSpatialReference target = detail::srs_from_wkt(geo.crs_wkt);
    for (OGRLayer* layer : d->GetLayers()) {
        const OGRSpatialReference* source = layer->GetSpatialRef();
        Reprojection r;
        if (source != nullptr && !geo.crs_wkt.empty()) {
            OGRSpatialReference s(*source);
            s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
            if (!s.IsSame(&target)) {
                r.t.reset(OGRCreateCoordinateTransformation(&s, &target));
                if (!r.t)
                    throw_input_error(
                        option, file.string(),
                        fmt::format("no transformation from layer \"{}\"'s CRS to the "
                                    "case CRS ({})",
                                    layer->GetName(), detail::gdal_reason()),
                        "a file in a CRS PROJ can transform");
            }
        }
        for (auto& f : *layer) {
            OGRGeometry* g = f->GetGeometryRef();
            if (g == nullptr) continue;
            detail::Geometry copy(g->clone());
            if (r.t && copy->transform(r.t.get()) != OGRERR_NONE)
                throw_input_error(option, file.string(),
                                  fmt::format("cannot reproject a geometry of layer \"{}\" ({})",
                                              layer->GetName(), detail::gdal_reason()));
            use(copy.get());
        }
    }
}

void make_local(std::vector<Point>& pts, const Georeference& geo) {
    for (Point& p : pts) {
        p.x -= geo.origin[0];
        p.y -= geo.origin[1];
        p.z -= geo.origin[2];
    }
}

} // namespace

void write_geotiff(const fs::path& file, const Raster& r, const Georeference& geo,
                   const std::map<std::string, std::string>& metadata, bool elevation) {
    io::write_atomically(file, [&](const fs::path& tmp) {
        const detail::QuietGdal quiet;
        const Grid& g = r.grid;
        if (g.nx < 1 || g.ny < 1) cannot_write(file, "the raster is empty");
        {
            const char* options[] = {"COMPRESS=DEFLATE", "PREDICTOR=3", nullptr};
            detail::Dataset d(detail::driver("GTiff")->Create(
                tmp.c_str(), g.nx, g.ny, 1, GDT_Float32, const_cast<char**>(options)));
            if (!d) cannot_write(file, detail::gdal_reason());
            double transform[6] = {geo.origin[0] + g.x0 - 0.5 * g.h,          g.h, 0,
                                   geo.origin[1] + g.y(g.ny - 1) + 0.5 * g.h, 0,   -g.h};
            d->SetGeoTransform(transform);
            if (!geo.crs_wkt.empty() && d->SetProjection(geo.crs_wkt.c_str()) != CE_None)
                cannot_write(file, "the CRS: " + detail::gdal_reason());
            for (const auto& [key, value] : metadata)
                d->SetMetadataItem(key.c_str(), value.c_str());
            d->SetMetadataItem("AREA_OR_POINT", "Point"); // the values are at the pixel centres
            GDALRasterBand* band = d->GetRasterBand(1);
            band->SetNoDataValue(std::numeric_limits<double>::quiet_NaN());
            const double dz = elevation ? geo.origin[2] : 0.0;
            std::vector<float> rows(g.size());
            for (index_t j = 0; j < g.ny; ++j)
                for (index_t i = 0; i < g.nx; ++i)
                    rows[g.index(i, g.ny - 1 - j)] = static_cast<float>(r.at(i, j) + dz);
            if (band->RasterIO(GF_Write, 0, 0, g.nx, g.ny, rows.data(), g.nx, g.ny, GDT_Float32, 0,
                               0, nullptr) != CE_None)
                cannot_write(file, detail::gdal_reason());
            d->FlushCache();
        }
        if (CPLGetLastErrorType() >= CE_Failure) cannot_write(file, detail::gdal_reason());
    });
}

void write_lines_geojson(const fs::path& file, const std::string& layer_name, const Lines& lines,
                         const Georeference& geo) {
    write_geojson(file, layer_name, wkbLineString25D, geo, [&](OGRLayer* layer) {
        add_field(layer, "number", OFTInteger);
        add_field(layer, "length_m", OFTReal);
        add_field(layer, "z_min", OFTReal);
        add_field(layer, "z_max", OFTReal);
        int number = 0;
        for (const Line& l : lines) {
            if (l.size() < 2) continue;
            OGRLineString s;
            double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
            for (const Point& p : l) {
                const double z = p.z + geo.origin[2];
                s.addPoint(p.x + geo.origin[0], p.y + geo.origin[1], std::isfinite(z) ? z : 0.0);
                if (std::isfinite(z)) {
                    zmin = std::min(zmin, z);
                    zmax = std::max(zmax, z);
                }
            }
            OGRFeature* f = OGRFeature::CreateFeature(layer->GetLayerDefn());
            f->SetField("number", ++number);
            f->SetField("length_m", length({l}));
            if (std::isfinite(zmin)) {
                f->SetField("z_min", zmin);
                f->SetField("z_max", zmax);
            }
            f->SetGeometry(&s);
            add_feature(layer, f, file);
        }
    });
}

void write_polygons_geojson(const fs::path& file, const std::string& layer_name,
                            const Polygons& polygons, const Georeference& geo,
                            const std::map<std::string, double>& properties) {
    write_geojson(file, layer_name, wkbPolygon, geo, [&](OGRLayer* layer) {
        add_field(layer, "number", OFTInteger);
        add_field(layer, "area_m2", OFTReal);
        for (const auto& [key, value] : properties) add_field(layer, key.c_str(), OFTReal);
        int number = 0;
        for (const Polygon& p : polygons) {
            Polygon shifted = p;
            const auto shift = [&](Ring& r) {
                for (Point& q : r) {
                    q.x += geo.origin[0];
                    q.y += geo.origin[1];
                }
            };
            shift(shifted.outer);
            for (Ring& h : shifted.holes) shift(h);
            const detail::Geometry g = detail::to_ogr(Polygons{shifted});
            const OGRMultiPolygon* m = g->toMultiPolygon();
            if (m->getNumGeometries() == 0) continue;
            OGRFeature* f = OGRFeature::CreateFeature(layer->GetLayerDefn());
            f->SetField("number", ++number);
            f->SetField("area_m2", area({p}));
            for (const auto& [key, value] : properties) f->SetField(key.c_str(), value);
            f->SetGeometry(m->getGeometryRef(0));
            add_feature(layer, f, file);
        }
    });
}

Lines read_lines(const fs::path& file, const std::string& option, const Georeference& geo) {
    Lines out;
    read_geometries(file, option, geo,
                    [&](const OGRGeometry* g) { detail::collect_lines(g, out); });
    for (Line& l : out) make_local(l, geo);
    if (out.empty())
        throw_input_error(option, file.string(), "has no lines",
                          "LineString or MultiLineString features (or polygons, whose boundary "
                          "is taken)");
    return out;
}

Polygons read_polygons(const fs::path& file, const std::string& option, const Georeference& geo) {
    Polygons out;
    read_geometries(file, option, geo,
                    [&](const OGRGeometry* g) { detail::collect_polygons(g, out); });
    for (Polygon& p : out) {
        make_local(p.outer, geo);
        for (Ring& h : p.holes) make_local(h, geo);
    }
    if (out.empty())
        throw_input_error(option, file.string(), "has no polygons",
                          "Polygon or MultiPolygon features");
    return out;
}

int coordinate_decimals(double h) {
    if (!(h > 0)) return 6;
    return std::clamp(static_cast<int>(std::ceil(-std::log10(h))) + 3, 2, 9);
}

std::string crs_name(const std::string& wkt) {
    if (wkt.empty()) return {};
    const detail::QuietGdal quiet;
    try {
        const OGRSpatialReference srs = detail::srs_from_wkt(wkt);
        const char* name = srs.GetName();
        return name != nullptr ? name : "";
    } catch (const std::exception&) {
        return {};
    }
}

} // namespace frana::post
