#pragma once
// Rasters, vector files and case files that the GIS tests make for themselves (GDAL's GTiff
// driver, GeoJSON written as text, a Shapefile through OGR).
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include "common/case_builder.hpp"
#include "io/case_toml.hpp"
#include "model/CaseSpec.hpp"

namespace frana::test::gis {

/// A field value at a georeferenced point; NaN writes nodata.
using Field = std::function<double(double x, double y)>;
using Ring = std::vector<std::array<double, 2>>;

/// A north-up raster: `nx` x `ny` pixels of `pixel_x` x `pixel_y` from the north-west corner.
struct RasterGrid {
    std::string crs = "EPSG:32633"; ///< empty = no CRS
    double west = 0, north = 0;
    double pixel_x = 1, pixel_y = 1;
    int nx = 1, ny = 1;
    std::string unit; ///< the band's unit type ("" = unset)
};

inline constexpr double nodata_value = -9999;

/// Writes a GeoTIFF of field values at the pixel centres (Float64, nodata -9999 where NaN).
inline void write_raster(const std::filesystem::path& file, const RasterGrid& g, const Field& f) {
    GDALAllRegister();
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
    GDALDataset* ds = drv->Create(file.c_str(), g.nx, g.ny, 1, GDT_Float64, nullptr);
    if (ds == nullptr) throw std::runtime_error("cannot create " + file.string());
    double geo[6] = {g.west, g.pixel_x, 0, g.north, 0, -g.pixel_y};
    ds->SetGeoTransform(geo);
    if (!g.crs.empty()) {
        OGRSpatialReference srs;
        srs.SetFromUserInput(g.crs.c_str());
        ds->SetSpatialRef(&srs);
    }
    std::vector<double> v(static_cast<std::size_t>(g.nx) * g.ny);
    bool holes = false;
    for (int r = 0; r < g.ny; ++r)
        for (int c = 0; c < g.nx; ++c) {
            const double z = f(g.west + (c + 0.5) * g.pixel_x, g.north - (r + 0.5) * g.pixel_y);
            holes = holes || !std::isfinite(z);
            v[static_cast<std::size_t>(r) * g.nx + c] = std::isfinite(z) ? z : nodata_value;
        }
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(nodata_value);
    if (!g.unit.empty()) band->SetUnitType(g.unit.c_str());
    if (band->RasterIO(GF_Write, 0, 0, g.nx, g.ny, v.data(), g.nx, g.ny, GDT_Float64, 0, 0,
                       nullptr) != CE_None)
        throw std::runtime_error("cannot write " + file.string());
    GDALClose(GDALDataset::ToHandle(ds));
}

/// Transforms points from one CRS to another (traditional GIS axis order on both).
class PointTransform {
public:
    PointTransform(const std::string& from, const std::string& to) {
        OGRSpatialReference a, b;
        a.SetFromUserInput(from.c_str());
        b.SetFromUserInput(to.c_str());
        a.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        b.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        ct_ = OGRCreateCoordinateTransformation(&a, &b);
    }
    PointTransform(const PointTransform&) = delete;
    PointTransform& operator=(const PointTransform&) = delete;
    ~PointTransform() { OGRCoordinateTransformation::DestroyCT(ct_); }
    std::array<double, 2> operator()(double x, double y) const {
        ct_->Transform(1, &x, &y);
        return {x, y};
    }

private:
    OGRCoordinateTransformation* ct_ = nullptr;
};

/// x, y in `to` of a point given in `from`.
inline std::array<double, 2> transform_point(const std::string& from, const std::string& to,
                                             double x, double y) {
    return PointTransform(from, to)(x, y);
}

inline std::string geojson_crs(const std::string& epsg_code) {
    return "\"crs\": {\"type\": \"name\", \"properties\": {\"name\": \"urn:ogc:def:crs:EPSG::" +
           epsg_code + "\"}}, ";
}

/// Coordinates at full double precision (lon/lat need ~1e-9 degrees for millimetres).
inline std::string coordinates(const Ring& ring) {
    std::ostringstream s;
    s.precision(17);
    s << "[";
    for (std::size_t k = 0; k < ring.size(); ++k)
        s << (k ? ", [" : "[") << ring[k][0] << ", " << ring[k][1] << "]";
    s << "]";
    return s.str();
}

/// A GeoJSON file with one polygon (ring closed here) or one line, in EPSG:`epsg_code`
/// (EPSG:4326 coordinates are lon, lat).
inline void write_geojson(const std::filesystem::path& file, const std::string& epsg_code,
                          Ring ring, bool polygon) {
    if (polygon) ring.push_back(ring.front());
    const std::string geometry =
        polygon ? "{\"type\": \"Polygon\", \"coordinates\": [" + coordinates(ring) + "]}"
                : "{\"type\": \"LineString\", \"coordinates\": " + coordinates(ring) + "}";
    std::ofstream(file) << "{\"type\": \"FeatureCollection\", "
                        << (epsg_code == "4326" ? "" : geojson_crs(epsg_code))
                        << "\"features\": [{\"type\": \"Feature\", \"properties\": {}, "
                           "\"geometry\": "
                        << geometry << "}]}\n";
}

/// A polygon Shapefile without its .prj (no CRS).
inline void write_shapefile_without_prj(const std::filesystem::path& file, Ring ring) {
    GDALAllRegister();
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("ESRI Shapefile");
    GDALDataset* ds = drv->Create(file.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
    OGRLayer* layer = ds->CreateLayer("outline", nullptr, wkbPolygon, nullptr);
    OGRLinearRing lr;
    for (const auto& p : ring) lr.addPoint(p[0], p[1]);
    lr.closeRings();
    OGRPolygon poly;
    poly.addRing(&lr);
    OGRFeature feature(layer->GetLayerDefn());
    feature.SetGeometry(&poly);
    if (layer->CreateFeature(&feature) != OGRERR_NONE)
        throw std::runtime_error("cannot write " + file.string());
    GDALClose(GDALDataset::ToHandle(ds));
}

/// A circle of `n` vertices.
inline Ring circle(double cx, double cy, double r, int n = 256) {
    Ring ring;
    for (int k = 0; k < n; ++k) {
        const double a = 2 * M_PI * k / n;
        ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
    }
    return ring;
}

/// Writes `dir`/case.toml: materials rock and water, then `gis` (the [gis] section and its
/// subtables), and loads it.
inline model::CaseSpec write_case(const std::filesystem::path& dir, const std::string& gis) {
    const std::filesystem::path file = dir / "case.toml";
    std::ofstream(file) << CaseText{.info = "name = \"gis_test\"\n",
                                    .numerics = "",
                                    .materials = CaseText::rock + CaseText::water,
                                    .blocks = "",
                                    .tail = gis}
                               .text();
    return io::load_case(file);
}

} // namespace frana::test::gis
