#include "gis/prepare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "core/Stopwatch.hpp"
#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "gis/bodies.hpp"
#include "gis/crs.hpp"
#include "gis/flood_fill.hpp"
#include "gis/nodes.hpp"
#include "gis/pipeline.hpp"
#include "gis/raster.hpp"
#include "gis/vector.hpp"
#include "model/flags.hpp"
#include "model/seeding.hpp"

namespace frana::gis {

namespace {

using namespace pipeline;

constexpr real nan = std::numeric_limits<real>::quiet_NaN();
/// Node grids beyond this many nodes are refused before any memory is taken.
constexpr double max_grid_nodes = 2e8;

// --- working CRS and node grid -----------------------------------------------------------------

std::string working_crs(const Context& c, const RasterInfo& dem) {
    const GisSpec& g = c.gis();
    if (g.crs == "auto") {
        const auto centre = g.aoi_polygon.empty()
                                ? dem.centre_lonlat
                                : centre_lonlat(c.source("gis.aoi", g.aoi_polygon));
        return utm_wkt(centre[0], centre[1]);
    }
    std::string wkt;
    try {
        wkt = crs_to_wkt(g.crs, "gis.crs");
    } catch (const InputError& e) {
        throw InputError(c.case_file() + ": " + e.what());
    }
    if (!is_projected_metric(wkt))
        c.fail("gis.crs", fmt::format("\"{}\" is not a projected CRS in metres", g.crs),
               "a projected CRS such as \"EPSG:32633\" (UTM 33N), or \"auto\"");
    return wkt;
}

NodeGrid node_grid(const Context& c, const std::string& wkt, const RasterInfo& dem) {
    const GisSpec& g = c.gis();
    const std::array<double, 4> dem_box = dem.inner_box;
    std::array<double, 4> box = dem_box;
    std::string key = "gis.dem";
    if (g.aoi_box) {
        box = *g.aoi_box;
        key = "gis.aoi";
    } else if (!g.aoi_polygon.empty()) {
        box = polygon_envelope(c.source("gis.aoi", g.aoi_polygon), wkt);
        key = "gis.aoi";
    }
    const bool overlaps =
        box[0] < dem_box[2] && box[2] > dem_box[0] && box[1] < dem_box[3] && box[3] > dem_box[1];
    if (!overlaps)
        c.fail(key,
               fmt::format("the area of interest {} lies outside the DEM {}", box_text(box),
                           g.dem.string()),
               fmt::format("an area within the DEM's extent {} in the working CRS",
                           box_text(dem_box)));
    const real h = g.spacing;
    // A small slack so that an extent of exactly k h gives k + 1 nodes despite round-off.
    const double nx = std::floor((box[2] - box[0]) / h + 1e-9) + 1;
    const double ny = std::floor((box[3] - box[1]) / h + 1e-9) + 1;
    if (nx < 2 || ny < 2)
        c.fail(
            key,
            fmt::format("the area of interest {} is narrower than 2 node spacings", box_text(box)),
            "an area at least 2 h across");
    if (nx * ny > max_grid_nodes)
        c.fail("gis.spacing",
               fmt::format("{} m gives {:.3g} nodes on the area of interest", h, nx * ny),
               fmt::format("at most {:.0e} grid nodes: a larger spacing or a smaller area",
                           max_grid_nodes));
    // The grid's rasters are read before the bodies are known: its basal nodes alone must fit.
    check_memory_budget({nx * ny * h * h, 0}, h, c.case_file(), model::spacing_key(c.spec()));
    return {wkt, box[0], box[1], h, static_cast<index_t>(nx), static_cast<index_t>(ny)};
}

/// What the stages of the pipeline hand on to each other, on the node grid.
struct Stages {
    std::vector<real> terrain;                ///< the DEM, NaN outside the AOI
    std::vector<real> sliding;                ///< the DEM minus the releases' thickness
    std::vector<std::vector<real>> thickness; ///< per release
    std::vector<WallFootprint> walls;
    std::vector<real> ground;  ///< the DEM raised to the crest on wall footprints
    std::vector<Basin> basins; ///< per reservoir
};

/// The working CRS, the node grid and the origin.
void set_up_grid(const Context& c, PreparedCase& p) {
    const Source dem_src = c.source("gis.dem", c.gis().dem);
    const std::string wkt = working_crs(c, inspect_raster(dem_src));
    p.grid = node_grid(c, wkt, inspect_raster(dem_src, wkt));
    p.crs_wkt = wkt;
    p.crs_name = crs_name(wkt);
    p.origin = {p.grid.x0, p.grid.y0, 0.0};
}

/// The DEM on the grid, within the area of interest.
void read_terrain(const Context& c, PreparedCase& p, Stages& s) {
    const NodeGrid& grid = p.grid;
    s.terrain = resample(c.source("gis.dem", c.gis().dem), grid);
    p.aoi.assign(grid.size(), 1);
    if (!c.gis().aoi_polygon.empty())
        p.aoi = rasterize(c.source("gis.aoi", c.gis().aoi_polygon), grid, Shape::polygons);
    for (std::size_t n = 0; n < grid.size(); ++n)
        if (p.aoi[n] == 0) s.terrain[n] = nan;
}

/// The releases' thickness and the sliding surface under them; then the DEM must have data on
/// the whole area of interest.
void build_releases(const Context& c, PreparedCase& p, Stages& s) {
    const NodeGrid& grid = p.grid;
    s.sliding = s.terrain;
    p.release_of_node.assign(grid.size(), -1);
    for (std::size_t r = 0; r < c.gis().releases.size(); ++r) {
        const auto& t = s.thickness.emplace_back(release_thickness(c, grid, s.terrain, p.aoi, r));
        if (const auto at =
                where(grid, [&](std::size_t n) { return t[n] > 0 && p.release_of_node[n] >= 0; }))
            c.fail(fmt::format("gis.release[{}]", r + 1),
                   fmt::format("{} overlaps an earlier release {}", c.gis().releases[r].name, *at),
                   "releases that do not overlap");
        for (std::size_t n = 0; n < grid.size(); ++n)
            if (t[n] > 0) {
                s.sliding[n] -= t[n];
                p.release_of_node[n] = static_cast<index_t>(r);
            }
    }
    if (const auto at = where(
            grid, [&](std::size_t n) { return p.aoi[n] != 0 && !std::isfinite(s.terrain[n]); }))
        c.fail("gis.dem",
               fmt::format("{}: no data in the area of interest {} (nodata, or the DEM does "
                           "not cover it)",
                           c.gis().dem.string(), *at),
               "a DEM covering the whole area of interest");
}

/// Wall footprints, then the reservoirs' basins (a wall holds water back up to its crest).
void build_walls_and_reservoirs(const Context& c, PreparedCase& p, Stages& s) {
    const NodeGrid& grid = p.grid;
    s.walls = wall_footprints(c, grid);
    s.ground = s.terrain;
    for (const auto& w : s.walls)
        for (std::size_t n = 0; n < grid.size(); ++n)
            if (w.cells[n] != 0) s.ground[n] = std::max(s.ground[n], w.crest);
    p.reservoir_of_node.assign(grid.size(), -1);
    for (std::size_t r = 0; r < c.gis().reservoirs.size(); ++r) {
        const model::GisReservoir& res = c.gis().reservoirs[r];
        const Basin& b = s.basins.emplace_back(reservoir_basin(c, grid, s.ground, p.aoi, r));
        if (const auto at = where(
                grid, [&](std::size_t n) { return b.wet[n] != 0 && p.reservoir_of_node[n] >= 0; }))
            c.fail(fmt::format("gis.reservoir[{}]", r + 1),
                   fmt::format("{} overlaps an earlier reservoir {}", res.name, *at),
                   "reservoirs in separate basins");
        if (b.reaches_edge)
            p.warnings.push_back(fmt::format("{} reaches the edge of the area of interest at "
                                             "level {} m: nothing holds the water there",
                                             res.name, res.level));
        for (std::size_t n = 0; n < grid.size(); ++n)
            if (b.wet[n] != 0) p.reservoir_of_node[n] = static_cast<index_t>(r);
    }
}

/// What the grid, the releases and the reservoirs ask of the spacing, before any node is made:
/// a basal node per grid node, a column of particles per release and reservoir cell.
NodeDemand node_demand(const Context& c, const PreparedCase& p, const Stages& s) {
    const NodeGrid& grid = p.grid;
    const double cell = grid.h * grid.h;
    NodeDemand d;
    for (std::size_t n = 0; n < grid.size(); ++n) {
        if (p.aoi[n] != 0) d.area += cell;
        for (const auto& t : s.thickness)
            if (t[n] > 0) d.volume += cell * t[n];
        for (std::size_t r = 0; r < s.basins.size(); ++r)
            if (s.basins[r].wet[n] != 0)
                d.volume += cell * std::max(0.0, c.gis().reservoirs[r].level - s.ground[n]);
    }
    return d;
}

/// Particles of the releases between the sliding surface and the DEM.
void fill_releases(const Context& c, PreparedCase& p, const Stages& s) {
    const NodeGrid& grid = p.grid;
    const auto in_wall = [&](std::size_t n) {
        return std::any_of(s.walls.begin(), s.walls.end(),
                           [&](const auto& w) { return w.cells[n] != 0; });
    };
    for (std::size_t r = 0; r < c.gis().releases.size(); ++r) {
        const model::GisRelease& rel = c.gis().releases[r];
        io::GisBody body{rel.name, c.spec().materials[rel.material].name, "release", 0, 0};
        index_t particles = 0, skipped = 0;
        for (index_t j = 0; j < grid.ny; ++j)
            for (index_t i = 0; i < grid.nx; ++i) {
                const real t = s.thickness[r][grid.at(i, j)];
                if (!(t > 0)) continue;
                body.volume_raster += grid.h * grid.h * t;
                if (in_wall(grid.at(i, j))) {
                    ++skipped;
                    continue;
                }
                particles +=
                    fill_column(p.cloud, grid, p.data.terrain, 0, false, i, j, t, rel.material, r);
            }
        if (skipped > 0)
            p.warnings.push_back(
                fmt::format("{}: {} columns under a wall left empty", rel.name, skipped));
        body.volume_particles = particles * grid.h * grid.h * grid.h;
        p.data.bodies.push_back(body);
    }
}

/// Water particles between the ground and the level of each reservoir.
void fill_reservoirs(const Context& c, PreparedCase& p, const Stages& s) {
    const NodeGrid& grid = p.grid;
    for (std::size_t r = 0; r < c.gis().reservoirs.size(); ++r) {
        const model::GisReservoir& res = c.gis().reservoirs[r];
        io::GisBody body{res.name, c.spec().materials[res.material].name, "reservoir", 0, 0};
        index_t particles = 0;
        for (index_t j = 0; j < grid.ny; ++j)
            for (index_t i = 0; i < grid.nx; ++i) {
                const std::size_t n = grid.at(i, j);
                if (s.basins[r].wet[n] == 0) continue;
                const real depth = res.level - s.ground[n];
                body.volume_raster += grid.h * grid.h * depth;
                particles += fill_column(p.cloud, grid, p.data.terrain, res.level, true, i, j,
                                         depth, res.material, c.gis().releases.size() + r);
            }
        body.volume_particles = particles * grid.h * grid.h * grid.h;
        p.data.bodies.push_back(body);
    }
}

/// The observations in local coordinates.
void read_observations(const Context& c, PreparedCase& p) {
    const model::GisObservations& obs = c.gis().observations;
    if (!obs.trimline.empty())
        p.data.observations.trimline =
            to_local(read_paths(c.source("gis.observations.trimline", obs.trimline), p.crs_wkt,
                                Shape::lines),
                     p.grid);
    if (!obs.deposit.empty())
        p.data.observations.deposit =
            to_local(read_paths(c.source("gis.observations.deposit", obs.deposit), p.crs_wkt,
                                Shape::polygons),
                     p.grid);
    p.data.observations.figures = obs.figures;
    p.data.observations.source = obs.source;
}

/// Area and elevation range of the area of interest.
void summarise(PreparedCase& p, const Stages& s) {
    std::size_t inside = 0;
    p.z_min = HUGE_VAL;
    p.z_max = -HUGE_VAL;
    for (std::size_t n = 0; n < p.grid.size(); ++n)
        if (p.aoi[n] != 0) {
            ++inside;
            p.z_min = std::min(p.z_min, s.terrain[n]);
            p.z_max = std::max(p.z_max, s.terrain[n]);
        }
    p.area = static_cast<real>(inside) * p.grid.h * p.grid.h;
}

} // namespace

PreparedCase prepare_case(const model::CaseSpec& spec) {
    if (!spec.gis) throw std::invalid_argument("prepare_case: the case has no [gis] section");
    const Context c(spec);
    PreparedCase p;
    Stages s;
    Stopwatch clock;
    const auto phase = [&](const char* name) {
        p.timings.push_back({name, clock.seconds()});
        clock.restart();
    };
    set_up_grid(c, p);
    phase("crs and grid");
    read_terrain(c, p, s);
    phase("dem");
    build_releases(c, p, s);
    phase("releases");
    build_walls_and_reservoirs(c, p, s);
    phase("walls and reservoirs");
    check_memory_budget(node_demand(c, p, s), p.grid.h, c.case_file(), model::spacing_key(spec));
    const NodeGrid& grid = p.grid;
    p.data.terrain = model::HeightField(0, 0, grid.h, grid.nx, grid.ny, s.terrain);
    p.data.sliding_surface = model::HeightField(0, 0, grid.h, grid.nx, grid.ny, s.sliding);
    add_basal_nodes(p);
    add_wall_nodes(p, s.walls);
    fill_releases(c, p, s);
    fill_reservoirs(c, p, s);
    phase("nodes");
    read_observations(c, p);
    phase("observations");
    summarise(p, s);
    return p;
}

} // namespace frana::gis
