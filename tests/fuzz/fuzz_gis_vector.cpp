// libFuzzer harness of the vector reader of gis/ (gis/vector.cpp): any bytes given as a polygon
// or line file (release outline, area of interest, wall, observation) must either be read or
// give an InputError (one line naming the file); anything else (another exception, a crash, a
// sanitizer report) is a bug. The input goes through each entry point as prepare_case uses
// them: the lines and rings in a working CRS, the centre in longitude/latitude, the polygons'
// box, and the footprint rasterized (lines buffered) onto an 8 x 8 node grid over the shapes. A
// crash found here becomes a test in tests/unit/gis/test_gis_fuzz_regressions.cpp.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "fuzz_gis_input.hpp"
#include "gis/gdal_support.hpp"
#include "gis/vector.hpp"

namespace {

const std::string& working_crs() {
    static const std::string wkt = [] {
        const frana::gis::detail::QuietGdal quiet;
        return frana::gis::detail::to_wkt(frana::gis::detail::srs_from("EPSG:32633"));
    }();
    return wkt;
}

template <class F>
void expect_input_error_or_result(F&& read) {
    try {
        read();
    } catch (const frana::InputError&) {
        // the expected answer to bad input
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace frana::gis;
    const std::string& target = working_crs();
    const frana::fuzz::InputFile input(data, size, "in.geojson");
    const Source src{"/nonexistent/fuzz.toml", "gis.wall[1].file", input.path()};
    double xmin = HUGE_VAL, ymin = HUGE_VAL, xmax = -HUGE_VAL, ymax = -HUGE_VAL;
    expect_input_error_or_result([&] {
        for (const auto& path : read_paths(src, target, Shape::lines_or_polygons))
            for (const auto& [x, y] : path) {
                xmin = std::min(xmin, x), ymin = std::min(ymin, y);
                xmax = std::max(xmax, x), ymax = std::max(ymax, y);
            }
    });
    expect_input_error_or_result([&] { static_cast<void>(centre_lonlat(src)); });
    expect_input_error_or_result([&] { static_cast<void>(polygon_envelope(src, target)); });
    expect_input_error_or_result([&] {
        const double wx = xmax - xmin, wy = ymax - ymin;
        const bool box = std::isfinite(wx) && std::isfinite(wy) && std::max(wx, wy) > 0;
        NodeGrid grid;
        grid.crs_wkt = target;
        grid.nx = grid.ny = 8;
        grid.h = box ? std::max(wx, wy) / (grid.nx - 1) : 1.0;
        grid.x0 = box ? xmin : 0.0;
        grid.y0 = box ? ymin : 0.0;
        static_cast<void>(rasterize(src, grid, Shape::lines_or_polygons, grid.h));
    });
    return 0;
}
