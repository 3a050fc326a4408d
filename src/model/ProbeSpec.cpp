#include "model/ProbeSpec.hpp"

#include <fmt/format.h>

namespace frana::model {

std::vector<std::string> column_names(const ProbeSpec& probe) {
    if (column_count(probe.kind) == 1) return {probe.name};
    return {fmt::format("{}.x", probe.name), fmt::format("{}.y", probe.name),
            fmt::format("{}.z", probe.name)};
}

} // namespace frana::model
