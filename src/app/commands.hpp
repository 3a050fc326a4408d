#pragma once
// The subcommands of the frana executable. Each returns the process exit code; input errors
// are thrown as InputError and reported by main as one line.
#include <filesystem>
#include <optional>
#include <string>

namespace frana::app {

struct CommonOptions {
    int threads = 0;        ///< 0 = all cores
    std::string resolution; ///< --resolution: an entry of [resolution]; empty = the case's default
};

/// `frana info CASE.toml`: materials, nodes by kind, tets, kept volume per material, timings.
int info(const std::filesystem::path& case_file, const CommonOptions& options);

/// `frana prepare CASE.toml -o OUT`: particles and the first tessellation, written to
/// OUT/initial.vtu and OUT/prepare.json.
int prepare(const std::filesystem::path& case_file, const std::filesystem::path& out,
            const CommonOptions& options);

struct RunCommandOptions {
    std::optional<double> end_time; ///< overrides time.end
    bool quiet = false;             ///< no progress lines
    bool restart = false;           ///< continue from OUT/checkpoint.h5
};

/// `frana run CASE.toml -o OUT [--resolution NAME] [--end-time T] [--restart]`: prepares the case
/// and runs it (or continues it from OUT/checkpoint.h5), writing results.pvd, vtk/, probes.csv,
/// steps.csv, checkpoint.h5 and summary.json (docs/design.md section 7) to OUT. Returns
/// exit_code::stopped after a SIGINT/SIGTERM stop, with a line on stderr saying how to resume.
int run(const std::filesystem::path& case_file, const std::filesystem::path& out,
        const CommonOptions& options, const RunCommandOptions& run_options);

} // namespace frana::app
