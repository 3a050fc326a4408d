#include "gis/raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>
#include <gdal_utils.h>

#include "core/error.hpp"
#include "gis/gdal_support.hpp"

namespace frana::gis {

using detail::Dataset;

namespace {

constexpr real nan = std::numeric_limits<real>::quiet_NaN();
/// Points sampled along each edge of a raster's footprint when it is reprojected.
constexpr int edge_samples = 33;

[[noreturn]] void fail(const Source& src, const std::string& problem,
                       const std::string& valid = {}) {
    throw_input_error(src.case_file, src.key, fmt::format("{}: {}", src.file.string(), problem),
                      valid);
}

Dataset open_checked(const Source& src) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(src.file, ec))
        fail(src, "cannot read (no such file)", "an existing raster file");
    Dataset ds = detail::open_raster(src.file.string());
    if (!ds)
        fail(src, fmt::format("cannot read as a raster ({})", detail::gdal_reason()),
             "a raster GDAL reads (GeoTIFF, ESRI ASCII grid, ...)");
    if (ds->GetRasterCount() < 1) fail(src, "has no raster band", "a raster with one band");
    return ds;
}

bool is_metre(std::string unit) {
    std::transform(unit.begin(), unit.end(), unit.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return unit.empty() || unit == "m" || unit == "metre" || unit == "meter" || unit == "metres" ||
           unit == "meters";
}

/// The raster's CRS, checked; its vertical unit must be metres.
const OGRSpatialReference& checked_srs(const Source& src, GDALDataset& ds) {
    const OGRSpatialReference* srs = ds.GetSpatialRef();
    if (srs == nullptr || srs->IsEmpty())
        fail(src, "has no CRS",
             "a georeferenced raster: a GeoTIFF with its CRS, or an ASCII grid with a .prj");
    double geo[6];
    if (ds.GetGeoTransform(geo) != CE_None)
        fail(src, "has no georeferencing (no geotransform)", "a georeferenced raster");
    const char* unit = ds.GetRasterBand(1)->GetUnitType();
    if (!is_metre(unit != nullptr ? unit : ""))
        fail(src, fmt::format("elevations are in \"{}\"", unit),
             "metres (convert the raster, or set its unit type to \"m\")");
    if (srs->IsCompound() || srs->IsVertical()) {
        const char* name = nullptr;
        const double factor = srs->GetTargetLinearUnits("VERT_CS", &name);
        if (std::abs(factor - 1.0) > 1e-9)
            fail(src, fmt::format("its vertical CRS is in \"{}\"", name ? name : "?"),
                 "a vertical unit of metres");
    }
    return *srs;
}

/// Georeferenced position of pixel coordinates (u, v) (column, row; pixel corners integral).
std::array<double, 2> geo_at(const double geo[6], double u, double v) {
    return {geo[0] + u * geo[1] + v * geo[2], geo[3] + u * geo[4] + v * geo[5]};
}

/// The largest axis-aligned box in `target` inside the footprint of the raster's pixel centres
/// (where bilinear resampling has data on every side), for a raster whose orientation in
/// `target` stays within 45 degrees of north-up (any CRS of the same area keeps it so).
std::array<double, 4> inner_box(GDALDataset& ds, const OGRSpatialReference& srs,
                                const std::string& target_wkt) {
    double geo[6];
    ds.GetGeoTransform(geo);
    const double w = ds.GetRasterXSize(), hgt = ds.GetRasterYSize();
    OGRSpatialReference from = srs;
    from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    const detail::Transform ct = detail::transform(from, detail::srs_from(target_wkt));
    // Points along the four edges through the outer pixel centres, reprojected; `vertical`
    // says whether the edge runs along the raster's columns (a west or east edge).
    struct EdgePoint {
        std::array<double, 2> p;
        bool vertical;
    };
    std::vector<EdgePoint> points;
    const double lo = 0.5;
    for (const auto& [u0, v0, du, dv] : std::array<std::array<double, 4>, 4>{
             {{lo, lo, 0, 1}, {w - lo, lo, 0, 1}, {lo, hgt - lo, 1, 0}, {lo, lo, 1, 0}}}) {
        const double len = du > 0 ? w - 2 * lo : hgt - 2 * lo;
        for (int k = 0; k < edge_samples; ++k) {
            const double s = len * k / (edge_samples - 1);
            auto p = geo_at(geo, u0 + s * du, v0 + s * dv);
            if (ct->Transform(1, &p[0], &p[1])) points.push_back({p, dv > 0});
        }
    }
    double cx = 0, cy = 0;
    for (const auto& e : points) {
        cx += e.p[0] / static_cast<double>(points.size());
        cy += e.p[1] / static_cast<double>(points.size());
    }
    std::array<double, 4> box{-HUGE_VAL, -HUGE_VAL, HUGE_VAL, HUGE_VAL};
    for (const auto& e : points) {
        if (e.vertical && e.p[0] < cx) box[0] = std::max(box[0], e.p[0]);
        if (e.vertical && e.p[0] >= cx) box[2] = std::min(box[2], e.p[0]);
        if (!e.vertical && e.p[1] < cy) box[1] = std::max(box[1], e.p[1]);
        if (!e.vertical && e.p[1] >= cy) box[3] = std::min(box[3], e.p[1]);
    }
    return box;
}

} // namespace

