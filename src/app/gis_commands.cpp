#include "app/gis_commands.hpp"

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

int gis_prepare(const model::CaseSpec& spec, const std::filesystem::path& out,
                const CommonOptions& options) {
    const ThreadLimit limit(options.threads);
    Stopwatch clock;
    const Prepared p = prepare_and_mesh(spec, limit.threads());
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
    return 0;
}

int gis_run(const model::CaseSpec& spec, const std::filesystem::path& out,
            const CommonOptions& options) {
    gis_prepare(spec, out, options);
    throw_input_error(spec.file.string(), "gis",
                      fmt::format("the case is prepared in {}, but this version of frana cannot "
                                  "run on a sliding surface yet (they arrive with basal slip)",
                                  out.string()),
                      "frana prepare for [gis] cases; frana run for [[block]] cases");
}

} // namespace frana::app
