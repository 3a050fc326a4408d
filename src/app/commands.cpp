#include "app/commands.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/case_hash.hpp"
#include "app/gis_commands.hpp"
#include "app/resolution.hpp"
#include "core/Stopwatch.hpp"
#include "core/error.hpp"
#include "core/exit_codes.hpp"
#include "core/memory_budget.hpp"
#include "core/parallel.hpp"
#include "frana/version.hpp"
#include "io/atomic_file.hpp"
#include "io/case_toml.hpp"
#include "io/state_h5.hpp"
#include "io/vtk_output.hpp"
#include "mesh/boundary.hpp"
#include "model/seeding.hpp"
#include "sim/Simulation.hpp"
#include "sim/initial_state.hpp"

namespace frana::app {

using sim::block_volume_by_material;
using sim::build_initial_state;
using sim::InitialState;

namespace {

/// A checkpoint written at another resolution of the case is refused by its case hash, and the
/// message would speak of a changed case file; name the resolution instead. Anything else
/// wrong with the checkpoint is left to the run, which reports it.
void check_checkpoint_resolution(const std::filesystem::path& file, const model::CaseSpec& spec,
                                 const std::string& hash) {
    if (spec.resolutions.size() < 2 || !std::filesystem::exists(file)) return;
    std::string written;
    try {
        written = io::read_state(file).header.case_hash;
    } catch (const std::exception&) {
        return;
    }
    if (written == hash) return;
    for (const auto& r : spec.resolutions)
        if (case_hash(spec.file, r.name) == written)
            throw_input_error(file.string(), "--resolution",
                              fmt::format("written at resolution \"{}\", but this run asks for "
                                          "\"{}\"",
                                          r.name, spec.resolution),
                              fmt::format("--resolution {} to continue it, or no --restart to "
                                          "start again",
                                          r.name));
}

struct NodeCounts {
    index_t wall = 0, wall_active = 0, basal = 0, basal_active = 0, free_surface = 0, isolated = 0;
    std::vector<index_t> by_material;
};

NodeCounts count_nodes(const model::ParticleCloud& c, index_t materials) {
    NodeCounts n;
    n.by_material.assign(static_cast<std::size_t>(materials), 0);
    for (index_t i = 0; i < c.size(); ++i) {
        const bool active = c.has(i, model::NodeFlag::active);
        if (c.has(i, model::NodeFlag::wall)) {
            ++n.wall;
            n.wall_active += active ? 1 : 0;
        } else if (c.has(i, model::NodeFlag::basal)) {
            ++n.basal;
            n.basal_active += active ? 1 : 0;
        } else {
            if (c.material()[i] >= 0) ++n.by_material[c.material()[i]];
            n.free_surface += c.has(i, model::NodeFlag::free_surface) ? 1 : 0;
            n.isolated += c.has(i, model::NodeFlag::isolated) ? 1 : 0;
        }
    }
    return n;
}

std::string vec_text(const Vec3& v) {
    return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x(), v.y(), v.z());
}

/// One line on a wall's or a sliding surface's geometry, for `frana info`.
struct GeometryText {
    std::string operator()(const model::BoxWall& w) const {
        return fmt::format("box {} - {}{}", vec_text(w.box.lo), vec_text(w.box.hi),
                           w.open_top ? ", open top" : ", closed");
    }
    std::string operator()(const model::PlaneWall& w) const {
        return fmt::format("plane through {}, normal {}, extent [{:.6g}, {:.6g}] x "
                           "[{:.6g}, {:.6g}]",
                           vec_text(w.point), vec_text(w.normal), w.lo[0], w.hi[0], w.lo[1],
                           w.hi[1]);
    }
    std::string operator()(const model::MeshWall& w) const {
        const model::TriangleSurface& s = *w.surface;
        std::string shape =
            s.closed() ? fmt::format("closed, {} bod{} enclosing {:.6g} m3", s.components(),
                                     s.components() == 1 ? "y" : "ies", s.enclosed_volume())
                       : fmt::format("open ({} rim edges; solid behind it, within its footprint)",
                                     s.rim_edges());
        if (s.reoriented_components() > 0 || s.reoriented_triangles() > 0)
            shape += fmt::format("; reoriented: {} inside-out bodies, {} triangles against "
                                 "their neighbours",
                                 s.reoriented_components(), s.reoriented_triangles());
        if (s.dropped_triangles() > 0)
            shape += fmt::format("; {} zero-area triangles dropped", s.dropped_triangles());
        return fmt::format("mesh {}: {} triangles, {}, area {:.6g} m2, bounding box {} - {}",
                           w.file.string(), s.size(), shape, s.area(),
                           vec_text(s.bounding_box().lo), vec_text(s.bounding_box().hi));
    }
    std::string operator()(const model::HeightFieldSurface& s) const {
        const model::HeightField& f = *s.field;
        return fmt::format("height field {}: {} x {} nodes at {:.6g} m from ({:.6g}, {:.6g})",
                           s.file.empty() ? std::string("(built in memory)") : s.file.string(),
                           f.nx(), f.ny(), f.spacing(), f.x0(), f.y0());
    }
    std::string operator()(const model::GisSurface&) const {
        return "the [gis] sliding surface (built by frana prepare)";
    }
};

std::string describe_geometry(const model::Wall& wall) {
    return std::visit(GeometryText{}, wall.geometry);
}

std::string describe_geometry(const model::SlidingSurface& surface) {
    return std::visit(GeometryText{}, surface.geometry);
}

/// Tets per TetStatus, indexed by the enumerator's value (splash is the last one).
std::array<index_t, 7> count_status(const mesh::TetMesh& m) {
    static_assert(static_cast<std::size_t>(mesh::TetStatus::splash) == 6);
    std::array<index_t, 7> n{};
    for (auto s : m.status) ++n[static_cast<std::size_t>(s)];
    return n;
}

} // namespace

