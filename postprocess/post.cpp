#include "postprocess/post.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/envelope_h5.hpp"
#include "io/gis_h5.hpp"
#include "io/state_h5.hpp"
#include "postprocess/fields.hpp"
#include "postprocess/maps.hpp"
#include "postprocess/metrics.hpp"
#include "postprocess/writers.hpp"

namespace frana::post {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// NaN and infinities as JSON null.
json number(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}

/// What the case folder holds besides the envelope.
struct CaseInputs {
    io::EnvelopeData env;
    std::optional<io::GisData> gis;
    std::vector<Point> release; ///< initial positions of the non-water particles
    Lines trimline;
    Polygons deposit;
    std::string trimline_source, deposit_source;
    std::vector<std::pair<std::string, double>> figures;
    std::string figures_source;
    double threshold = 0;
};

Lines lines_of(const io::LocalPaths& paths) {
    Lines out;
    for (const auto& path : paths) {
        Line l;
        for (const auto& p : path) l.push_back({p[0], p[1], nan});
        if (l.size() >= 2) out.push_back(std::move(l));
    }
    return out;
}

std::vector<Ring> rings_of(const io::LocalPaths& paths) {
    std::vector<Ring> out;
    for (const auto& path : paths) {
        Ring r;
        for (const auto& p : path) r.push_back({p[0], p[1], 0});
        if (r.size() >= 3) out.push_back(std::move(r));
    }
    return out;
}

CaseInputs read_inputs(const PostOptions& o) {
    CaseInputs in;
    std::error_code ec;
    const std::string expected_folder = "the output folder of frana run, holding envelope.h5";
    if (!fs::is_directory(o.out, ec))
        throw_input_error(o.out.string(), "",
                          fs::exists(o.out, ec) ? "not a folder" : "no such folder",
                          expected_folder);
    const fs::path envelope = o.out / "envelope.h5";
    if (!fs::exists(envelope, ec))
        throw_input_error(o.out.string(), "", "has no envelope.h5", expected_folder);
    if (o.threshold && !(std::isfinite(*o.threshold) && *o.threshold > 0))
        throw_input_error("--threshold", "", fmt::format("{} is not a thickness", *o.threshold),
                          "a deposit thickness in metres > 0");
    in.env = io::read_envelope(envelope);
    const io::EnvelopeData& env = in.env;
    if (!(env.spacing > 0))
        throw_input_error(envelope.string(), "spacing",
                          fmt::format("{} is not a node spacing", env.spacing), "h > 0 m");
    in.threshold = o.threshold.value_or(default_threshold_fraction * env.spacing);

    const fs::path case_h5 = o.out / "case.h5";
    if (fs::exists(case_h5, ec)) {
        const io::State state = io::read_state(case_h5);
        std::vector<bool> water(state.header.material_names.size(), false);
        for (std::size_t m = 0; m < water.size(); ++m)
            for (std::size_t e = 0; e < env.materials.size(); ++e)
                if (env.materials[e] == state.header.material_names[m] && env.water[e] != 0)
                    water[m] = true;
        const auto& cloud = state.cloud;
        for (index_t p = 0; p < cloud.size(); ++p) {
            const index_t m = cloud.material()[static_cast<std::size_t>(p)];
            if (m >= 0 && !water[static_cast<std::size_t>(m)]) {
                const Vec3& x = cloud.position()[static_cast<std::size_t>(p)];
                in.release.push_back({x.x(), x.y(), x.z()});
            }
        }
        if (env.grid) in.gis = io::read_gis_data(case_h5);
    }

    const Georeference geo{env.crs_wkt, env.origin, coordinate_decimals(env.spacing)};
    // An observation must hold something and lie over the case's area: a file without a CRS
    // (a Shapefile without its .prj) is taken to be in the case CRS, and one in another CRS
    // then lands far away; comparing with it would give meaningless distances.
    const auto check_observation = [&](const fs::path& file, const std::string& option,
                                       const std::vector<const Ring*>& parts, const char* kind) {
        if (parts.empty())
            throw_input_error(option, file.string(), fmt::format("holds no {}", kind),
                              fmt::format("a vector file with at least one {}", kind));
        double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
        for (const Vec3& p : env.position) {
            x0 = std::min(x0, p.x());
            x1 = std::max(x1, p.x());
            y0 = std::min(y0, p.y());
            y1 = std::max(y1, p.y());
        }
        const double margin = 0.5 * std::max(x1 - x0, y1 - y0) + 10 * env.spacing;
        for (const Ring* part : parts)
            for (const Point& q : *part)
                if (q.x >= x0 - margin && q.x <= x1 + margin && q.y >= y0 - margin &&
                    q.y <= y1 + margin)
                    return;
        throw_input_error(
            option, file.string(),
            fmt::format("no vertex lies over the case's area (x {:.6g} to {:.6g}, y {:.6g} to "
                        "{:.6g} in the case CRS); a file without a CRS (.prj) is read as being "
                        "in the case CRS",
                        x0 + env.origin[0], x1 + env.origin[0], y0 + env.origin[1],
                        y1 + env.origin[1]),
            "a file over the case's area, with its CRS");
    };
    if (!o.trimline.empty()) {
        in.trimline = read_lines(o.trimline, "--trimline", geo);
        std::vector<const Ring*> parts;
        for (const Line& l : in.trimline)
            if (!l.empty()) parts.push_back(&l);
        check_observation(o.trimline, "--trimline", parts, "line");
        in.trimline_source = o.trimline.string();
    } else if (in.gis && !in.gis->observations.trimline.empty()) {
        in.trimline = lines_of(in.gis->observations.trimline);
        in.trimline_source = "case.h5 (gis.observations.trimline)";
    }
    if (!o.deposit.empty()) {
        in.deposit = read_polygons(o.deposit, "--deposit", geo);
        std::vector<const Ring*> parts;
        for (const Polygon& q : in.deposit)
            if (!q.outer.empty()) parts.push_back(&q.outer);
        check_observation(o.deposit, "--deposit", parts, "polygon");
        in.deposit_source = o.deposit.string();
    } else if (in.gis && !in.gis->observations.deposit.empty()) {
        in.deposit = organize_rings(rings_of(in.gis->observations.deposit));
        in.deposit_source = "case.h5 (gis.observations.deposit)";
    }
    if (in.gis) {
        in.figures = in.gis->observations.figures;
        in.figures_source = in.gis->observations.source;
    }
    return in;
}

/// The pre-event terrain on the node grid when case.h5 has it on the same grid, else the
/// elevation of the basal nodes.
Raster terrain_of(const CaseInputs& in, const NodeRaster& nr, const Raster& surface) {
    if (!in.gis) return surface;
    const model::HeightField& t = in.gis->terrain;
    const Grid g{t.nx(), t.ny(), t.x0(), t.y0(), t.spacing()};
    if (!(g == nr.grid) || t.values().size() != g.size()) return surface;
    return Raster{g, t.values()};
}

/// A JSON value as a report table cell: numbers to 6 significant digits, strings unquoted.
std::string cell(const json& v) {
    if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
    if (v.is_string()) return v.get<std::string>();
    if (v.is_null()) return "-";
    if (v.is_array()) {
        std::string s;
        for (const auto& e : v) s += (s.empty() ? "" : ", ") + cell(e);
        return s;
    }
    return v.dump();
}

std::string fmt_value(double v, const char* unit) {
    if (!std::isfinite(v)) return "-";
    return fmt::format("{:.4g}{}{}", v, *unit != '\0' ? " " : "", unit);
}

} // namespace

