#pragma once
// Shared by the stages of the GIS pipeline (prepare.cpp, bodies.cpp, nodes.cpp): the case being
// prepared, for messages, and how bad nodes are reported. Not a public header.
#include <array>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "gis/NodeGrid.hpp"
#include "gis/raster.hpp"
#include "model/CaseSpec.hpp"

namespace frana::gis::pipeline {

using model::CaseSpec;
using model::GisSpec;

/// Reports about the pipeline, bound to the case file for messages.
class Context {
public:
    explicit Context(const CaseSpec& spec) : spec_(spec), gis_(*spec.gis) {}
    [[nodiscard]] const GisSpec& gis() const { return gis_; }
    [[nodiscard]] const CaseSpec& spec() const { return spec_; }
    [[nodiscard]] std::string case_file() const { return spec_.file.string(); }
    [[nodiscard]] Source source(const std::string& key, const std::filesystem::path& file) const {
        return {case_file(), key, file};
    }
    [[noreturn]] void fail(const std::string& key, const std::string& problem,
                           const std::string& valid = {}) const {
        throw_input_error(case_file(), key, problem, valid);
    }

private:
    const CaseSpec& spec_;
    const GisSpec& gis_;
};

inline std::string box_text(const std::array<double, 4>& b) {
    return fmt::format("[{:.1f}, {:.1f}, {:.1f}, {:.1f}]", b[0], b[1], b[2], b[3]);
}

/// "at N nodes (first at x = .., y = ..)" for the nodes where `bad` holds.
template <typename Bad>
std::optional<std::string> where(const NodeGrid& grid, Bad bad) {
    std::size_t count = 0, first = 0;
    for (std::size_t n = 0; n < grid.size(); ++n)
        if (bad(n) && count++ == 0) first = n;
    if (count == 0) return std::nullopt;
    const auto i = static_cast<index_t>(first % static_cast<std::size_t>(grid.nx));
    const auto j = static_cast<index_t>(first / static_cast<std::size_t>(grid.nx));
    return fmt::format("at {} node{} (first at x = {:.1f}, y = {:.1f} in the working CRS)", count,
                       count == 1 ? "" : "s", grid.x(i), grid.y(j));
}

} // namespace frana::gis::pipeline
