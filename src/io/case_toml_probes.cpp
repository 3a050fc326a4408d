// [[probe]] of the case file: the time series a run writes to probes.csv.
#include "io/case_toml_sections.hpp"

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace frana::io::case_toml {

namespace {

/// A probe's name becomes a probes.csv column (or the prefix of three): no separator, quote,
/// blank or control character may appear in it.
bool usable_as_column(std::string_view name) {
    return std::none_of(name.begin(), name.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return c == ',' || c == '"' || c == '\'' || u <= 0x20 || u == 0x7f;
    });
}

/// Fails if the table holds `k` while the probe is of a kind `k` does not apply to.
void forbid_for_kind(const Table& t, std::string_view k, model::ProbeKind kind,
                     std::initializer_list<model::ProbeKind> owners) {
    if (!t.has(k) || std::find(owners.begin(), owners.end(), kind) != owners.end()) return;
    std::string kinds;
    for (model::ProbeKind o : owners)
        kinds += fmt::format("{}{}", kinds.empty() ? "" : ", ", model::to_string(o));
    t.fail(k, fmt::format("does not apply to a {} probe", model::to_string(kind)),
           fmt::format("{} only with kind = {}", k, kinds));
}

/// A runup probe: a water material, the segment `line` and the `width` of the strip around it;
/// the heights it reads are those of basal nodes, so the case needs a sliding surface.
void read_runup(const Table& t, const model::CaseSpec& spec, model::ProbeSpec& p) {
    if (spec.basal.empty())
        t.fail("kind", "a runup probe reads the wetted basal nodes, but the case has no [[basal]]",
               "a [[basal]] sliding surface (or surface = \"gis\")");
    if (!spec.materials[p.material].water)
        t.fail("material",
               fmt::format("material \"{}\" is not water", spec.materials[p.material].name),
               "a material with water = true (or the material of a [[gis.reservoir]])");
    const std::string valid = "[[x0, y0], [x1, y1]]: the two ends of a horizontal segment";
    const toml::node& n = t.required("line", valid);
    const auto* a = n.as_array();
    if (a == nullptr) t.reader().wrong_type(n, t.key("line"), valid);
    if (a->size() != 2)
        t.fail("line", fmt::format("has {} point{}", a->size(), a->size() == 1 ? "" : "s"), valid);
    for (std::size_t k = 0; k < 2; ++k) {
        const auto end =
            t.reader().vector<2>(*a->get(k), fmt::format("{}[{}]", t.key("line"), k + 1), valid);
        p.line[k] = {end[0], end[1]};
    }
    p.width = spec.numerics.spacing;
    t.read("width", positive, p.width);
}

} // namespace

model::ProbeSpec read_probe(const Table& t, const model::CaseSpec& spec) {
    using model::ProbeKind;
    t.allow_only({"name", "kind", "material", "axis", "point", "radius", "wall", "line", "width"});
    model::ProbeSpec p;
    p.name = t.required_name("name");
    if (!usable_as_column(p.name))
        t.fail("name", fmt::format("\"{}\" cannot be a probes.csv column", p.name),
               "a name without commas, quotes or whitespace");
    const std::string kind = t.required_choice(
        "kind", {"front", "gauge", "force", "volume", "kinetic", "centroid", "runup"});
    for (ProbeKind k : {ProbeKind::front, ProbeKind::gauge, ProbeKind::force, ProbeKind::volume,
                        ProbeKind::kinetic, ProbeKind::centroid, ProbeKind::runup})
        if (model::to_string(k) == kind) p.kind = k;

    forbid_for_kind(t, "material", p.kind,
                    {ProbeKind::front, ProbeKind::gauge, ProbeKind::volume, ProbeKind::kinetic,
                     ProbeKind::centroid, ProbeKind::runup});
    forbid_for_kind(t, "axis", p.kind, {ProbeKind::front});
    forbid_for_kind(t, "point", p.kind, {ProbeKind::gauge});
    forbid_for_kind(t, "radius", p.kind, {ProbeKind::gauge});
    forbid_for_kind(t, "wall", p.kind, {ProbeKind::force});
    forbid_for_kind(t, "line", p.kind, {ProbeKind::runup});
    forbid_for_kind(t, "width", p.kind, {ProbeKind::runup});

    if (model::needs_material(p.kind)) p.material = read_material_name(t, spec.materials);
    if (const auto* n = t.get("axis")) {
        const std::string axis =
            t.reader().choice(*n, t.key("axis"), {"x", "y", "z", "-x", "-y", "-z"});
        p.minimum = axis.front() == '-';
        p.axis = axis.back() - 'x';
    }
    if (p.kind == ProbeKind::gauge) {
        p.point = read_point(t, "point");
        p.radius = 2 * spec.numerics.spacing;
        t.read("radius", positive, p.radius);
    }
    if (p.kind == ProbeKind::runup) read_runup(t, spec, p);
    if (p.kind == ProbeKind::force) {
        const toml::node& n = t.required("wall", "the 1-based index of a [[wall]]");
        const auto walls = static_cast<std::int64_t>(spec.walls.size());
        if (walls == 0)
            t.fail("wall", "the case declares no [[wall]]", "the 1-based index of a [[wall]]");
        p.wall = static_cast<index_t>(t.reader().integer(n, t.key("wall"), 1, walls) - 1);
    }
    return p;
}

/// Probe names are unique, and so are the probes.csv columns they make, "time" included
/// (a probe "F.x" would clash with the first column of a force probe "F").
void check_probe_columns(const std::vector<Table>& entries,
                         const std::vector<model::ProbeSpec>& probes) {
    std::vector<std::pair<std::string, std::size_t>> owners; // column, probe
    for (std::size_t i = 0; i < probes.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j)
            if (probes[j].name == probes[i].name)
                entries[i].fail("name",
                                fmt::format("probe \"{}\" is declared twice (first as probe[{}])",
                                            probes[i].name, j + 1),
                                "a unique name");
        for (const std::string& column : model::column_names(probes[i])) {
            if (column == "time")
                entries[i].fail("name", "\"time\" is the first column of probes.csv",
                                "another name");
            for (const auto& [other, j] : owners)
                if (other == column)
                    entries[i].fail("name",
                                    fmt::format("column \"{}\" is also a column of probe[{}] "
                                                "\"{}\"",
                                                column, j + 1, probes[j].name),
                                    "a name whose probes.csv columns are new");
            owners.emplace_back(column, i);
        }
    }
}

} // namespace frana::io::case_toml
