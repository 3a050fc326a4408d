#pragma once
// Rasters (any format GDAL reads) resampled to the node grid. Errors are InputError lines
// "CASE: KEY: FILE: problem (expected ...)" with KEY the case key that named the file.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "gis/NodeGrid.hpp"

namespace frana::gis {

/// Where a file comes from, for messages: the case file and the key that named it.
struct Source {
    std::string case_file;
    std::string key;
    std::filesystem::path file;
};

/// What a raster says about itself.
struct RasterInfo {
    std::string crs_wkt;
    index_t width = 0, height = 0;
    /// The largest box in `target` CRS inside the footprint of the raster's pixel centres, as
    /// xmin, ymin, xmax, ymax
    /// (filled by inspect_raster when a target is given).
    std::array<double, 4> inner_box{0, 0, 0, 0};
    std::array<double, 2> centre_lonlat{0, 0};
};

/// Opens the raster and checks it: readable, one band at least, a CRS, metres as the vertical
/// unit (the band's unit type and a compound CRS's vertical axis). `target_wkt` (optional) is
/// the working CRS for RasterInfo::inner_box.
[[nodiscard]] RasterInfo inspect_raster(const Source& src, const std::string& target_wkt = {});

/// The raster's first band on the node grid: reprojected with exact transformations (no
/// approximation), resampled bilinearly, scale and offset applied; NaN where the raster has no
/// data (nodata, or outside its extent).
[[nodiscard]] std::vector<real> resample(const Source& src, const NodeGrid& grid);

/// Writes `values` (row j northwards, i + j nx, NaN = nodata) as a single-band Float64 GeoTIFF
/// whose pixel centres are the grid's nodes (not atomically: pass the temporary path of an
/// io::write_atomically call for that). Throws InputError "FILE: cannot write (REASON)".
void write_geotiff(const std::filesystem::path& file, const NodeGrid& grid,
                   const std::vector<real>& values);

} // namespace frana::gis
