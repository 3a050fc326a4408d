#include "sim/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <map>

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
    [[nodiscard]] real scalar(const std::string& name) const { return get(name, 1).front(); }

private:
    std::string file_;
    std::map<std::string, std::vector<real>> by_name_;
};

} // namespace

void write_checkpoint(const fs::path& file, const model::CaseSpec& spec,
                      const std::string& case_hash, const model::ParticleCloud& cloud,
                      const RunProgress& p, const ProbeState& probes) {
    io::StateHeader header;
    header.case_name = spec.info.name;
    header.case_hash = case_hash;
    header.time = p.time;
    header.step = p.step;
    header.dt = p.dt;
    header.material_names = material_names(spec);
    const auto one = [](const char* name, real value) { return io::SolverArray{name, 1, {value}}; };
    const RunTimings& t = p.timings;
    const std::vector<io::SolverArray> arrays{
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
        {"probes.state", 1, {static_cast<real>(probes.samples), probes.time}},
        {"probes.row", 1, probes.row},
        {"probes.min", 1, probes.min},
        {"probes.max", 1, probes.max},
    };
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
    RunProgress& p = c.progress;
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
    p.wall_seconds = counters[2];
    p.restarts = static_cast<index_t>(counters[3]);
    const auto& t = a.get("run.timings", 5);
    p.timings = {t[0], t[1], t[2], t[3], t[4]};
    p.volume_start = a.get("run.volume_start", static_cast<std::size_t>(spec.materials.size()));

    const ProbeSet probes(spec);
    const std::size_t columns = probes.columns().size();
    const auto& ps = a.get("probes.state", 2);
    c.probes.samples = static_cast<index_t>(ps[0]);
    c.probes.time = ps[1];
    c.probes.row = a.get("probes.row", columns);
    c.probes.min = a.get("probes.min", columns);
    c.probes.max = a.get("probes.max", columns);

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
