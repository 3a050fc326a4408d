#include "gis/bodies.hpp"

#include <algorithm>
#include <cmath>

#include "gis/crs.hpp"
#include "gis/prepare.hpp"
#include "gis/vector.hpp"

namespace frana::gis::pipeline {

namespace {

/// A release's thickness on the grid before the checks, and where it is defined: footprint 1
/// = part of the body, 2 = a rupture above the DEM by more than the tolerance, 0 = outside.
struct BodyDepth {
    std::vector<real> t;
    std::vector<char> footprint;
    std::string key; ///< the key of the file that gave t
    std::filesystem::path file;
};

BodyDepth raster_depth(const Context& c, const NodeGrid& grid, const std::vector<real>& terrain,
                       const std::vector<char>& aoi, std::size_t r) {
    const model::GisRelease& rel = c.gis().releases[r];
    const bool rupture = rel.kind == model::GisRelease::Kind::rupture;
    BodyDepth d{std::vector<real>(grid.size(), 0.0), std::vector<char>(grid.size(), 0),
                fmt::format("gis.release[{}].{}", r + 1, rupture ? "rupture" : "thickness"),
                rel.raster};
    const std::vector<real> v = resample(c.source(d.key, d.file), grid);
    for (std::size_t n = 0; n < grid.size(); ++n) {
        if (!std::isfinite(v[n]) || aoi[n] == 0) continue;
        d.t[n] = rupture ? terrain[n] - v[n] : v[n];
        // A rupture equal to the DEM marks no body; NaN (no DEM) stays in it, to be reported.
        d.footprint[n] = rupture ? (!(d.t[n] <= 0) ? 1 : 0) : (v[n] > 0 ? 1 : 0);
        if (rupture && d.t[n] < -rupture_above_tolerance) d.footprint[n] = 2;
    }
    if (!rupture)
        if (const auto at = where(grid, [&](std::size_t n) { return d.t[n] < 0; }))
            c.fail(d.key, fmt::format("{}: the thickness is negative {}", d.file.string(), *at),
                   "a depth >= 0 below the DEM");
    return d;
}

BodyDepth polygon_depth(const Context& c, const NodeGrid& grid, const std::vector<char>& aoi,
                        std::size_t r) {
    const model::GisRelease& rel = c.gis().releases[r];
    const std::string key = fmt::format("gis.release[{}]", r + 1);
    BodyDepth d{std::vector<real>(grid.size(), 0.0), std::vector<char>(grid.size(), 0),
                key + ".depth", rel.depth_raster};
    const auto mask = rasterize(c.source(key + ".polygon", rel.polygon), grid, Shape::polygons);
    std::vector<real> depth;
    if (!rel.depth_raster.empty()) depth = resample(c.source(d.key, d.file), grid);
    for (std::size_t n = 0; n < grid.size(); ++n) {
        if (mask[n] == 0 || aoi[n] == 0) continue;
        d.footprint[n] = 1;
        d.t[n] = depth.empty() ? rel.depth : depth[n];
    }
    if (depth.empty()) return d;
    const auto inside = [&](std::size_t n) { return d.footprint[n] != 0; };
    if (const auto at =
            where(grid, [&](std::size_t n) { return inside(n) && !std::isfinite(depth[n]); }))
        c.fail(d.key, fmt::format("{}: no data under {} {}", d.file.string(), rel.name, *at),
               "a depth raster covering the polygon");
    if (const auto at = where(grid, [&](std::size_t n) { return inside(n) && depth[n] < 0; }))
        c.fail(d.key, fmt::format("{}: the depth is negative {}", d.file.string(), *at),
               "a depth >= 0 below the DEM");
    return d;
}

/// The rupture surface above the DEM is an error naming the nodes and the worst one.
void check_rupture_below_dem(const Context& c, const NodeGrid& grid, const BodyDepth& d) {
    const auto above = [&](std::size_t n) { return d.footprint[n] == 2; };
    const auto at = where(grid, above);
    if (!at) return;
    std::size_t worst = 0;
    for (std::size_t n = 0; n < grid.size(); ++n)
        if (above(n) && (!above(worst) || d.t[n] < d.t[worst])) worst = n;
    const auto i = static_cast<index_t>(worst % static_cast<std::size_t>(grid.nx));
    const auto j = static_cast<index_t>(worst / static_cast<std::size_t>(grid.nx));
    c.fail(d.key,
           fmt::format("{}: the rupture surface is above the DEM {}; by up to {:.2f} m at x = "
                       "{:.1f}, y = {:.1f}",
                       d.file.string(), *at, -d.t[worst], grid.x(i), grid.y(j)),
           fmt::format("a rupture surface at or below the DEM (within {} m)",
                       rupture_above_tolerance));
}

} // namespace

std::vector<real> release_thickness(const Context& c, const NodeGrid& grid,
                                    const std::vector<real>& terrain, const std::vector<char>& aoi,
                                    std::size_t r) {
    const model::GisRelease& rel = c.gis().releases[r];
    BodyDepth d = rel.kind == model::GisRelease::Kind::polygon
                      ? polygon_depth(c, grid, aoi, r)
                      : raster_depth(c, grid, terrain, aoi, r);
    if (const auto at = where(
            grid, [&](std::size_t n) { return d.footprint[n] != 0 && !std::isfinite(terrain[n]); }))
        c.fail("gis.dem",
               fmt::format("{}: no data under {} {}", c.gis().dem.string(), rel.name, *at),
               "a DEM without nodata holes under the releases");
    if (rel.kind == model::GisRelease::Kind::rupture) check_rupture_below_dem(c, grid, d);
    bool any = false;
    for (std::size_t n = 0; n < grid.size(); ++n) {
        if (!(d.t[n] > 0) || d.footprint[n] == 0) d.t[n] = 0;
        any = any || d.t[n] > 0;
    }
    if (!any)
        c.fail(fmt::format("gis.release[{}]", r + 1),
               fmt::format("{} has no thickness inside the area of interest", rel.name),
               "a body with depth > 0 below the DEM within gis.aoi");
    return std::move(d.t);
}

std::vector<WallFootprint> wall_footprints(const Context& c, const NodeGrid& grid) {
    std::vector<WallFootprint> out;
    for (std::size_t w = 0; w < c.gis().walls.size(); ++w) {
        const model::GisWall& wall = c.gis().walls[w];
        const Source src = c.source(fmt::format("gis.wall[{}].file", w + 1), wall.file);
        out.push_back({rasterize(src, grid, Shape::lines_or_polygons, wall.thickness), wall.crest});
        if (std::none_of(out.back().cells.begin(), out.back().cells.end(),
                         [](char v) { return v != 0; }))
            c.fail(src.key,
                   fmt::format("{}: the wall covers no node of the area of interest",
                               wall.file.string()),
                   "a wall inside gis.aoi, at least one node spacing wide");
    }
    return out;
}

namespace {

/// Seeds of a reservoir's flood fill: its seed node, or the nodes of its polygon.
std::vector<std::size_t> reservoir_seeds(const Context& c, const NodeGrid& grid,
                                         const std::vector<char>& aoi, std::size_t r) {
    const model::GisReservoir& res = c.gis().reservoirs[r];
    const std::string key = fmt::format("gis.reservoir[{}]", r + 1);
    if (!res.polygon.empty()) {
        const auto mask = rasterize(c.source(key + ".polygon", res.polygon), grid, Shape::polygons);
        std::vector<std::size_t> seeds;
        for (std::size_t n = 0; n < grid.size(); ++n)
            if (mask[n] != 0 && aoi[n] != 0) seeds.push_back(n);
        if (seeds.empty())
            c.fail(key + ".polygon",
                   fmt::format("{}: covers no node of the area of interest", res.polygon.string()),
                   "a polygon inside gis.aoi");
        return seeds;
    }
    std::array<real, 2> p{};
    std::string seed_key = key + ".seed";
    if (res.seed) {
        p = *res.seed;
    } else {
        seed_key = key + ".seed_lonlat";
        try {
            p = lonlat_to(grid.crs_wkt, (*res.seed_lonlat)[0], (*res.seed_lonlat)[1], seed_key);
        } catch (const InputError& e) {
            throw InputError(c.case_file() + ": " + e.what());
        }
    }
    const auto i = static_cast<long>(std::lround((p[0] - grid.x0) / grid.h));
    const auto j = static_cast<long>(std::lround((p[1] - grid.y0) / grid.h));
    if (i < 0 || j < 0 || i >= grid.nx || j >= grid.ny ||
        aoi[grid.at(static_cast<index_t>(i), static_cast<index_t>(j))] == 0)
        c.fail(seed_key,
               fmt::format("the seed ({:.1f}, {:.1f}) lies outside the area of interest {}", p[0],
                           p[1], box_text({grid.x0, grid.y0, grid.x_max(), grid.y_max()})),
               "a point inside gis.aoi, in the working CRS (or seed_lonlat in degrees)");
    return {grid.at(static_cast<index_t>(i), static_cast<index_t>(j))};
}

} // namespace

Basin reservoir_basin(const Context& c, const NodeGrid& grid, const std::vector<real>& ground,
                      const std::vector<char>& aoi, std::size_t r) {
    const model::GisReservoir& res = c.gis().reservoirs[r];
    const std::string key = fmt::format("gis.reservoir[{}].level", r + 1);
    const std::vector<std::size_t> seeds = reservoir_seeds(c, grid, aoi, r);
    Basin basin = flood_below(grid, ground, res.level, seeds);
    if (basin.nodes == 0) {
        real lowest = HUGE_VAL;
        std::size_t at = seeds.front();
        for (std::size_t s : seeds)
            if (ground[s] < lowest) {
                lowest = ground[s];
                at = s;
            }
        const auto i = static_cast<index_t>(at % static_cast<std::size_t>(grid.nx));
        const auto j = static_cast<index_t>(at / static_cast<std::size_t>(grid.nx));
        c.fail(key,
               fmt::format("{} m is below the whole basin of {}: the terrain at the {} is at "
                           "{:.2f} m (x = {:.1f}, y = {:.1f})",
                           res.level, res.name, seeds.size() == 1 ? "seed" : "lowest polygon node",
                           lowest, grid.x(i), grid.y(j)),
               fmt::format("a level above {:.2f} m", lowest));
    }
    return basin;
}

} // namespace frana::gis::pipeline
