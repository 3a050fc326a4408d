#include "sim/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "io/state_h5.hpp"

namespace frana::sim {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> material_names(const model::CaseSpec& spec) {
    std::vector<std::string> names;
    for (const auto& m : spec.materials) names.push_back(m.name);
    return names;
}

/// The /solver arrays of a checkpoint by name, with checked lengths.
class Arrays {
public:
    Arrays(const fs::path& file, std::vector<io::SolverArray> arrays) : file_(file.string()) {
        for (auto& a : arrays) by_name_[a.name] = std::move(a.values);
    }
    [[nodiscard]] const std::vector<real>& get(const std::string& name, std::size_t size) const {
        const auto it = by_name_.find(name);
        if (it == by_name_.end())
            throw_input_error(file_, "/solver/" + name,
                              "missing: not a checkpoint written by frana run",
                              "the OUT/checkpoint.h5 of a run of this case");
        if (it->second.size() != size)
            throw_input_error(file_, "/solver/" + name,
                              fmt::format("has {} values", it->second.size()),
                              fmt::format("{} for this case", size));
        return it->second;
    }
    /// An array of any number of rows of `columns` values.
    [[nodiscard]] const std::vector<real>& rows(const std::string& name,
                                                std::size_t columns) const {
        const auto it = by_name_.find(name);
        if (it == by_name_.end())
            throw_input_error(file_, "/solver/" + name, "missing",
                              "the OUT/checkpoint.h5 of a run of this case");
        if (it->second.size() % columns != 0)
            throw_input_error(file_, "/solver/" + name,
                              fmt::format("has {} values", it->second.size()),
                              fmt::format("a multiple of {}", columns));
        return it->second;
    }
    [[nodiscard]] real scalar(const std::string& name) const { return get(name, 1).front(); }
    [[nodiscard]] bool has(const std::string& name) const { return by_name_.contains(name); }

private:
    std::string file_;
    std::map<std::string, std::vector<real>> by_name_;
};

/// run.outflow: the volume per material (none recorded: zero), then the number of particles.
std::vector<real> outflow_values(const RunState& p, index_t materials) {
    std::vector<real> v(static_cast<std::size_t>(materials), 0.0);
    std::copy_n(p.outflow.begin(), std::min(p.outflow.size(), v.size()), v.begin());
    v.push_back(static_cast<real>(p.left_domain));
    return v;
}

index_t basal_count(const model::ParticleCloud& cloud) {
    return cloud.count(model::NodeFlag::basal);
}

/// The envelope arrays of a checkpoint (checkpoint.hpp) for n basal nodes and k materials.
void add_envelope(std::vector<io::SolverArray>& arrays, const EnvelopeState& e, std::size_t n,
                  index_t k) {
    const std::size_t nk = n * static_cast<std::size_t>(k);
    const auto check = [&](const char* name, std::size_t size, std::size_t expected) {
        if (size != expected)
            throw std::invalid_argument(fmt::format(
                "checkpoint: envelope {} has {} values for {} basal nodes and {} materials "
                "(expected {})",
                name, size, n, k, expected));
    };
    check("initial_water_elevation", e.initial_water_elevation.size(), n);
    check("max_surface_elevation", e.max_surface_elevation.size(), n);
    check("max_speed", e.max_speed.size(), n);
    check("wetted", e.wetted.size(), n);
    check("max_flow_height", e.max_flow_height.size(), nk);
    check("flow_height", e.flow_height.size(), nk);
    check("arrival_time", e.arrival_time.size(), nk);
    arrays.push_back({"envelope.state", 1, {e.started ? 1.0 : 0.0, e.time, e.still_water_level}});
    arrays.push_back({"envelope.initial_water_elevation", 1, e.initial_water_elevation});
    arrays.push_back({"envelope.max_surface_elevation", 1, e.max_surface_elevation});
    arrays.push_back({"envelope.max_speed", 1, e.max_speed});
    arrays.push_back({"envelope.wetted", 1, std::vector<real>(e.wetted.begin(), e.wetted.end())});
    arrays.push_back({"envelope.max_flow_height", k, e.max_flow_height});
    arrays.push_back({"envelope.flow_height", k, e.flow_height});
    arrays.push_back({"envelope.arrival_time", k, e.arrival_time});
}

EnvelopeState read_envelope_state(const Arrays& a, const std::string& file, std::size_t n,
                                  index_t k) {
    const std::size_t nk = n * static_cast<std::size_t>(k);
    EnvelopeState e;
    const auto& s = a.get("envelope.state", 3);
    e.started = s[0] != 0;
    e.time = s[1];
    e.still_water_level = s[2];
    e.initial_water_elevation = a.get("envelope.initial_water_elevation", n);
    e.max_surface_elevation = a.get("envelope.max_surface_elevation", n);
    e.max_speed = a.get("envelope.max_speed", n);
    for (real w : a.get("envelope.wetted", n)) {
        if (w != 0 && w != 1)
            throw_input_error(file, "/solver/envelope.wetted", fmt::format("has the value {}", w),
                              "0 or 1");
        e.wetted.push_back(w != 0 ? 1 : 0);
    }
    e.max_flow_height = a.get("envelope.max_flow_height", nk);
    e.flow_height = a.get("envelope.flow_height", nk);
    e.arrival_time = a.get("envelope.arrival_time", nk);
    return e;
}

void add_advected(std::vector<io::SolverArray>& arrays, const mesh::AdvectedDomainData& d) {
    io::SolverArray x{"mesh.advected_positions", 3, {}}, tets{"mesh.advected_tets", 4, {}},
        index{"mesh.advected_index", 1, {}};
    x.values.reserve(3 * d.x.size());
    for (const Vec3& p : d.x) x.values.insert(x.values.end(), {p.x(), p.y(), p.z()});
    tets.values.reserve(4 * d.tets.size());
    for (const Tet& t : d.tets)
        for (index_t v : t) tets.values.push_back(static_cast<real>(v));
    index.values.reserve(d.captured_of.size());
    for (index_t c : d.captured_of)
        index.values.push_back(c == invalid_index ? -1.0 : static_cast<real>(c));
    arrays.push_back(std::move(x));
    arrays.push_back(std::move(tets));
    arrays.push_back(std::move(index));
}

/// An index stored as a double: a whole number in [lo, hi), else the file is refused.
index_t stored_index(real v, index_t lo, index_t hi, const std::string& file, const char* array) {
    if (!(v >= lo && v < hi && v == std::floor(v)))
        throw_input_error(file, std::string("/solver/") + array, fmt::format("holds {}", v),
                          fmt::format("whole numbers in [{}, {})", lo, hi));
    return static_cast<index_t>(v);
}

mesh::AdvectedDomainData read_advected(const Arrays& a, const std::string& file,
                                       index_t cloud_size) {
    mesh::AdvectedDomainData d;
    const auto& x = a.rows("mesh.advected_positions", 3);
    for (std::size_t k = 0; k < x.size(); k += 3) d.x.emplace_back(x[k], x[k + 1], x[k + 2]);
    const auto m = static_cast<index_t>(d.x.size());
    const auto& tets = a.rows("mesh.advected_tets", 4);
    for (std::size_t k = 0; k < tets.size(); k += 4) {
        Tet t;
        for (int j = 0; j < 4; ++j)
            t[j] = stored_index(tets[k + j], 0, m, file, "mesh.advected_tets");
        d.tets.push_back(t);
    }
    for (real c : a.get("mesh.advected_index", static_cast<std::size_t>(cloud_size)))
        d.captured_of.push_back(c == -1.0 ? invalid_index
                                          : stored_index(c, 0, m, file, "mesh.advected_index"));
    return d;
}

} // namespace

