#include "app/gis_commands.hpp"

#include <memory>
#include <optional>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/case_hash.hpp"
#include "app/resolution.hpp"
#include "core/Stopwatch.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "frana/version.hpp"
#include "gis/prepare.hpp"
#include "io/atomic_file.hpp"
#include "io/gis_h5.hpp"
#include "io/state_h5.hpp"
#include "io/vtk_output.hpp"
#include "mesh/Mesher.hpp"
#include "mesh/boundary.hpp"
#include "model/seeding.hpp"

namespace frana::app {

namespace {

/// The prepared case and its first tessellation.
struct Prepared {
    gis::PreparedCase gis;
    mesh::Mesher mesher;
};

Prepared prepare_and_mesh(const model::CaseSpec& spec, int threads) {
    Prepared p{gis::prepare_case(spec), mesh::Mesher(mesh::mesher_params(spec.numerics, threads))};
    if (p.gis.cloud.count_moving() > 0) {
        Stopwatch clock;
        p.mesher.remesh(p.gis.cloud, model::Solids());
        p.gis.timings.push_back({"tessellation", clock.seconds()});
    }
    return p;
}

std::vector<index_t> particles_by_material(const model::ParticleCloud& cloud, index_t materials) {
    std::vector<index_t> n(static_cast<std::size_t>(materials), 0);
    for (index_t i = 0; i < cloud.size(); ++i)
        if (!cloud.is_fixed(i) && cloud.material()[i] >= 0) ++n[cloud.material()[i]];
    return n;
}

nlohmann::ordered_json prepare_json(const model::CaseSpec& spec, const Prepared& p) {
    const gis::PreparedCase& g = p.gis;
    const index_t nmat = spec.materials.size();
    nlohmann::ordered_json j;
    j["case"] = spec.info.name;
    j["version"] = version_string;
    j["resolution"] = spec.resolution.empty() ? nullptr : nlohmann::ordered_json(spec.resolution);
    j["crs"] = g.crs_wkt;
    j["crs_name"] = g.crs_name;
    j["origin"] = g.origin;
    j["spacing"] = g.grid.h;
    j["grid"] = {{"nx", g.grid.nx}, {"ny", g.grid.ny}};
    nlohmann::ordered_json nodes;
    nodes["basal"] = g.basal_nodes;
    nodes["wall"] = g.wall_nodes;
    const auto by_material = particles_by_material(g.cloud, nmat);
    for (index_t k = 0; k < nmat; ++k) nodes[spec.materials[k].name] = by_material[k];
    j["nodes"] = nodes;
    nlohmann::ordered_json bodies = nlohmann::ordered_json::array();
    for (const auto& b : g.data.bodies)
        bodies.push_back({{"name", b.name},
                          {"material", b.material},
                          {"kind", b.kind},
                          {"volume_raster", b.volume_raster},
                          {"volume_particles", b.volume_particles}});
    j["bodies"] = bodies;
    j["area"] = g.area;
    j["elevation"] = {{"min", g.z_min}, {"max", g.z_max}};
    const auto& m = p.mesher.mesh();
    if (!m.tets.empty()) {
        const auto kept = mesh::kept_volume_by_material(m, g.cloud, nmat);
        nlohmann::ordered_json volumes;
        for (index_t k = 0; k < nmat; ++k) volumes[spec.materials[k].name] = kept[k];
        j["volume_mesh"] = volumes;
        j["tets"] = {{"delaunay", m.tets.size()}, {"kept", m.kept_count()}};
    }
    nlohmann::ordered_json timings;
    for (const auto& t : g.timings) timings[t.name] = t.seconds;
    j["timings"] = timings;
    j["warnings"] = g.warnings;
    return j;
}

void print_summary(const model::CaseSpec& spec, const gis::PreparedCase& g) {
    fmt::print("case {} ({})\n", spec.info.name, spec.file.string());
    fmt::print("  CRS {}; origin ({:.3f}, {:.3f}, {:.3f}); grid {} x {} nodes at h = {} m\n",
               g.crs_name, g.origin[0], g.origin[1], g.origin[2], g.grid.nx, g.grid.ny, g.grid.h);
    if (!spec.resolution.empty()) fmt::print("  {}\n", describe_resolution(spec));
    fmt::print("  area {:.6g} m2, elevation {:.2f} .. {:.2f} m\n", g.area, g.z_min, g.z_max);
    const auto by_material = particles_by_material(g.cloud, spec.materials.size());
    fmt::print("nodes: {} in all\n", g.cloud.size());
    fmt::print("  {:<12} {} nodes\n", "basal", g.basal_nodes);
    fmt::print("  {:<12} {} nodes\n", "wall", g.wall_nodes);
    for (index_t k = 0; k < spec.materials.size(); ++k)
        fmt::print("  {:<12} {} particles\n", spec.materials[k].name, by_material[k]);
    fmt::print("bodies: volume from the rasters / from the particles\n");
    for (const auto& b : g.data.bodies)
        fmt::print("  {:<9} {:<16} {:<10} {:.6g} m3 / {:.6g} m3 ({:+.2f}%)\n", b.kind, b.name,
                   b.material, b.volume_raster, b.volume_particles,
                   b.volume_raster > 0 ? 100 * (b.volume_particles / b.volume_raster - 1) : 0.0);
    std::string phases;
    for (const auto& t : g.timings)
        phases += fmt::format("{}{} {:.3f} s", phases.empty() ? "" : ", ", t.name, t.seconds);
    fmt::print("timings: {}\n", phases);
    for (const auto& w : g.warnings) fmt::print("  warning: {}\n", w);
}

} // namespace

int gis_info(const model::CaseSpec& spec, const CommonOptions& options) {
    const ThreadLimit limit(options.threads);
    print_summary(spec, gis::prepare_case(spec));
    return 0;
}

namespace {

/// Writes the prepared case to OUT (each file atomically) and prints its summary.
void write_prepared(const model::CaseSpec& spec, const std::filesystem::path& out,
                    const Prepared& p, const Stopwatch& clock) {
    const gis::PreparedCase& g = p.gis;
    // Everything that can fail on input has been done; now the files, each atomically.
    const std::string releases = gis::outlines_geojson(g, spec, true);
    const std::string reservoirs = gis::outlines_geojson(g, spec, false);
    io::write_vtu(out / "initial.vtu", g.cloud, p.mesher.mesh(), 0.0, {g.origin, g.crs_wkt});
    io::StateHeader header;
    header.case_name = spec.info.name;
    header.case_hash = case_hash(spec.file, spec.resolution);
    header.crs_wkt = g.crs_wkt;
    header.origin = g.origin;
    header.dt = spec.time.dt;
    for (const auto& mat : spec.materials) header.material_names.push_back(mat.name);
    io::write_atomically(out / "case.h5", [&](const std::filesystem::path& tmp) {
        io::write_state(tmp, header, g.cloud);
        io::append_gis_data(tmp, g.data);
    });
    io::write_text_atomically(out / "releases.geojson", releases);
    io::write_text_atomically(out / "reservoirs.geojson", reservoirs);
    nlohmann::ordered_json j = prepare_json(spec, p);
    j["timings"]["total"] = clock.seconds();
    io::write_text_atomically(out / "prepare.json", j.dump(2) + "\n");
    print_summary(spec, g);
    fmt::print("prepared {} -> {}\n", spec.info.name, out.string());
}

/// The index in spec.basal of the [gis] sliding surface, whose [[basal]] entry holds the slip
/// laws. Throws InputError if there is none, or more than one, or another kind of surface
/// (the pipeline samples only the [gis] one as basal nodes).
std::size_t gis_surface_index(const model::CaseSpec& spec) {
    const std::string file = spec.file.string();
    std::optional<std::size_t> index;
    for (std::size_t k = 0; k < spec.basal.size(); ++k) {
        const auto& s = spec.basal[k];
        if (!std::holds_alternative<model::GisSurface>(s.geometry))
            throw_input_error(file, fmt::format("basal[{}]", k + 1),
                              "a [gis] case runs on its own sliding surface only",
                              "surface = \"gis\" (the DEM, with the rupture surfaces under the "
                              "releases)");
        if (index)
            throw_input_error(
                file, fmt::format("basal[{}]", k + 1),
                fmt::format("a second surface = \"gis\" (basal[{}] is one)", *index + 1),
                "one [[basal]] surface = \"gis\" with a slip law per material");
        index = k;
    }
    if (!index)
        throw_input_error(file, "basal",
                          "a [gis] case needs its sliding surface declared to run (the slip laws "
                          "live there)",
                          "[[basal]] surface = \"gis\" with slip = [{material = \"...\", "
                          "h_slip = ..., friction_angle = ...}]");
    return *index;
}

/// The prepared nodes with the boundary ids the solver reads: basal nodes on the [gis] entry
/// of spec.basal, and wall nodes on none (the [[gis.wall]]s are not model::Walls: their nodes
/// are fixed no-slip nodes, and a wall id would index the case's empty wall list).
model::ParticleCloud with_run_boundary_ids(const model::ParticleCloud& c, index_t basal_id) {
    model::ParticleCloud out;
    out.reserve(c.size());
    for (index_t i = 0; i < c.size(); ++i) {
        model::NodeInit node;
        node.position = c.position()[i];
        node.velocity = c.velocity()[i];
        node.pressure = c.pressure()[i];
        node.material = c.material()[i];
        node.flags = c.flags()[i];
        node.volume = c.volume()[i];
        node.normal = c.normal()[i];
        node.boundary = c.boundary()[i];
        node.area = c.area()[i];
        if (c.has(i, model::NodeFlag::basal)) node.boundary = basal_id;
        if (c.has(i, model::NodeFlag::wall)) node.boundary = invalid_index;
        out.add(node);
    }
    return out;
}

} // namespace

int gis_prepare(const model::CaseSpec& spec, const std::filesystem::path& out,
                const CommonOptions& options) {
    const ThreadLimit limit(options.threads);
    Stopwatch clock;
    write_prepared(spec, out, prepare_and_mesh(spec, limit.threads()), clock);
    return 0;
}

GisRunState gis_run_state(model::CaseSpec spec, const std::filesystem::path& out, int threads) {
    const std::size_t surface = gis_surface_index(spec);
    Stopwatch clock;
    Prepared p = prepare_and_mesh(spec, threads);
    write_prepared(spec, out, p, clock);
    gis::PreparedCase& g = p.gis;
    double seconds = 0;
    for (const auto& t : g.timings)
        if (t.name != "tessellation") seconds += t.seconds;
    // The [gis] entry keeps its slip laws and gets the prepared sliding surface as its
    // geometry: the solids (alpha shape, push-out) and the solver then see the same surface
    // the basal nodes were sampled on.
    auto field = std::make_shared<const model::HeightField>(g.data.sliding_surface);
    spec.basal[surface].geometry = model::HeightFieldSurface{field, {}};
    // Beyond the grid there is no ground: a particle that flows off it leaves the run.
    spec.domain = field;
    model::ParticleCloud cloud = with_run_boundary_ids(g.cloud, static_cast<index_t>(surface));
    model::Solids solids = model::case_solids(spec);
    io::Georeference georeference{g.origin, g.crs_wkt};
    return {{std::move(spec), std::move(cloud), std::move(solids), std::move(p.mesher), seconds},
            std::move(georeference)};
}

} // namespace frana::app
