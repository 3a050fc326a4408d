#include "sim/progress_line.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include <fmt/format.h>

namespace frana::sim {

namespace {

std::string clock_string(double seconds) {
    const auto s = static_cast<long>(std::max(0.0, seconds));
    return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
}

} // namespace

void ProgressLine::show(const RunState& run, real end, index_t nodes, double elapsed, bool final) {
    if (!enabled_) return;
    if (!final && elapsed - last_ < (terminal_ ? 0.5 : 30.0)) return;
    last_ = elapsed;
    const real t = run.time;
    const real start = run.resumed_from.value_or(0);
    const double eta = t > start ? elapsed * (end - t) / (t - start) : 0;
    const std::string line =
        fmt::format("t = {:.4g} / {:.4g} s, step {}, dt {:.3g} s, {} nodes, {:.1f} us/node-step, "
                    "elapsed {}, ETA {}",
                    t, end, run.step, run.dt, nodes, run.us_per_node_step(), clock_string(elapsed),
                    clock_string(eta));
    if (terminal_)
        std::fprintf(stderr, "\r%-110s%s", line.c_str(), final ? "\n" : "");
    else
        std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
}

} // namespace frana::sim
