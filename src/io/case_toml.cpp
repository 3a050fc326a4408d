// The case file's entry points and the order of its sections; the sections themselves are read
// in io/case_toml_*.cpp.
#include "io/case_toml.hpp"

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "io/case_toml_reader.hpp"
#include "io/case_toml_sections.hpp"

namespace frana::io::case_toml {
namespace {

model::CaseInfo read_info(const Table& t) {
    t.allow_only({"name", "description"});
    model::CaseInfo info;
    info.name = t.required_name("name");
    t.read("description", info.description);
    return info;
}

/// A [gis] case builds its bodies and walls from files; primitives would need local coordinates
/// that only `frana prepare` fixes (the origin).
void reject_primitives_with_gis(const Table& top) {
    if (!top.has("gis")) return;
    for (std::string_view k : {"block", "wall"})
        if (top.has(k))
            top.fail(k, fmt::format("[[{}]] cannot be combined with [gis]", k),
                     k == "block" ? "[[gis.release]] or [[gis.reservoir]]" : "[[gis.wall]]");
}

model::CaseSpec read_case(const Reader& reader, const toml::table& root,
                          const std::filesystem::path& file, std::string_view resolution) {
    const Table top(reader, root, "");
    top.allow_only({"case", "time", "output", "numerics", "gravity", "material", "block", "wall",
                    "probe", "gis", "basal", "resolution"});
    reject_primitives_with_gis(top);
    model::CaseSpec spec;
    spec.file = file;
    spec.info = read_info(top.sub("case"));
    const Resolutions res = read_resolutions(top);
    const std::optional<std::size_t> chosen = choose_resolution(reader, res, resolution);
    const auto time = top.optional_sub("time");
    if (time) spec.time = read_time(*time, res.list.empty());
    if (const auto t = top.optional_sub("output")) spec.output = read_output(*t);
    const real h_gis = gis_spacing(top, res);
    // [numerics] may be left out when [gis] or every resolution gives the spacing.
    if (top.has("numerics") || (h_gis == 0 && !res.all_give_spacing()))
        spec.numerics = read_numerics(top.sub("numerics"), h_gis);
    if (spec.numerics.spacing == 0) spec.numerics.spacing = h_gis;
    check_resolutions(reader, res, spec.time, time && time->has("dt_max"), spec.numerics.spacing,
                      h_gis);
    if (chosen) apply_resolution(res.list[*chosen], spec);
    if (spec.numerics.spacing == 0)
        top.sub("numerics").fail("spacing", "missing required key", positive.describe());
    spec.resolutions = res.list;
    top.read("gravity", spec.gravity);
    spec.materials = read_materials(top);
    if (top.has("gis")) {
        spec.gis =
            read_gis(top.sub("gis"), spec.materials, file.parent_path(), spec.numerics.spacing);
        mark_reservoir_water(top, *spec.gis, spec.materials);
    }
    for (const Table& t : top.entries("basal"))
        spec.basal.push_back(read_basal(t, spec, spec.basal.size() + 1, file.parent_path()));
    for (const Table& t : top.entries("block"))
        spec.blocks.push_back(read_block(t, spec.materials));
    if (spec.blocks.empty() && !spec.gis)
        top.fail("block", "no block declared", "at least one [[block]] (or a [gis] section)");
    for (const Table& t : top.entries("wall"))
        spec.walls.push_back(read_wall(t, file.parent_path()));
    const std::vector<Table> probes = top.entries("probe");
    for (const Table& t : probes) spec.probes.push_back(read_probe(t, spec));
    check_probe_columns(probes, spec.probes);
    check_block_sizes(reader, spec);
    return spec;
}

} // namespace
} // namespace frana::io::case_toml

namespace frana::io {

model::CaseSpec parse_case(std::string_view text, const std::filesystem::path& file,
                           std::string_view resolution) {
    const std::string name = file.string();
    toml::table root;
    try {
        root = toml::parse(text, name);
    } catch (const toml::parse_error& e) {
        std::string what(e.description());
        std::replace(what.begin(), what.end(), '\n', ' ');
        const auto& at = e.source().begin;
        throw_input_error(fmt::format("{}:{}:{}", name, at.line, at.column), "",
                          "invalid TOML: " + what);
    }
    return case_toml::read_case(case_toml::Reader(name), root, file, resolution);
}

model::CaseSpec load_case(const std::filesystem::path& file, std::string_view resolution) {
    std::error_code ec;
    std::ifstream in(file, std::ios::binary);
    if (!std::filesystem::is_regular_file(file, ec) || !in)
        throw_input_error(file.string(), "", "cannot read the case file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw_input_error(file.string(), "", "cannot read the case file");
    return parse_case(text.str(), file, resolution);
}

} // namespace frana::io