int info(const std::filesystem::path& case_file, const CommonOptions& options) {
    model::CaseSpec loaded = io::load_case(case_file, options.resolution);
    if (loaded.gis) return gis_info(loaded, options);
    const ThreadLimit limit(options.threads);
    InitialState s = build_initial_state(std::move(loaded), limit.threads());
    const auto& spec = s.spec;
    const auto& m = s.mesher.mesh();
    const index_t nmat = spec.materials.size();
    const NodeCounts nodes = count_nodes(s.cloud, nmat);
    const auto status = count_status(m);
    const auto kept = mesh::kept_volume_by_material(m, s.cloud, nmat);
    const auto blocks = block_volume_by_material(spec);
    // The first remesh also pays for touching its fresh buffers (page faults; the impulse wave
    // at paper resolution: 0.36-0.43 s against 0.27-0.30 s for a repeat, 1 or 2 threads); the
    // run's steps reuse them, so a second remesh of the same cloud (the same mesh) is what a
    // step costs.
    const mesh::MesherTimings first = s.mesher.timings();
    s.mesher.remesh(s.cloud, s.solids);
    const auto& t = s.mesher.timings();

    fmt::print("case {} ({})\n", spec.info.name, case_file.string());
    if (!spec.info.description.empty()) fmt::print("  {}\n", spec.info.description);
    if (!spec.resolution.empty()) fmt::print("  {}\n", describe_resolution(spec));
    fmt::print("  spacing h = {} m, alpha = {}; mean shortest edge of the mesh {:.4g} m\n",
               spec.numerics.spacing, spec.numerics.alpha, m.h);
    fmt::print("materials\n");
    for (const auto& mat : spec.materials)
        fmt::print("  {:<12} {:<10} density {} kg/m3, viscosity {} Pa s\n", mat.name,
                   model::to_string(mat.model), mat.density, mat.viscosity);
    if (!spec.walls.empty()) {
        std::vector<index_t> wall_nodes(spec.walls.size(), 0);
        for (index_t i = 0; i < s.cloud.size(); ++i) {
            const index_t w = s.cloud.boundary()[i];
            if (s.cloud.has(i, model::NodeFlag::wall) && w >= 0 &&
                static_cast<std::size_t>(w) < wall_nodes.size())
                ++wall_nodes[static_cast<std::size_t>(w)];
        }
        fmt::print("walls\n");
        for (std::size_t w = 0; w < spec.walls.size(); ++w) {
            const auto& wall = spec.walls[w];
            fmt::print("  wall[{}] {}\n", w + 1, describe_geometry(wall));
            fmt::print("    {} nodes, {}{}\n", wall_nodes[w], wall.slip ? "free slip" : "no-slip",
                       wall.velocity.isZero() ? std::string()
                                              : ", velocity " + vec_text(wall.velocity) + " m/s");
        }
    }
    if (!spec.basal.empty()) {
        std::vector<index_t> basal_nodes(spec.basal.size(), 0);
        std::vector<real> basal_area(spec.basal.size(), 0.0);
        for (index_t i = 0; i < s.cloud.size(); ++i) {
            const index_t b = s.cloud.boundary()[i];
            if (s.cloud.has(i, model::NodeFlag::basal) && b >= 0 &&
                static_cast<std::size_t>(b) < basal_nodes.size()) {
                ++basal_nodes[static_cast<std::size_t>(b)];
                basal_area[static_cast<std::size_t>(b)] += s.cloud.area()[i];
            }
        }
        fmt::print("sliding surfaces\n");
        for (std::size_t b = 0; b < spec.basal.size(); ++b) {
            const auto& surface = spec.basal[b];
            std::string laws;
            for (const auto& law : surface.slip)
                laws +=
                    fmt::format("{}{} h_slip {} m, phi_b {} deg", laws.empty() ? "" : "; ",
                                spec.materials[law.material].name, law.h_slip, law.friction_angle);
            fmt::print("  {} {}\n", surface.name, describe_geometry(surface));
            fmt::print("    {} nodes, area {:.6g} m2; slip: {}\n", basal_nodes[b], basal_area[b],
                       laws.empty() ? "none" : laws);
        }
    }
    fmt::print("nodes: {} in all\n", s.cloud.size());
    for (index_t k = 0; k < nmat; ++k)
        fmt::print("  {:<12} {} particles\n", spec.materials[k].name, nodes.by_material[k]);
    fmt::print("  {:<12} {} nodes ({} active)\n", "wall", nodes.wall, nodes.wall_active);
    fmt::print("  {:<12} {} nodes ({} active)\n", "basal", nodes.basal, nodes.basal_active);
    fmt::print("  free surface {}, isolated {}\n", nodes.free_surface, nodes.isolated);
    const MemoryLimit memory = memory_limit();
    fmt::print("memory: an estimated {} at peak for these nodes and this mesh; {} is {}\n",
               memory_text(estimated_peak_bytes(s.cloud.size(), m.tessellated_nodes)),
               memory.source, memory_text(memory.bytes));
    fmt::print("mesh: {} nodes tessellated, {} Delaunay tets, {} kept tets\n", m.tessellated_nodes,
               m.tets.size(), m.kept_count());
    fmt::print("  dropped: {} too large (R > alpha h), {} wall/basal only, {} in a solid, {} "
               "slivers, {} contact-line wedges; {} boundary faces\n",
               status[1], status[2], status[3], status[4], status[5], m.boundary_faces.size());
    fmt::print("volume: kept mesh / blocks as declared\n");
    for (index_t k = 0; k < nmat; ++k)
        fmt::print("  {:<12} {:.6g} m3 / {:.6g} m3 ({:+.2f}%)\n", spec.materials[k].name, kept[k],
                   blocks[k], blocks[k] > 0 ? 100.0 * (kept[k] / blocks[k] - 1.0) : 0.0);
    const double per_node = 1e6 * t.total() / std::max<index_t>(1, m.tessellated_nodes);
    fmt::print("timings ({} threads): seeding {:.3f} s; first remesh {:.3f} s; a repeat {:.3f} s = "
               "select {:.3f} + tessellation {:.3f} + alpha shape {:.3f} + boundary {:.3f}; "
               "{:.2f} us per node\n",
               limit.threads(), s.seeding_seconds, first.total(), t.total(), t.select,
               t.tessellation, t.alpha_shape, t.boundary, per_node);
    const double steps = std::ceil(spec.time.end / spec.time.dt);
    fmt::print("run: {:.0f} steps of dt = {} s to t = {} s; remeshing alone ~{:.3g} s\n", steps,
               spec.time.dt, spec.time.end, steps * t.total());
    return 0;
}

