#pragma once
// The hash that ties a state file to the case file it was made from.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace frana::app {

/// FNV-1a hash of the case file's bytes and of the resolution the case is run at (empty for a
/// case without [resolution], which hashes as its bytes alone), as 16 hex digits. Each
/// resolution of a case is a case of its own: a checkpoint of one does not continue another.
inline std::string case_hash(const std::filesystem::path& file, std::string_view resolution = {}) {
    std::ifstream in(file, std::ios::binary);
    std::uint64_t h = 1469598103934665603ULL;
    const auto add = [&h](unsigned char c) {
        h ^= c;
        h *= 1099511628211ULL;
    };
    for (std::istreambuf_iterator<char> it(in), end; it != end; ++it)
        add(static_cast<unsigned char>(*it));
    if (!resolution.empty()) {
        add(0); // a byte no TOML text holds: the name cannot pass for more of the file
        for (char c : resolution) add(static_cast<unsigned char>(c));
    }
    return fmt::format("{:016x}", h);
}

} // namespace frana::app
