#include "gis/gdal_support.hpp"

#include <mutex>
#include <stdexcept>

#include <cpl_conv.h>

namespace frana::gis::detail {

QuietGdal::QuietGdal() {
    static std::once_flag registered;
    std::call_once(registered, [] { GDALAllRegister(); });
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
}

QuietGdal::~QuietGdal() {
    CPLPopErrorHandler();
}

std::string gdal_reason(const std::string& fallback) {
    const char* msg = CPLGetLastErrorMsg();
    std::string reason = msg != nullptr && *msg != '\0' ? msg : fallback;
    for (char& c : reason)
        if (c == '\n' || c == '\r') c = ' ';
    return reason;
}

OGRSpatialReference srs_from(const std::string& crs) {
    OGRSpatialReference srs;
    if (srs.SetFromUserInput(crs.c_str()) != OGRERR_NONE)
        throw std::runtime_error("not a coordinate reference system: " + crs);
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    return srs;
}

OGRSpatialReference lonlat_srs() {
    OGRSpatialReference srs;
    srs.importFromEPSG(4326);
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    return srs;
}

Transform transform(const OGRSpatialReference& from, const OGRSpatialReference& to) {
    Transform t(OGRCreateCoordinateTransformation(&from, &to));
    if (!t) throw std::runtime_error("no coordinate transformation: " + gdal_reason());
    return t;
}

std::string to_wkt(const OGRSpatialReference& srs) {
    char* wkt = nullptr;
    const char* options[] = {"FORMAT=WKT2_2018", nullptr};
    srs.exportToWkt(&wkt, options);
    std::string out = wkt != nullptr ? wkt : "";
    CPLFree(wkt);
    return out;
}

Dataset open_raster(const std::string& file) {
    return Dataset(GDALDataset::Open(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
}

Dataset open_vector(const std::string& file) {
    return Dataset(GDALDataset::Open(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
}

} // namespace frana::gis::detail