RasterInfo inspect_raster(const Source& src, const std::string& target_wkt) {
    const detail::QuietGdal quiet;
    Dataset ds = open_checked(src);
    const OGRSpatialReference& srs = checked_srs(src, *ds);
    RasterInfo info;
    info.crs_wkt = detail::to_wkt(srs);
    info.width = ds->GetRasterXSize();
    info.height = ds->GetRasterYSize();
    double geo[6];
    ds->GetGeoTransform(geo);
    try {
        OGRSpatialReference from = srs;
        from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        const detail::Transform ct = detail::transform(from, detail::lonlat_srs());
        auto c = geo_at(geo, 0.5 * info.width, 0.5 * info.height);
        if (ct->Transform(1, &c[0], &c[1])) info.centre_lonlat = c;
        if (!target_wkt.empty()) info.inner_box = inner_box(*ds, srs, target_wkt);
    } catch (const std::runtime_error& e) {
        fail(src, fmt::format("cannot transform its CRS ({})", e.what()));
    }
    return info;
}

std::vector<real> resample(const Source& src, const NodeGrid& grid) {
    const detail::QuietGdal quiet;
    Dataset ds = open_checked(src);
    checked_srs(src, *ds);
    GDALRasterBand* in_band = ds->GetRasterBand(1);
    int has_scale = 0, has_offset = 0;
    double scale = in_band->GetScale(&has_scale), offset = in_band->GetOffset(&has_offset);
    if (has_scale == 0) scale = 1;
    if (has_offset == 0) offset = 0;

    // The node grid is the grid of pixel centres of the warped raster.
    const double half = 0.5 * grid.h;
    const std::vector<std::string> args = {"-of",
                                           "MEM",
                                           "-t_srs",
                                           grid.crs_wkt,
                                           "-te",
                                           fmt::format("{:.17g}", grid.x0 - half),
                                           fmt::format("{:.17g}", grid.y0 - half),
                                           fmt::format("{:.17g}", grid.x_max() + half),
                                           fmt::format("{:.17g}", grid.y_max() + half),
                                           "-ts",
                                           std::to_string(grid.nx),
                                           std::to_string(grid.ny),
                                           "-r",
                                           "bilinear",
                                           "-ot",
                                           "Float64",
                                           "-dstnodata",
                                           "nan",
                                           "-et",
                                           "0",
                                           "-wo",
                                           "XSCALE=1",
                                           "-wo",
                                           "YSCALE=1",
                                           "-wo",
                                           "INIT_DEST=NO_DATA"};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // GDALWarp warps every band of its input: give it a virtual raster of the first band only,
    // or a raster with thousands of bands (a damaged header) would take minutes.
    const char* band1_args[] = {"-of", "VRT", "-b", "1", nullptr};
    GDALTranslateOptions* band1_options =
        GDALTranslateOptionsNew(const_cast<char**>(band1_args), nullptr);
    Dataset band1(GDALDataset::FromHandle(
        GDALTranslate("", GDALDataset::ToHandle(ds.get()), band1_options, nullptr)));
    GDALTranslateOptionsFree(band1_options);
    if (!band1) fail(src, fmt::format("cannot be read ({})", detail::gdal_reason()));
    GDALWarpAppOptions* options = GDALWarpAppOptionsNew(argv.data(), nullptr);
    GDALDatasetH in = GDALDataset::ToHandle(band1.get());
    int usage_error = 0;
    Dataset out(GDALDataset::FromHandle(GDALWarp("", nullptr, 1, &in, options, &usage_error)));
    GDALWarpAppOptionsFree(options);
    if (!out) fail(src, fmt::format("cannot be reprojected ({})", detail::gdal_reason()));

    std::vector<real> rows(grid.size());
    if (out->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, grid.nx, grid.ny, rows.data(), grid.nx,
                                        grid.ny, GDT_Float64, 0, 0, nullptr) != CE_None)
        fail(src, fmt::format("cannot be read ({})", detail::gdal_reason()));
    std::vector<real> z(grid.size(), nan);
    for (index_t row = 0; row < grid.ny; ++row) {
        const index_t j = grid.ny - 1 - row; // GDAL rows run southwards, j northwards
        for (index_t i = 0; i < grid.nx; ++i) {
            const real v = rows[grid.at(i, row)];
            if (std::isfinite(v)) z[grid.at(i, j)] = v * scale + offset;
        }
    }
    return z;
}

void write_geotiff(const std::filesystem::path& file, const NodeGrid& grid,
                   const std::vector<real>& values) {
    const detail::QuietGdal quiet;
    const auto fail_write = [&] {
        throw_input_error(file.string(), "",
                          fmt::format("cannot write ({})", detail::gdal_reason()));
    };
    GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
    const char* options[] = {"COMPRESS=DEFLATE", "TILED=YES", nullptr};
    Dataset ds(
        gtiff->Create(file.c_str(), grid.nx, grid.ny, 1, GDT_Float64, const_cast<char**>(options)));
    if (!ds) fail_write();
    double geo[6] = {grid.x0 - 0.5 * grid.h, grid.h, 0, grid.y_max() + 0.5 * grid.h, 0, -grid.h};
    ds->SetGeoTransform(geo);
    ds->SetProjection(grid.crs_wkt.c_str());
    std::vector<real> rows(grid.size());
    for (index_t j = 0; j < grid.ny; ++j)
        for (index_t i = 0; i < grid.nx; ++i)
            rows[grid.at(i, grid.ny - 1 - j)] = values[grid.at(i, j)];
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(nan);
    if (band->RasterIO(GF_Write, 0, 0, grid.nx, grid.ny, rows.data(), grid.nx, grid.ny, GDT_Float64,
                       0, 0, nullptr) != CE_None)
        fail_write();
    CPLErrorReset();
    ds.reset(); // closing writes the file
    if (CPLGetLastErrorType() == CE_Failure) fail_write();
}

} // namespace frana::gis