PostResult postprocess(const PostOptions& options) {
    const CaseInputs in = read_inputs(options); // every check before the first file
    const io::EnvelopeData& env = in.env;
    const Georeference geo{env.crs_wkt, env.origin, coordinate_decimals(env.spacing)};
    const double h = env.spacing;

    PostResult result;
    result.folder = options.out / "post";
    const auto wrote = [&](const fs::path& f) { result.files.push_back(f); };

    // --- maps of the envelope ------------------------------------------------------------
    const NodeRaster nr = node_raster(env);
    const Raster surface = surface_elevation(env, nr);
    const Raster terrain = terrain_of(in, nr, surface);
    const std::vector<Field> fields = envelope_fields(env, nr);
    const Raster thickness = deposit_thickness(env, nr);
    const Polygons deposit = threshold_polygons(thickness, in.threshold);
    const RunupLines runup = runup_lines(env, nr, surface);
    const std::string grid_note =
        nr.case_grid ? "the node grid of the case (pixel centres at the basal nodes)"
                     : fmt::format("basal nodes rasterised onto a regular grid of spacing h = {} m "
                                   "(each pixel centre takes the nearest basal node in plan "
                                   "within h; none: nodata)",
                                   h);

    std::map<std::string, std::string> common = {
        {"FRANA_CASE", env.case_name},
        {"FRANA_VERSION", env.frana_version},
        {"FRANA_TIME_S", fmt::format("{}", env.time)},
        {"FRANA_SPACING_M", fmt::format("{}", h)},
        {"FRANA_GRID", grid_note},
    };
    const auto raster = [&](const std::string& stem, const Raster& r, const std::string& what,
                            const std::string& unit, bool elevation) {
        auto md = common;
        md["FRANA_QUANTITY"] = what;
        md["FRANA_UNIT"] = unit;
        const fs::path f = result.folder / (stem + ".tif");
        write_geotiff(f, r, geo, md, elevation);
        wrote(f);
    };
    raster("terrain", terrain, in.gis ? "pre-event terrain elevation" : "sliding-surface elevation",
           "m", true);
    for (const Field& f : fields) raster(f.name, f.raster, f.title, f.unit, f.elevation);

    // --- lines and polygons ----------------------------------------------------------------
    const fs::path runup_file = result.folder / "runup.geojson";
    write_lines_geojson(runup_file, "runup", runup.runup, geo);
    wrote(runup_file);
    const fs::path shore_file = result.folder / "shoreline_initial.geojson";
    write_lines_geojson(shore_file, "shoreline_initial", runup.shoreline, geo);
    wrote(shore_file);
    const fs::path deposit_file = result.folder / "deposit_outline.geojson";
    write_polygons_geojson(deposit_file, "deposit_outline", deposit, geo,
                           {{"threshold_m", in.threshold}});
    wrote(deposit_file);

    // Run-up profile: distance along each line, elevation, elevation above still water.
    const std::vector<Sample> profile =
        runup.runup.empty() ? std::vector<Sample>{} : resample(runup.runup, 0.5 * h);
    {
        std::ostringstream csv;
        csv << "line,distance_m,x,y,elevation_m,runup_above_still_water_m\n";
        for (const Sample& s : profile)
            csv << fmt::format("{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}\n", s.line + 1, s.along,
                               s.p.x + geo.origin[0], s.p.y + geo.origin[1], s.p.z + geo.origin[2],
                               s.p.z - env.still_water_level);
        const fs::path f = result.folder / "runup_profile.csv";
        io::write_text_atomically(f, csv.str());
        wrote(f);
    }

    // --- metrics ---------------------------------------------------------------------------
    json m;
    m["case"] = env.case_name;
    m["frana_version"] = env.frana_version;
    m["time"] = env.time;
    m["spacing"] = h;
    m["crs"] = crs_name(env.crs_wkt);
    m["origin"] = env.origin;
    m["grid"] = nr.case_grid ? "case node grid" : "rasterised basal nodes";
    m["still_water_level"] = number(env.still_water_level + geo.origin[2]);
    m["deposit_threshold"] = in.threshold;

    double runup_max = nan;
    for (const Line& l : runup.runup)
        for (const Point& p : l)
            if (std::isfinite(p.z))
                runup_max = std::isfinite(runup_max) ? std::max(runup_max, p.z) : p.z;
    m["runup"] = {{"lines", runup.runup.size()},
                  {"length_m", length(runup.runup)},
                  {"max_elevation_m", number(runup_max + geo.origin[2])},
                  {"max_above_still_water_m", number(runup_max - env.still_water_level)}};

    bool from_release = false;
    const auto direction = flow_direction(deposit, in.release, &from_release);
    const Runout run = runout(deposit, in.release, direction);
    double volume = 0;
    for (std::size_t c = 0; c < thickness.v.size(); ++c)
        if (std::isfinite(thickness.v[c])) volume += thickness.v[c] * h * h;
    m["deposit"] = {{"polygons", deposit.size()},
                    {"area_m2", area(deposit)},
                    {"volume_m3", volume},
                    {"runout_length_m", run.length},
                    {"lateral_spread_m", run.lateral},
                    {"flow_direction", direction},
                    {"flow_direction_from", from_release ? "release centroid to deposit centroid"
                                                         : "major principal axis of the deposit"}};

    if (!in.trimline.empty()) {
        const LineMetrics lm = compare_lines(runup.runup, in.trimline, 0.5 * h, terrain);
        m["trimline"] = {
            {"source", in.trimline_source},
            {"sample_step_m", lm.step},
            {"observed_length_m", lm.observed_length},
            {"simulated_length_m", lm.simulated_length},
            {"mean_distance_observed_to_simulated_m", number(lm.mean_observed_to_simulated)},
            {"max_distance_observed_to_simulated_m", number(lm.max_observed_to_simulated)},
            {"mean_distance_simulated_to_observed_m", number(lm.mean_simulated_to_observed)},
            {"max_distance_simulated_to_observed_m", number(lm.max_simulated_to_observed)},
            {"mean_distance_symmetric_m", number(lm.symmetric_mean)},
            {"runup_elevation_error_mean_m", number(lm.elevation_error_mean)},
            {"runup_elevation_error_rms_m", number(lm.elevation_error_rms)},
            {"runup_elevation_error_max_abs_m", number(lm.elevation_error_max_abs)}};
        result.summary.push_back(fmt::format("trimline: mean distance {} (observed -> simulated), "
                                             "{} (symmetric), elevation error {}",
                                             fmt_value(lm.mean_observed_to_simulated, "m"),
                                             fmt_value(lm.symmetric_mean, "m"),
                                             fmt_value(lm.elevation_error_mean, "m")));
    }
    if (!in.deposit.empty()) {
        const DepositMetrics dm = compare_deposits(deposit, in.deposit, in.release);
        Raster sim_mask = thickness;
        for (double& v : sim_mask.v)
            if (std::isfinite(v)) v = v >= in.threshold ? 1 : 0;
        Raster obs_mask = rasterize(nr.grid, in.deposit);
        for (std::size_t c = 0; c < obs_mask.v.size(); ++c)
            if (nr.node[c] < 0) obs_mask.v[c] = nan;
        const CellScores cs = impact_scores(sim_mask, obs_mask);
        m["deposit_observed"] = {{"source", in.deposit_source},
                                 {"simulated_area_m2", dm.simulated_area},
                                 {"observed_area_m2", dm.observed_area},
                                 {"intersection_m2", dm.intersection},
                                 {"union_m2", dm.union_area},
                                 {"iou", number(dm.iou)},
                                 {"area_ratio", number(dm.area_ratio)},
                                 {"flow_direction", dm.simulated.direction},
                                 {"runout_length_simulated_m", dm.simulated.length},
                                 {"runout_length_observed_m", dm.observed.length},
                                 {"runout_length_error_m", dm.runout_error},
                                 {"lateral_spread_simulated_m", dm.simulated.lateral},
                                 {"lateral_spread_observed_m", dm.observed.lateral},
                                 {"lateral_spread_error_m", dm.lateral_error},
                                 {"cells",
                                  {{"hits", cs.hits},
                                   {"misses", cs.misses},
                                   {"false_alarms", cs.false_alarms},
                                   {"correct_negatives", cs.correct_negatives},
                                   {"critical_success_index", number(cs.critical_success_index)},
                                   {"hit_rate", number(cs.hit_rate)},
                                   {"false_alarm_ratio", number(cs.false_alarm_ratio)}}}};
        result.summary.push_back(fmt::format(
            "deposit: IoU {:.3f}, area ratio {:.3f}, runout error {}, CSI {:.3f}", dm.iou,
            dm.area_ratio, fmt_value(dm.runout_error, "m"), cs.critical_success_index));
    }
    if (!in.figures.empty()) {
        // Simulated counterparts of the scalar figures (docs/postprocess.md).
        double duration = nan;
        const index_t k = env.material_count();
        for (std::size_t b = 0; b < env.position.size(); ++b)
            for (index_t mat = 0; mat < k; ++mat)
                if (env.water[static_cast<std::size_t>(mat)] == 0) {
                    const double t = env.arrival_time[b * static_cast<std::size_t>(k) + mat];
                    if (std::isfinite(t))
                        duration = std::isfinite(duration) ? std::max(duration, t) : t;
                }
        const std::map<std::string, double> simulated = {
            {"runout_length", run.length},
            {"max_runup_elevation", runup_max + geo.origin[2]},
            {"deposit_area", area(deposit)},
            {"duration", duration}};
        json figures = json::array();
        for (const auto& [name, observed] : in.figures) {
            const auto it = simulated.find(name);
            const double sim = it != simulated.end() ? it->second : nan;
            figures.push_back(
                {{"name", name},
                 {"observed", number(observed)},
                 {"simulated", number(sim)},
                 {"relative_error", number(observed != 0 ? (sim - observed) / observed : nan)}});
        }
        m["figures"] = figures;
        m["figures_source"] = in.figures_source;
    }
    {
        const fs::path f = result.folder / "metrics.json";
        io::write_text_atomically(f, m.dump(2) + "\n");
        wrote(f);
    }

    // --- PNG maps --------------------------------------------------------------------------
    std::vector<fs::path> pngs;
    if (options.maps) {
        const std::string why = maps_unavailable();
        if (!why.empty()) {
            result.warnings.push_back("no PNG maps or plots: " + why +
                                      "; everything else is written");
        } else {
            const fs::path work =
                result.folder / fmt::format(".maps.tmp.{}", static_cast<long>(::getpid()));
            const Raster shade = hillshade(terrain);
            const std::string crs = crs_name(env.crs_wkt);
            const std::string subtitle =
                fmt::format("t = {:.4g} s, h = {:g} m{}", env.time, h,
                            crs.empty() ? std::string(", local coordinates") : ", " + crs);
            std::vector<MapLine> overlays = {
                {runup.runup, "simulated run-up", "#d62728", false},
                {boundaries(deposit), fmt::format("simulated deposit ({:g} m)", in.threshold),
                 "#ff7f0e", false},
                {in.trimline, "observed trimline", "#000000", true},
                {boundaries(in.deposit), "observed deposit", "#1f1f9f", true}};
            std::vector<std::string> failed;
            std::vector<Map> maps;
            // Heights, thicknesses and speeds of 0 mean "nothing there": the terrain shows.
            const auto draw = [&](const std::string& stem, const std::string& title,
                                  const std::string& unit, Raster value, bool positive = false) {
                if (positive)
                    for (double& v : value.v)
                        if (!(v > 0)) v = nan;
                Map map{result.folder / (stem + ".png"),
                        env.case_name + ": " + title,
                        subtitle,
                        unit,
                        std::move(value),
                        shade,
                        geo,
                        overlays};
                maps.push_back(std::move(map));
            };
            // The overview: the deposit over the terrain with every line.
            draw("overview", "overview: final deposit thickness", "m", thickness, true);
            draw("terrain", "terrain elevation", "m", [&] {
                Raster r = terrain;
                for (double& v : r.v) v += geo.origin[2];
                return r;
            }());
            for (const Field& f : fields) {
                Raster r = f.raster;
                if (f.elevation)
                    for (double& v : r.v) v += geo.origin[2];
                draw(f.name, f.title, f.unit, r,
                     f.name.starts_with("max_flow_height") || f.name == "max_speed" ||
                         f.name == "deposit_thickness");
            }
            failed = render_maps(maps, work);
            for (const Map& map : maps)
                if (std::find_if(failed.begin(), failed.end(), [&](const std::string& f) {
                        return f.starts_with(map.png.filename().string() + " ");
                    }) == failed.end()) {
                    pngs.push_back(map.png);
                    wrote(map.png);
                }
            if (!profile.empty()) {
                const fs::path png = result.folder / "runup_profile.png";
                try {
                    render_profile(png, result.folder / "runup_profile.csv",
                                   static_cast<int>(runup.runup.size()),
                                   env.case_name + ": run-up along the run-up line", work);
                    pngs.push_back(png);
                    wrote(png);
                } catch (const std::exception& e) {
                    failed.push_back(std::string("runup_profile.png (") + e.what() + ")");
                }
            }
            const fs::path probes = options.out / "probes.csv";
            std::error_code ec;
            if (fs::exists(probes, ec)) {
                try {
                    for (const fs::path& p :
                         render_probes(probes, result.folder, env.case_name, work)) {
                        pngs.push_back(p);
                        wrote(p);
                    }
                } catch (const std::exception& e) {
                    failed.push_back(std::string("probe plots (") + e.what() + ")");
                }
            }
            if (!failed.empty())
                result.warnings.push_back(
                    fmt::format("{} PNG(s) not drawn: {}", failed.size(), failed.front()));
        }
    }

    // --- report ------------------------------------------------------------------------------
    {
        std::ostringstream r;
        r << "# " << env.case_name << ": postprocess\n\n";
        r << "| | |\n|---|---|\n";
        r << "| case | " << env.case_name << " |\n";
        r << "| written by | frana " << env.frana_version << " |\n";
        r << "| time of the envelope | " << fmt::format("{:g} s", env.time) << " |\n";
        r << "| node spacing h | " << fmt::format("{:g} m", h) << " |\n";
        r << "| CRS | "
          << (env.crs_wkt.empty() ? "none (local coordinates)" : crs_name(env.crs_wkt)) << " |\n";
        r << "| origin | "
          << fmt::format("{:.3f}, {:.3f}, {:.3f}", env.origin[0], env.origin[1], env.origin[2])
          << " |\n";
        r << "| rasters | " << grid_note << " |\n";
        r << "| materials | ";
        for (std::size_t k = 0; k < env.materials.size(); ++k)
            r << (k ? ", " : "") << env.materials[k] << (env.water[k] ? " (water)" : "");
        r << " |\n";
        r << "| still water level | " << fmt_value(env.still_water_level + geo.origin[2], "m")
          << " |\n";
        r << "| deposit threshold | " << fmt::format("{:g} m", in.threshold) << " |\n";
        r << "| trimline | " << (in.trimline_source.empty() ? "none" : in.trimline_source)
          << " |\n";
        r << "| observed deposit | " << (in.deposit_source.empty() ? "none" : in.deposit_source)
          << " |\n\n";
        r << "## Metrics\n\n";
        const auto section = [&](const char* key, const char* title) {
            if (!m.contains(key)) return;
            r << "### " << title << "\n\n| quantity | value |\n|---|---|\n";
            for (const auto& [name, value] : m[key].items())
                if (!value.is_object()) r << "| " << name << " | " << cell(value) << " |\n";
            if (m[key].contains("cells"))
                for (const auto& [name, value] : m[key]["cells"].items())
                    r << "| cells: " << name << " | " << cell(value) << " |\n";
            r << "\n";
        };
        section("runup", "Run-up line");
        section("deposit", "Deposit");
        section("trimline", "Against the trimline");
        section("deposit_observed", "Against the observed deposit");
        if (m.contains("figures")) {
            r << "### Scalar figures (" << in.figures_source << ")\n\n"
              << "| figure | observed | simulated | relative error |\n|---|---|---|---|\n";
            for (const auto& f : m["figures"])
                r << "| " << cell(f["name"]) << " | " << cell(f["observed"]) << " | "
                  << cell(f["simulated"]) << " | " << cell(f["relative_error"]) << " |\n";
            r << "\n";
        }
        r << "## Files\n\n";
        for (const fs::path& f : result.files)
            if (f.extension() != ".png") r << "- `" << f.filename().string() << "`\n";
        if (!pngs.empty()) {
            r << "\n## Maps and plots\n\n";
            for (const fs::path& p : pngs)
                r << "![" << p.stem().string() << "](" << p.filename().string() << ")\n\n";
        }
        for (const std::string& w : result.warnings) r << "\n> warning: " << w << "\n";
        const fs::path f = result.folder / "report.md";
        io::write_text_atomically(f, r.str());
        wrote(f);
    }

    result.summary.insert(
        result.summary.begin(),
        {fmt::format("{} rasters, {} run-up line(s) ({:.0f} m, highest {}), {} deposit polygon(s) "
                     "({:.4g} m2 at {:g} m)",
                     fields.size() + 1, runup.runup.size(), length(runup.runup),
                     fmt_value(runup_max + geo.origin[2], "m"), deposit.size(), area(deposit),
                     in.threshold)});
    return result;
}

} // namespace frana::post