void write_checkpoint(const fs::path& file, const model::CaseSpec& spec,
                      const std::string& case_hash, const model::ParticleCloud& cloud,
                      const RunState& p, const ProbeState& probes, const EnvelopeState* envelope,
                      const mesh::AdvectedDomainData* advected) {
    io::StateHeader header;
    header.case_name = spec.info.name;
    header.case_hash = case_hash;
    header.time = p.time;
    header.step = p.step;
    header.dt = p.dt;
    header.material_names = material_names(spec);
    const auto one = [](const char* name, real value) { return io::SolverArray{name, 1, {value}}; };
    const RunTimings& t = p.timings;
    std::vector<io::SolverArray> arrays{
        one("run.next_output", p.next_output),
        one("run.next_checkpoint", p.next_checkpoint),
        one("run.courant_h", p.courant_h),
        one("run.speed_limit", p.speed_limit),
        {"run.counters",
         1,
         {p.node_steps, static_cast<real>(p.nodes_max), p.wall_seconds,
          static_cast<real>(p.restarts)}},
        {"run.timings", 1, {t.tessellation, t.assembly, t.solve, t.output, t.other}},
        {"run.volume_start", 1, p.volume_start},
        {"run.outflow", 1, outflow_values(p, spec.materials.size())},
        {"probes.state", 1, {static_cast<real>(probes.samples), probes.time}},
        {"probes.row", 1, probes.row},
        {"probes.min", 1, probes.min},
        {"probes.max", 1, probes.max},
    };
    if (!p.ledger.empty()) arrays.push_back({"run.volume_ledger", 1, p.ledger.values()});
    if (envelope != nullptr)
        add_envelope(arrays, *envelope, static_cast<std::size_t>(basal_count(cloud)),
                     spec.materials.size());
    if (advected != nullptr && !advected->tets.empty()) add_advected(arrays, *advected);
    const std::vector<io::TextList> text{{"warnings", p.warnings}};
    io::write_state(file, header, cloud, arrays, text);
}

