// libFuzzer harness of the raster reader of gis/ (gis/raster.cpp): any bytes given as a DEM,
// rupture or thickness raster must either be read or give an InputError (one line naming the
// file); anything else (another exception, a crash, a sanitizer report) is a bug. The input is
// inspected as prepare_case does (CRS, vertical unit, box in a working CRS) and, when that
// succeeds, resampled onto a 3 x 3 node grid over the raster's box. A crash found here becomes a
// test in tests/unit/gis/test_gis_fuzz_regressions.cpp.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "fuzz_gis_input.hpp"
#include "gis/gdal_support.hpp"
#include "gis/raster.hpp"

namespace {

/// Rasters larger than this many pixels are inspected but not resampled: warping reads the
/// whole raster for a grid that spans it, which measures memory, not the reader.
constexpr double max_resampled_pixels = 1 << 20;

const std::string& working_crs() {
    static const std::string wkt = [] {
        const frana::gis::detail::QuietGdal quiet;
        return frana::gis::detail::to_wkt(frana::gis::detail::srs_from("EPSG:32633"));
    }();
    return wkt;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& target = working_crs();
    const frana::fuzz::InputFile input(data, size, "in.tif");
    const frana::gis::Source src{"/nonexistent/fuzz.toml", "gis.dem", input.path()};
    try {
        const frana::gis::RasterInfo info = frana::gis::inspect_raster(src, target);
        const auto& box = info.inner_box;
        const double wx = box[2] - box[0], wy = box[3] - box[1];
        if (static_cast<double>(info.width) * static_cast<double>(info.height) <=
                max_resampled_pixels &&
            std::isfinite(box[0]) && std::isfinite(box[1]) && std::isfinite(wx) &&
            std::isfinite(wy) && wx > 0 && wy > 0) {
            frana::gis::NodeGrid grid;
            grid.crs_wkt = target;
            grid.h = 0.5 * std::min(wx, wy);
            grid.x0 = box[0];
            grid.y0 = box[1];
            grid.nx = grid.ny = 3;
            static_cast<void>(frana::gis::resample(src, grid));
        }
    } catch (const frana::InputError&) {
        // the expected answer to bad input
    }
    return 0;
}
