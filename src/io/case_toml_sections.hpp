#pragma once
// The sections of the case file (io/case_toml): a reader for each table or array of tables,
// which checks what it reads, and the checks that span several sections. read_case in
// io/case_toml.cpp calls them in the order in which their values depend on one another.
// A private header of src/io.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/case_toml_reader.hpp"
#include "model/CaseSpec.hpp"

namespace frana::io::case_toml {

// [time], [output], [numerics]: io/case_toml_numerics.cpp
model::TimeSpec read_time(const Table& t, bool check_dt_max);
model::OutputSpec read_output(const Table& t);
model::NumericsSpec read_numerics(const Table& t, real gis_spacing);

// [[material]], [[block]], [[wall]]: io/case_toml_solids.cpp
model::MaterialTable read_materials(const Table& top);
model::PlaneWall read_plane(const Table& t);
model::Block read_block(const Table& t, const model::MaterialTable& materials);
model::Wall read_wall(const Table& t, const std::filesystem::path& folder);
void check_block_sizes(const Reader& reader, const model::CaseSpec& spec);

// [[probe]]: io/case_toml_probes.cpp
model::ProbeSpec read_probe(const Table& t, const model::CaseSpec& spec);
void check_probe_columns(const std::vector<Table>& entries,
                         const std::vector<model::ProbeSpec>& probes);

// [[basal]]: io/case_toml_basal.cpp
model::SlidingSurface read_basal(const Table& t, const model::CaseSpec& spec, std::size_t number,
                                 const std::filesystem::path& folder);

// [resolution]: io/case_toml_resolution.cpp
/// [resolution]: named sets of {spacing, dt, dt_max, end} in the order of the file, and the
/// name of its `default` (empty: the first one listed).
struct Resolutions {
    std::vector<model::Resolution> list;
    std::string default_name;

    [[nodiscard]] std::string names() const {
        std::string out;
        for (const auto& r : list) out += fmt::format("{}{}", out.empty() ? "" : ", ", r.name);
        return out;
    }
    [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const {
        for (std::size_t i = 0; i < list.size(); ++i)
            if (list[i].name == name) return i;
        return std::nullopt;
    }
    [[nodiscard]] bool all_give_spacing() const {
        return !list.empty() && std::all_of(list.begin(), list.end(),
                                            [](const auto& r) { return r.spacing.has_value(); });
    }
};

Resolutions read_resolutions(const Table& top);
std::optional<std::size_t> choose_resolution(const Reader& reader, const Resolutions& res,
                                             std::string_view wanted);
void check_resolutions(const Reader& reader, const Resolutions& res, const model::TimeSpec& time,
                       bool time_dt_max_given, real spacing, real h_gis);
void apply_resolution(const model::Resolution& r, model::CaseSpec& spec);
/// Fails at time.dt_max, which is `dt_max` (`given` in [time], else the default) and below
/// time.dt = `dt`: read_time's check, and check_resolutions' once a resolution is merged in.
[[noreturn]] void fail_dt_max_below_dt(const Reader& reader, real dt_max, bool given, real dt);

// [gis]: io/case_toml_gis.cpp
model::GisSpec read_gis(const Table& t, const model::MaterialTable& materials,
                        const std::filesystem::path& folder, real spacing);
real gis_spacing(const Table& top, const Resolutions& res);
void mark_reservoir_water(const Table& top, const model::GisSpec& gis,
                          model::MaterialTable& materials);

} // namespace frana::io::case_toml