Checkpoint read_checkpoint(const fs::path& file, const model::CaseSpec& spec,
                           const std::string& case_hash) {
    io::State state = io::read_state(file);
    const io::StateHeader& h = state.header;
    const std::string name = file.string();
    if (h.case_hash != case_hash)
        throw InputError(fmt::format(
            "{}: written for a case file with hash {}, but {} has hash {} (the case changed "
            "since); run without --restart to start again, or restore that case file",
            name, h.case_hash, spec.file.string(), case_hash));
    if (h.material_names != material_names(spec))
        throw_input_error(name, "/materials", "not the materials of the case",
                          fmt::format("{}", fmt::join(material_names(spec), ", ")));
    if (!(std::isfinite(h.time) && h.time >= 0 && h.step >= 0 && std::isfinite(h.dt) && h.dt > 0))
        throw_input_error(name, "/", fmt::format("time {}, step {}, dt {}", h.time, h.step, h.dt),
                          "time >= 0, step >= 0, dt > 0");

    const Arrays a(file, std::move(state.solver));
    Checkpoint c;
    c.frana_version = h.frana_version;
    RunState& p = c.state;
    p.time = h.time;
    p.step = static_cast<index_t>(h.step);
    p.dt = h.dt;
    p.next_output = a.scalar("run.next_output");
    p.next_checkpoint = a.scalar("run.next_checkpoint");
    p.courant_h = a.scalar("run.courant_h");
    p.speed_limit = a.scalar("run.speed_limit");
    const auto& counters = a.get("run.counters", 4);
    p.node_steps = counters[0];
    p.nodes_max = static_cast<index_t>(counters[1]);
    p.wall_seconds = p.wall_earlier = counters[2];
    p.restarts = static_cast<index_t>(counters[3]);
    const auto& t = a.get("run.timings", 5);
    p.timings = {t[0], t[1], t[2], t[3], t[4]};
    const auto nmat = static_cast<std::size_t>(spec.materials.size());
    p.volume_start = a.get("run.volume_start", nmat);
    p.outflow.assign(nmat, 0);
    if (a.has("run.outflow")) {
        const auto& o = a.get("run.outflow", nmat + 1);
        std::copy(o.begin(), o.begin() + static_cast<std::ptrdiff_t>(nmat), p.outflow.begin());
        p.left_domain = static_cast<index_t>(o[nmat]);
    }
    // Checkpoints written before the ledger existed have none: the run starts one on resuming.
    if (a.has("run.volume_ledger"))
        p.ledger =
            VolumeLedger::from_values(a.get("run.volume_ledger", 6 * nmat), spec.materials.size());

    const ProbeSet probes(spec);
    const std::size_t columns = probes.columns().size();
    const auto& ps = a.get("probes.state", 2);
    c.probes.samples = static_cast<index_t>(ps[0]);
    c.probes.time = ps[1];
    c.probes.row = a.get("probes.row", columns);
    c.probes.min = a.get("probes.min", columns);
    c.probes.max = a.get("probes.max", columns);

    const index_t basal = basal_count(state.cloud);
    if (basal > 0 && a.has("envelope.state"))
        c.envelope =
            read_envelope_state(a, name, static_cast<std::size_t>(basal), spec.materials.size());

    if (a.has("mesh.advected_tets")) c.advected = read_advected(a, name, state.cloud.size());

    for (auto& list : state.text)
        if (list.name == "warnings") p.warnings = std::move(list.values);
    c.cloud = std::move(state.cloud);
    if (c.cloud.empty()) throw_input_error(name, "/particles", "no nodes", "the nodes of a run");
    // The solver and the force probes index the walls by these ids: a file that passed its
    // hash check was written for this case, but a hand-made one must not index out of range.
    for (index_t i = 0; i < c.cloud.size(); ++i) {
        const index_t b = c.cloud.boundary()[i];
        if (c.cloud.has(i, model::NodeFlag::wall) && b >= 0 &&
            static_cast<std::size_t>(b) >= spec.walls.size())
            throw_input_error(name, "/particles/boundary",
                              fmt::format("node {} is on wall {}, but the case has {}", i, b + 1,
                                          spec.walls.size()),
                              "the walls of the case");
    }
    return c;
}

} // namespace frana::sim
