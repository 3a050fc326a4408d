#pragma once
// The exit codes of the frana executable (README.md, docs/reliability.md) and the failure that
// maps to the one for outputs that could not be written.
#include <stdexcept>

namespace frana {

namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int bad_input = 1;     ///< a case file, argument or checkpoint that is wrong
inline constexpr int diverged = 2;      ///< the run failed: NaN/Inf, |v| too large, a failed solve
inline constexpr int internal = 3;      ///< a bug: an error frana does not expect
inline constexpr int stopped = 4;       ///< SIGINT/SIGTERM: checkpoint written, resumable
inline constexpr int output_failed = 5; ///< an output could not be written (disk full, ...)
} // namespace exit_code

/// An output of a running simulation could not be written (disk full, folder removed, no
/// permission). The message names the file and says which checkpoint is kept.
class OutputFailure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace frana
