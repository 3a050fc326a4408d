// [resolution] of the case file: named sets of spacing and time steps, one of them applied.
#include "io/case_toml_sections.hpp"

#include <string>
#include <utility>

#include <fmt/format.h>

namespace frana::io::case_toml {

namespace {

model::Resolution read_resolution(const Table& t, std::string name) {
    t.allow_only({"spacing", "dt", "dt_max", "end"});
    model::Resolution r;
    r.name = std::move(name);
    for (auto [k, out] : {std::pair{"spacing", &r.spacing}, std::pair{"dt", &r.dt},
                          std::pair{"dt_max", &r.dt_max}, std::pair{"end", &r.end}})
        if (t.has(k)) *out = t.required_number(k, positive);
    return r;
}

} // namespace

Resolutions read_resolutions(const Table& top) {
    Resolutions res;
    const auto t = top.optional_sub("resolution");
    if (!t) return res;
    const toml::node* default_node = nullptr;
    for (const auto& [k, n] : t->in_file_order()) {
        if (k == "default") {
            default_node = n;
            continue;
        }
        if (k.empty())
            t->fail_here("has a resolution named \"\"", "a name such as quick = {spacing = ...}");
        const std::string path = t->key(k);
        const Table entry(t->reader(), t->reader().table(*n, path), path);
        res.list.push_back(read_resolution(entry, k));
    }
    if (res.list.empty())
        t->fail_here("lists no resolution",
                     "at least one NAME = {spacing, dt, dt_max, end}, e.g. quick = {spacing = "
                     "0.02}");
    if (default_node != nullptr) {
        const std::string valid = "the name of a listed resolution: one of " + res.names();
        res.default_name = t->reader().string(*default_node, t->key("default"));
        if (!res.find(res.default_name))
            t->fail("default", fmt::format("unknown resolution \"{}\"", res.default_name), valid);
    }
    return res;
}

/// The resolution that `wanted` (the --resolution flag) names; without the flag the default,
/// else the first listed; none for a case without [resolution].
std::optional<std::size_t> choose_resolution(const Reader& reader, const Resolutions& res,
                                             std::string_view wanted) {
    if (wanted.empty()) {
        if (res.list.empty()) return std::nullopt;
        return res.default_name.empty() ? 0 : *res.find(res.default_name);
    }
    if (res.list.empty())
        reader.fail(
            "--resolution",
            fmt::format("\"{}\" asked for, but the case has no [resolution] section", wanted),
            "no --resolution for this case, or a [resolution] section that lists it");
    const auto i = res.find(wanted);
    if (!i)
        reader.fail("--resolution", fmt::format("unknown resolution \"{}\"", wanted),
                    "one of " + res.names());
    return i;
}

/// Every listed resolution, merged with [numerics] and [time], must give a spacing and
/// dt <= dt_max, so that the case is valid or not whichever one --resolution picks.
/// `spacing` is the spacing of [numerics] or [gis] (0 if neither gives one).
void check_resolutions(const Reader& reader, const Resolutions& res, const model::TimeSpec& time,
                       bool time_dt_max_given, real spacing, real h_gis) {
    for (const model::Resolution& r : res.list) {
        const std::string at = "resolution." + r.name;
        if (!r.spacing && spacing == 0)
            reader.fail(at, "gives no spacing, and [numerics] gives none either",
                        fmt::format("spacing = h in {}, or numerics.spacing", at));
        if (r.spacing && h_gis > 0 && *r.spacing != h_gis)
            reader.fail(at + ".spacing",
                        fmt::format("{} differs from gis.spacing = {}", *r.spacing, h_gis),
                        "the same spacing as gis.spacing, or no gis.spacing (each resolution "
                        "then gives it)");
        const real dt = r.dt.value_or(time.dt);
        const real dt_max = r.dt_max.value_or(time.dt_max);
        if (dt_max >= dt) continue;
        if (r.dt_max)
            reader.fail(at + ".dt_max",
                        fmt::format("{} is smaller than dt = {} ({})", dt_max, dt,
                                    r.dt ? at + ".dt" : "time.dt"),
                        "a number >= dt");
        if (r.dt)
            reader.fail(at + ".dt",
                        fmt::format("{} is larger than time.dt_max = {}{}", dt, dt_max,
                                    time_dt_max_given ? "" : " (the default)"),
                        fmt::format("a number <= time.dt_max, or a dt_max in {}", at));
        fail_dt_max_below_dt(reader, dt_max, time_dt_max_given, dt);
    }
}

void fail_dt_max_below_dt(const Reader& reader, real dt_max, bool given, real dt) {
    reader.fail(
        "time.dt_max",
        fmt::format("{}{} is smaller than time.dt = {}", dt_max, given ? "" : " (the default)", dt),
        "a number >= time.dt");
}

void apply_resolution(const model::Resolution& r, model::CaseSpec& spec) {
    if (r.spacing) spec.numerics.spacing = *r.spacing;
    if (r.dt) spec.time.dt = *r.dt;
    if (r.dt_max) spec.time.dt_max = *r.dt_max;
    if (r.end) spec.time.end = *r.end;
    spec.resolution = r.name;
}

} // namespace frana::io::case_toml