int prepare(const std::filesystem::path& case_file, const std::filesystem::path& out,
            const CommonOptions& options) {
    model::CaseSpec loaded = io::load_case(case_file, options.resolution);
    if (loaded.gis) return gis_prepare(loaded, out, options);
    const ThreadLimit limit(options.threads);
    const InitialState s = build_initial_state(std::move(loaded), limit.threads());
    const auto& spec = s.spec;
    const auto& m = s.mesher.mesh();
    const index_t nmat = spec.materials.size();
    const NodeCounts counts = count_nodes(s.cloud, nmat);
    const auto kept = mesh::kept_volume_by_material(m, s.cloud, nmat);

    io::write_vtu(out / "initial.vtu", s.cloud, m, 0.0);
    io::StateHeader header;
    header.case_name = spec.info.name;
    header.case_hash = case_hash(case_file, spec.resolution);
    header.dt = spec.time.dt;
    for (const auto& mat : spec.materials) header.material_names.push_back(mat.name);
    io::write_state(out / "case.h5", header, s.cloud);

    nlohmann::ordered_json j;
    j["case"] = spec.info.name;
    j["version"] = version_string;
    j["resolution"] = spec.resolution.empty() ? nullptr : nlohmann::ordered_json(spec.resolution);
    j["crs"] = nullptr; // a case built from primitives has local coordinates only
    j["origin"] = {0.0, 0.0, 0.0};
    j["spacing"] = spec.numerics.spacing;
    j["mesh_h"] = m.h;
    nlohmann::ordered_json nodes;
    nodes["basal"] = counts.basal;
    nodes["wall"] = counts.wall;
    for (index_t k = 0; k < nmat; ++k) nodes[spec.materials[k].name] = counts.by_material[k];
    j["nodes"] = nodes;
    j["tets"] = {{"delaunay", m.tets.size()}, {"kept", m.kept_count()}};
    nlohmann::ordered_json bodies = nlohmann::ordered_json::array();
    for (std::size_t b = 0; b < spec.blocks.size(); ++b) {
        const auto& block = spec.blocks[b];
        bodies.push_back({{"name", fmt::format("block[{}]", b + 1)},
                          {"material", spec.materials[block.material].name},
                          {"kind", "block"},
                          {"volume_declared", model::volume(block.shape)}});
    }
    j["bodies"] = bodies;
    nlohmann::ordered_json volumes;
    for (index_t k = 0; k < nmat; ++k) volumes[spec.materials[k].name] = kept[k];
    j["volume_mesh"] = volumes;
    io::write_text_atomically(out / "prepare.json", j.dump(2) + "\n");

    if (!spec.resolution.empty()) fmt::print("{}: {}\n", spec.info.name, describe_resolution(spec));
    fmt::print("prepared {}: {} nodes, {} kept tets -> {}\n", spec.info.name, s.cloud.size(),
               m.kept_count(), (out / "initial.vtu").string());
    return 0;
}

