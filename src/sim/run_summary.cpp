#include "sim/run_summary.hpp"

#include <cmath>
#include <cstddef>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/memory_budget.hpp"
#include "frana/version.hpp"
#include "io/atomic_file.hpp"

namespace frana::sim {

RunSummary RunSummary::of(const RunState& state, std::vector<real> volume_end,
                          std::vector<real> flying_end) {
    RunSummary s;
    s.status = state.status;
    s.end_time = state.time;
    s.steps = state.step;
    s.nodes_max = state.nodes_max;
    s.node_steps = state.node_steps;
    s.wall_seconds = state.wall_seconds;
    s.timings = state.timings;
    s.volume_start = state.volume_start;
    s.volume_end = std::move(volume_end);
    s.flying_end = std::move(flying_end);
    s.ledger = state.ledger;
    s.outflow = state.outflow;
    s.left_domain = state.left_domain;
    s.warnings = state.warnings;
    s.failure = state.failure;
    s.resumed_from = state.resumed_from;
    s.restarts = state.restarts;
    s.retries = state.retries;
    s.checkpoint_time = state.checkpoint_time;
    s.peak_resident_bytes = frana::peak_resident_bytes();
    return s;
}

namespace {

nlohmann::ordered_json volumes_json(const std::vector<real>& v, const model::MaterialTable& m) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (index_t k = 0; k < m.size(); ++k) j[m[k].name] = v[static_cast<std::size_t>(k)];
    return j;
}

nlohmann::ordered_json json_number(real x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

} // namespace

void write_summary(const std::filesystem::path& file, const model::CaseSpec& spec,
                   const RunSummary& s, const ProbeSet& probes, const Envelope& envelope,
                   int threads) {
    nlohmann::ordered_json j;
    j["case"] = spec.info.name;
    j["resolution"] = spec.resolution.empty() ? nullptr : nlohmann::ordered_json(spec.resolution);
    j["version"] = version_string;
    j["status"] = s.status;
    j["end_time"] = s.end_time;
    j["steps"] = s.steps;
    j["nodes_max"] = s.nodes_max;
    j["threads"] = threads;
    j["wall_seconds"] = s.wall_seconds;
    j["us_per_node_step"] = s.us_per_node_step();
    // Per active node, as us_per_node_step; the memory guard's figure is per node of the whole
    // cloud (core/memory_budget.hpp).
    j["memory"] = {{"peak_resident_bytes", s.peak_resident_bytes},
                   {"bytes_per_node", s.nodes_max > 0 ? s.peak_resident_bytes / s.nodes_max : 0.0}};
    j["timings"] = {{"tessellation", s.timings.tessellation},
                    {"assembly", s.timings.assembly},
                    {"solve", s.timings.solve},
                    {"output", s.timings.output},
                    {"other", s.timings.other}};
    j["volume_start"] = volumes_json(s.volume_start, spec.materials);
    j["volume_end"] = volumes_json(s.volume_end, spec.materials);
    nlohmann::ordered_json change = nlohmann::ordered_json::object();
    for (index_t k = 0; k < spec.materials.size(); ++k) {
        const real v0 = s.volume_start[static_cast<std::size_t>(k)];
        const real v1 = s.volume_end[static_cast<std::size_t>(k)];
        change[spec.materials[k].name] = json_number(v0 > 0 ? v1 / v0 - 1 : 0);
    }
    j["volume_change"] = change;
    // What left the domain and what flies is gone from the kept volume but was not lost by the
    // scheme: the balance adds both back.
    nlohmann::ordered_json outflow = nlohmann::ordered_json::object();
    nlohmann::ordered_json balance = nlohmann::ordered_json::object();
    nlohmann::ordered_json ledger = nlohmann::ordered_json::object();
    for (index_t k = 0; k < spec.materials.size(); ++k) {
        const auto u = static_cast<std::size_t>(k);
        const std::string& name = spec.materials[k].name;
        const real v0 = s.volume_start[u];
        const real out = u < s.outflow.size() ? s.outflow[u] : 0;
        const real flying = u < s.flying_end.size() ? s.flying_end[u] : 0;
        outflow[name] = json_number(out);
        balance[name] = json_number(v0 > 0 ? (s.volume_end[u] + flying + out) / v0 - 1 : 0);
        if (u >= s.ledger.start().size()) continue;
        const real start = s.ledger.start()[u];
        const auto relative = [start](real v) { return json_number(start > 0 ? v / start : 0); };
        ledger[name] = {{"start", start},
                        {"kept", s.volume_end[u]},
                        {"flying", flying},
                        {"outflow", out},
                        {"solver", s.ledger.solver()[u]},
                        {"remesh", s.ledger.remesh()[u]},
                        {"change", relative(s.ledger.total()[u] - start)},
                        {"solver_change", relative(s.ledger.solver()[u])},
                        {"remesh_change", relative(s.ledger.remesh()[u])},
                        {"added", static_cast<index_t>(s.ledger.added()[u])},
                        {"removed", static_cast<index_t>(s.ledger.removed()[u])}};
    }
    j["outflow"] = outflow;
    j["left_domain"] = s.left_domain;
    j["volume_balance"] = balance;
    j["volume_ledger"] = ledger;
    nlohmann::ordered_json pj = nlohmann::ordered_json::object();
    for (const auto& c : probes.summary())
        pj[c.column] = {{"min", json_number(c.min)},
                        {"max", json_number(c.max)},
                        {"final", json_number(c.final)}};
    j["probes"] = pj;
    if (!envelope.empty()) {
        const EnvelopeTimings& t = envelope.timings();
        j["envelope"] = {{"basal_nodes", envelope.rows()},
                         {"updates", t.updates},
                         {"us_per_update", t.updates > 0 ? 1e6 * t.seconds / t.updates : 0.0}};
    }
    j["warnings"] = s.warnings;
    if (!s.failure.empty()) j["failure"] = s.failure;
    if (s.resumed_from) j["resumed_from"] = *s.resumed_from;
    j["restarts"] = s.restarts;
    j["retries"] = s.retries;
    j["checkpoint_time"] = s.checkpoint_time ? json_number(*s.checkpoint_time) : nullptr;
    io::write_text_atomically(file, j.dump(2) + "\n");
}

} // namespace frana::sim
