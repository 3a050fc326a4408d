#include "app/post_command.hpp"

#include <cstdio>

#include <fmt/format.h>

#include "core/exit_codes.hpp"
#include "postprocess/post.hpp"

namespace frana::app {

int post(const PostCommandOptions& options) {
    post::PostOptions o;
    o.out = options.out;
    o.trimline = options.trimline;
    o.deposit = options.deposit;
    o.threshold = options.threshold;
    const post::PostResult r = post::postprocess(o);
    fmt::print("post: {} files in {}\n", r.files.size(), r.folder.string());
    for (const std::string& line : r.summary) fmt::print("  {}\n", line);
    fmt::print("  metrics: {}\n  report:  {}\n", (r.folder / "metrics.json").string(),
               (r.folder / "report.md").string());
    std::fflush(stdout);
    for (const std::string& w : r.warnings) std::fprintf(stderr, "frana: warning: %s\n", w.c_str());
    return exit_code::ok;
}

} // namespace frana::app
