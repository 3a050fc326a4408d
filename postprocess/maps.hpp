#pragma once
// PNG maps and plots readable without a GIS: gnuplot (pngcairo terminal) draws a colour image
// composed here (the result in viridis over a GDAL hillshade of the terrain), the simulated and
// observed lines and polygons, a colour bar with units, a scale bar, a north arrow and a title.
// gnuplot runs as a child process; where it is missing, the maps are skipped (maps_available).
#include <filesystem>
#include <string>
#include <vector>

#include "postprocess/geometry.hpp"
#include "postprocess/writers.hpp"

namespace frana::post {

/// Why PNGs cannot be drawn here (no gnuplot on PATH, or one without the pngcairo terminal);
/// empty if they can.
[[nodiscard]] std::string maps_unavailable();

/// The terrain's hillshade, 1..255 (GDALDEMProcessing "hillshade", azimuth 315, altitude 45,
/// edges computed), NaN without terrain.
[[nodiscard]] Raster hillshade(const Raster& terrain);

/// The colour of t in [0, 1] on the viridis map (NaN: none), RGB 0..255.
[[nodiscard]] std::array<unsigned char, 3> viridis(double t);

struct MapLine {
    Lines lines;
    std::string label;
    std::string colour; ///< "#rrggbb"
    bool dashed = false;
};

struct Map {
    std::filesystem::path png;
    std::string title;    ///< e.g. "vajont: max flow height, rock"
    std::string subtitle; ///< e.g. "t = 60 s, EPSG:32633"
    std::string unit;     ///< the colour bar's label
    Raster value;         ///< NaN: no colour (the hillshade shows)
    Raster shade;         ///< hillshade() of the terrain, same grid
    Georeference geo;
    std::vector<MapLine> overlays;
};

/// Draws the map into `png` (written atomically), using `work` for temporary data files.
/// Throws std::runtime_error with gnuplot's message if it fails.
void render_map(const Map& map, const std::filesystem::path& work);

/// Draws the maps with one gnuplot process (each PNG written atomically); if that fails, one
/// at a time. Returns "FILE (REASON)" for each map that could not be drawn.
std::vector<std::string> render_maps(const std::vector<Map>& maps,
                                     const std::filesystem::path& work);

/// Plots of OUT/probes.csv: one PNG per probe (its column, or its .x/.y/.z columns together)
/// against time, named probe_NAME.png in `folder`. Returns the files written.
std::vector<std::filesystem::path> render_probes(const std::filesystem::path& probes_csv,
                                                 const std::filesystem::path& folder,
                                                 const std::string& case_name,
                                                 const std::filesystem::path& work);

/// The run-up profile of runup_profile.csv (`lines` lines): elevation above still water against
/// distance along each line.
void render_profile(const std::filesystem::path& png, const std::filesystem::path& csv, int lines,
                    const std::string& title, const std::filesystem::path& work);

} // namespace frana::post
