#pragma once
// The hash that ties a state file to the case file it was made from.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>

namespace frana::app {

/// FNV-1a hash of the case file's bytes, as 16 hex digits.
inline std::string case_hash(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::uint64_t h = 1469598103934665603ULL;
    for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
        h ^= static_cast<unsigned char>(*it);
        h *= 1099511628211ULL;
    }
    return fmt::format("{:016x}", h);
}

} // namespace frana::app
