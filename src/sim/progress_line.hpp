#pragma once
// The progress line of `frana run` on stderr: "t = T / END s, step N, dt DT s, NODES nodes,
// US us/node-step, elapsed H:MM:SS, ETA H:MM:SS". On a terminal one line that overwrites itself
// twice a second; in a log a line every 30 s.
#include "core/types.hpp"
#include "sim/RunState.hpp"

namespace frana::sim {

class ProgressLine {
public:
    /// `enabled` false: prints nothing. `terminal`: the self-overwriting line.
    ProgressLine(bool enabled, bool terminal) : enabled_(enabled), terminal_(terminal) {}

    /// Shows where `run` is on its way to `end`, with `nodes` in the step's mesh and `elapsed`
    /// wall seconds of this segment; unless `final`, not sooner than the interval since the
    /// last line. The final line ends the terminal's line.
    void show(const RunState& run, real end, index_t nodes, double elapsed, bool final);

private:
    bool enabled_;
    bool terminal_;
    double last_ = -1; ///< elapsed seconds at the last line shown
};

} // namespace frana::sim
