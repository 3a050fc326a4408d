#include "gis/crs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <cpl_conv.h>
#include <gdal_version.h>
#include <ogr_spatialref.h>
#include <proj.h>

#include <fmt/format.h>

#include "core/error.hpp"
#include "gis/gdal_support.hpp"

namespace frana::gis {

namespace {
OGRSpatialReference parse(const std::string& user_crs, const std::string& key) {
    OGRSpatialReference srs;
    if (user_crs.empty() || srs.SetFromUserInput(user_crs.c_str()) != OGRERR_NONE)
        throw_input_error("", key,
                          fmt::format("'{}' is not a coordinate reference system", user_crs),
                          "an EPSG code such as \"EPSG:32633\", a PROJ string or WKT");
    return srs;
}
} // namespace

std::string crs_to_wkt(const std::string& user_crs, const std::string& key) {
    OGRSpatialReference srs = parse(user_crs, key);
    char* wkt = nullptr;
    const char* options[] = {"FORMAT=WKT2_2018", nullptr};
    srs.exportToWkt(&wkt, options);
    std::string out = wkt ? wkt : "";
    CPLFree(wkt);
    return out;
}

bool is_projected_metric(const std::string& user_crs) {
    OGRSpatialReference srs = parse(user_crs, "crs");
    return srs.IsProjected() && srs.GetLinearUnits() == 1.0;
}

int utm_epsg(double lon, double lat) {
    const int zone = std::clamp(static_cast<int>(std::floor((lon + 180.0) / 6.0)) + 1, 1, 60);
    return (lat >= 0 ? 32600 : 32700) + zone;
}

std::string utm_wkt(double lon, double lat) {
    return crs_to_wkt(fmt::format("EPSG:{}", utm_epsg(lon, lat)));
}

std::string crs_name(const std::string& crs) {
    const OGRSpatialReference srs = parse(crs, "crs");
    const char* name = srs.GetName();
    return name != nullptr ? name : "unnamed CRS";
}

std::array<double, 2> lonlat_to(const std::string& crs, double lon, double lat,
                                const std::string& key) {
    const detail::QuietGdal quiet;
    std::array<double, 2> p{lon, lat};
    try {
        const detail::Transform ct = detail::transform(detail::lonlat_srs(), detail::srs_from(crs));
        if (ct->Transform(1, &p[0], &p[1])) return p;
    } catch (const std::runtime_error&) {
    }
    throw_input_error(
        "", key, fmt::format("cannot transform lon/lat ({}, {}) to the working CRS", lon, lat));
}

std::string library_versions() {
    const PJ_INFO info = proj_info();
    return fmt::format("GDAL {}, PROJ {}", GDAL_RELEASE_NAME, info.version);
}

} // namespace frana::gis
