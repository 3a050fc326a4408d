// [gis] of the case file: a case built from a DEM and GIS files by `frana prepare`.
#include "io/case_toml_sections.hpp"

#include <array>
#include <cmath>
#include <string>

#include <fmt/format.h>

namespace frana::io::case_toml {

namespace {

/// The entry's `name`, or KIND[NUMBER] if it has none.
std::string read_entry_name(const Table& t, std::string_view kind, std::size_t number) {
    return t.has("name") ? t.required_name("name") : fmt::format("{}[{}]", kind, number);
}

model::GisRelease read_gis_release(const Table& t, const model::MaterialTable& materials,
                                   const std::filesystem::path& folder, std::size_t number) {
    using Kind = model::GisRelease::Kind;
    t.allow_only({"name", "material", "rupture", "thickness", "polygon", "depth"});
    model::GisRelease r;
    r.name = read_entry_name(t, "release", number);
    r.material = read_material_name(t, materials);
    const std::string_view kind = t.one_of({"rupture", "thickness", "polygon"}, "body geometry");
    r.kind = kind == "rupture"     ? Kind::rupture
             : kind == "thickness" ? Kind::thickness
                                   : Kind::polygon;
    if (r.kind != Kind::polygon) {
        r.raster = read_path(t, kind, folder);
        if (t.has("depth"))
            t.fail("depth", fmt::format("does not apply to a body given by {}", kind),
                   "depth only with polygon");
        return r;
    }
    r.polygon = read_path(t, "polygon", folder);
    const std::string valid = "a depth in m (a number > 0) or a raster file of it";
    const toml::node& depth = t.required("depth", valid);
    if (depth.is_string())
        r.depth_raster = read_path(t, "depth", folder);
    else
        r.depth = t.reader().number(depth, t.key("depth"), positive);
    return r;
}

model::GisReservoir read_gis_reservoir(const Table& t, const model::MaterialTable& materials,
                                       const std::filesystem::path& folder, std::size_t number) {
    t.allow_only({"name", "material", "level", "seed", "seed_lonlat", "polygon"});
    model::GisReservoir r;
    r.name = read_entry_name(t, "reservoir", number);
    r.material = read_material_name(t, materials);
    r.level = t.required_number("level", finite);
    const std::string_view from = t.one_of({"seed", "seed_lonlat", "polygon"}, "seed");
    if (from == "seed") r.seed = read_point(t, "seed");
    if (from == "seed_lonlat") {
        r.seed_lonlat = read_point(t, "seed_lonlat");
        const auto [lon, lat] = *r.seed_lonlat;
        if (std::abs(lon) > 180 || std::abs(lat) > 90)
            t.fail("seed_lonlat", fmt::format("[{}, {}] is not a longitude, latitude", lon, lat),
                   "[lon, lat] in degrees, lon in [-180, 180], lat in [-90, 90]");
    }
    if (from == "polygon") r.polygon = read_path(t, "polygon", folder);
    return r;
}

model::GisWall read_gis_wall(const Table& t, const std::filesystem::path& folder) {
    t.allow_only({"file", "crest", "thickness", "slip"});
    model::GisWall w;
    w.file = read_path(t, "file", folder);
    w.crest = t.required_number("crest", finite);
    t.read("thickness", positive, w.thickness);
    t.read("slip", w.slip);
    return w;
}

model::GisObservations read_gis_observations(const Table& t, const std::filesystem::path& folder) {
    static constexpr std::string_view figures[] = {"runout_length", "max_runup_elevation",
                                                   "deposit_area", "duration"};
    t.allow_only({"trimline", "deposit", "source", "runout_length", "max_runup_elevation",
                  "deposit_area", "duration"});
    model::GisObservations o;
    if (t.has("trimline")) o.trimline = read_path(t, "trimline", folder);
    if (t.has("deposit")) o.deposit = read_path(t, "deposit", folder);
    t.read("source", o.source);
    for (std::string_view k : figures)
        if (t.has(k))
            o.figures.emplace_back(
                std::string(k),
                t.required_number(k, k == "max_runup_elevation" ? finite : non_negative));
    return o;
}

} // namespace

/// `spacing` is the case's node spacing: gis.spacing, or the chosen resolution's when gis.spacing
/// is left out (gis_spacing).
model::GisSpec read_gis(const Table& t, const model::MaterialTable& materials,
                        const std::filesystem::path& folder, real spacing) {
    t.allow_only({"dem", "crs", "aoi", "spacing", "release", "reservoir", "wall", "observations"});
    model::GisSpec g;
    g.dem = read_path(t, "dem", folder);
    t.read("crs", g.crs);
    if (g.crs.empty()) t.fail("crs", "is empty", "\"auto\" or a CRS such as \"EPSG:32633\"");
    g.spacing = spacing;
    if (const toml::node* aoi = t.get("aoi")) {
        if (aoi->is_string()) {
            g.aoi_polygon = read_path(t, "aoi", folder);
        } else {
            const std::string valid = "[xmin, ymin, xmax, ymax] in the working CRS with xmin < "
                                      "xmax, ymin < ymax, or a polygon file";
            const auto box = t.reader().vector<4>(*aoi, t.key("aoi"), valid);
            if (!(box[0] < box[2] && box[1] < box[3]))
                t.fail("aoi", "the minimum is not below the maximum on every axis", valid);
            if (box[2] - box[0] < 2 * g.spacing || box[3] - box[1] < 2 * g.spacing)
                t.fail("aoi", "is smaller than 2 node spacings across", valid);
            if (g.crs == "auto")
                t.fail("aoi", "a box needs an explicit working CRS (gis.crs is \"auto\")",
                       "gis.crs = \"EPSG:...\", or aoi as a polygon file");
            g.aoi_box = std::array<real, 4>{box[0], box[1], box[2], box[3]};
        }
    }
    const std::vector<Table> releases = t.entries("release");
    for (std::size_t i = 0; i < releases.size(); ++i)
        g.releases.push_back(read_gis_release(releases[i], materials, folder, i + 1));
    const std::vector<Table> reservoirs = t.entries("reservoir");
    for (std::size_t i = 0; i < reservoirs.size(); ++i)
        g.reservoirs.push_back(read_gis_reservoir(reservoirs[i], materials, folder, i + 1));
    for (const Table& w : t.entries("wall")) g.walls.push_back(read_gis_wall(w, folder));
    if (const auto o = t.optional_sub("observations"))
        g.observations = read_gis_observations(*o, folder);
    return g;
}

/// [gis] spacing is the case's node spacing: [numerics] spacing may then be left out, and if it
/// is given it must be the same. It may be left out itself when every resolution gives the
/// spacing (0 is returned then).
real gis_spacing(const Table& top, const Resolutions& res) {
    if (!top.has("gis")) return 0;
    const Table gis = top.sub("gis");
    if (!gis.has("spacing") && res.all_give_spacing()) return 0;
    return gis.required_number("spacing", positive);
}

/// The material a [[gis.reservoir]] fills is water, with or without `water = true`; an
/// explicit `water = false` on it contradicts the reservoir.
void mark_reservoir_water(const Table& top, const model::GisSpec& gis,
                          model::MaterialTable& materials) {
    const std::vector<Table> entries = top.entries("material");
    const std::vector<Table> reservoirs = top.sub("gis").entries("reservoir");
    for (std::size_t r = 0; r < gis.reservoirs.size(); ++r) {
        const index_t m = gis.reservoirs[r].material;
        const Table& material = entries[static_cast<std::size_t>(m)];
        if (material.has("water") && !materials[m].water)
            reservoirs[r].fail("material",
                               fmt::format("material \"{}\" fills a reservoir, but {} is false",
                                           materials[m].name, material.key("water")),
                               fmt::format("water = true (or no water key) on {}, or another "
                                           "material for the reservoir",
                                           material.path()));
        materials.set_water(m, true);
    }
}

} // namespace frana::io::case_toml
