#pragma once
// Coordinate reference systems of the GIS pipeline (GDAL/PROJ stay behind this header).
#include <array>
#include <string>

namespace frana::gis {

/// The WKT of a CRS given as the user writes it ("EPSG:32633", a PROJ string or WKT).
/// Throws InputError naming `key` when GDAL/PROJ cannot interpret it.
std::string crs_to_wkt(const std::string& user_crs, const std::string& key = "crs");

/// True if the CRS is projected with metre units (what the working CRS of a case must be).
bool is_projected_metric(const std::string& user_crs);

/// The WKT of the UTM zone (WGS 84, EPSG:326zz north, 327zz south) holding lon/lat in degrees:
/// the working CRS that `crs = "auto"` selects. The exceptions of Norway and Svalbard to the
/// regular 6-degree zones are not applied.
std::string utm_wkt(double lon, double lat);

/// The EPSG code of utm_wkt(lon, lat).
int utm_epsg(double lon, double lat);

/// A short name of the CRS, e.g. "WGS 84 / UTM zone 33N".
std::string crs_name(const std::string& crs);

/// Longitude/latitude in degrees to x/y in `crs`. Throws InputError naming `key` if PROJ
/// cannot transform the point.
std::array<double, 2> lonlat_to(const std::string& crs, double lon, double lat,
                                const std::string& key);

/// Versions of the GDAL and PROJ libraries linked in, for `frana --version`.
std::string library_versions();

} // namespace frana::gis