int run(const std::filesystem::path& case_file, const std::filesystem::path& out,
        const CommonOptions& options, const RunCommandOptions& run_options) {
    model::CaseSpec loaded = io::load_case(case_file, options.resolution);
    // Said before the run, not only in summary.json: a log shows at once which one is running.
    if (!loaded.resolution.empty()) {
        fmt::print("{}: {}\n", loaded.info.name, describe_resolution(loaded));
        std::fflush(stdout);
    }
    const std::string hash = case_hash(case_file, loaded.resolution);
    if (run_options.restart) check_checkpoint_resolution(out / "checkpoint.h5", loaded, hash);
    const std::string resume_flags =
        loaded.resolution.empty() ? std::string() : " --resolution " + loaded.resolution;
    const ThreadLimit limit(options.threads);
    sim::RunOptions ro;
    ro.out = out;
    ro.threads = limit.threads();
    ro.end_time = run_options.end_time;
    ro.progress = !run_options.quiet;
    ro.progress_terminal = isatty(fileno(stderr)) != 0;
    ro.case_hash = hash;
    ro.restart = run_options.restart;
    // A [gis] case is prepared into OUT first (as `frana prepare` does); its outputs then carry
    // the origin and CRS of the prepared grid.
    InitialState s = [&] {
        if (!loaded.gis) return build_initial_state(std::move(loaded), limit.threads());
        GisRunState g = gis_run_state(std::move(loaded), out, limit.threads());
        ro.georeference = std::move(g.georeference);
        std::fflush(stdout);
        return std::move(g.state);
    }();
    sim::Simulation simulation(std::move(s.spec), std::move(s.cloud), std::move(s.solids),
                               std::move(s.mesher), ro);
    const sim::RunSummary r = simulation.run();
    const auto& spec = simulation.spec();
    fmt::print("{}: {} steps to t = {:.6g} s in {:.1f} s, {:.2f} us per node-step ({} threads)\n",
               spec.info.name, r.steps, r.end_time, r.wall_seconds, r.us_per_node_step(),
               limit.threads());
    for (index_t k = 0; k < spec.materials.size(); ++k) {
        const real v0 = r.volume_start[static_cast<std::size_t>(k)];
        const real v1 = r.volume_end[static_cast<std::size_t>(k)];
        fmt::print("  {:<12} volume {:.6g} -> {:.6g} m3 ({:+.3f} %)", spec.materials[k].name, v0,
                   v1, v0 > 0 ? 100 * (v1 / v0 - 1) : 0.0);
        const auto u = static_cast<std::size_t>(k);
        const real gone = r.outflow[u];
        if (gone > 0)
            fmt::print(", {:.6g} m3 left the area ({:+.3f} % with it)", gone,
                       v0 > 0 ? 100 * ((v1 + gone) / v0 - 1) : 0.0);
        fmt::print("\n");
        // Where it went (sim/volume_ledger.hpp): the parts of the change of kept + flying +
        // outflow.
        if (u < r.ledger.start().size() && r.ledger.start()[u] > 0) {
            const real start = r.ledger.start()[u];
            const real flying = u < r.flying_end.size() ? r.flying_end[u] : 0;
            fmt::print("  {:<12} ledger {:+.3f} %: solver {:+.3f} %, remesh {:+.3f} %, flying "
                       "{:.3f} %\n",
                       "", 100 * (r.ledger.total()[u] / start - 1),
                       100 * r.ledger.solver()[u] / start, 100 * r.ledger.remesh()[u] / start,
                       100 * flying / start);
        }
    }
    for (const auto& w : r.warnings) fmt::print("  warning: {}\n", w);
    fmt::print("  outputs in {}\n", out.string());
    if (r.status == "stopped") {
        std::fprintf(stderr,
                     "frana: stopped at t = %.6g s (step %lld), checkpoint written; resume with: "
                     "frana run %s -o %s%s --restart\n",
                     r.end_time, static_cast<long long>(r.steps), case_file.c_str(), out.c_str(),
                     resume_flags.c_str());
        return exit_code::stopped;
    }
    return exit_code::ok;
}

} // namespace frana::app
