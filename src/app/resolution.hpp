#pragma once
// How the commands name the resolution a case is run at ([resolution] of the case file, chosen
// with --resolution).
#include <string>

#include <fmt/format.h>

#include "model/CaseSpec.hpp"

namespace frana::app {

/// "resolution quick (of quick, paper): spacing h = 0.025 m, dt = 0.0025 s, dt_max = 0.01 s,
/// end = 1 s" with the values in force, or empty for a case without [resolution].
inline std::string describe_resolution(const model::CaseSpec& spec) {
    if (spec.resolution.empty()) return {};
    std::string names;
    for (const auto& r : spec.resolutions)
        names += fmt::format("{}{}", names.empty() ? "" : ", ", r.name);
    return fmt::format("resolution {} (of {}): spacing h = {} m, dt = {} s, dt_max = {} s, end = "
                       "{} s",
                       spec.resolution, names, spec.numerics.spacing, spec.time.dt,
                       spec.time.dt_max, spec.time.end);
}

} // namespace frana::app
