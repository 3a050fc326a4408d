#pragma once
// Ownership and error handling of GDAL/OGR objects, shared by the gis/ and postprocess/
// translation units (not a public header: nothing outside those two includes GDAL).
#include <memory>
#include <string>

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>

namespace frana::gis::detail {

struct DatasetCloser {
    void operator()(GDALDataset* d) const { GDALClose(GDALDataset::ToHandle(d)); }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

struct GeometryDeleter {
    void operator()(OGRGeometry* g) const { OGRGeometryFactory::destroyGeometry(g); }
};
using Geometry = std::unique_ptr<OGRGeometry, GeometryDeleter>;

struct TransformDeleter {
    void operator()(OGRCoordinateTransformation* t) const {
        OGRCoordinateTransformation::DestroyCT(t);
    }
};
using Transform = std::unique_ptr<OGRCoordinateTransformation, TransformDeleter>;

/// Keeps GDAL from printing to stderr while alive (its last message goes into ours instead),
/// and registers the drivers on first use.
class QuietGdal {
public:
    QuietGdal();
    QuietGdal(const QuietGdal&) = delete;
    QuietGdal& operator=(const QuietGdal&) = delete;
    ~QuietGdal();
};

/// GDAL's last error message, or `fallback` if it has none.
[[nodiscard]] std::string gdal_reason(const std::string& fallback = "GDAL gave no reason");

/// A CRS from WKT (or any user input GDAL accepts), in traditional GIS axis order
/// (x = easting or longitude, y = northing or latitude) whatever the authority says.
[[nodiscard]] OGRSpatialReference srs_from(const std::string& crs);
/// WGS 84 longitude/latitude in x/y order.
[[nodiscard]] OGRSpatialReference lonlat_srs();
/// A transformation from one CRS to another; throws std::runtime_error if PROJ has none.
[[nodiscard]] Transform transform(const OGRSpatialReference& from, const OGRSpatialReference& to);
/// The WKT2 text of a CRS.
[[nodiscard]] std::string to_wkt(const OGRSpatialReference& srs);

/// Opens a raster read-only; nullptr if GDAL cannot.
[[nodiscard]] Dataset open_raster(const std::string& file);
/// Opens a vector file read-only; nullptr if GDAL cannot.
[[nodiscard]] Dataset open_vector(const std::string& file);

} // namespace frana::gis::detail
