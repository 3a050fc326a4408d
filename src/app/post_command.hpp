#pragma once
// `frana post OUT [--trimline F] [--deposit F] [--threshold T]`: maps, lines, metrics and a
// report from the envelope of a run (postprocess/post.hpp, docs/postprocess.md).
#include <filesystem>
#include <optional>

namespace frana::app {

struct PostCommandOptions {
    std::filesystem::path out;
    std::filesystem::path trimline;
    std::filesystem::path deposit;
    std::optional<double> threshold;
};

/// Writes OUT/post/ and prints what it wrote; bad input is thrown as InputError.
int post(const PostCommandOptions& options);

} // namespace frana::app
