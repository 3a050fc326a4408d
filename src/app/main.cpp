// The frana executable: parses the command line, runs one subcommand, and turns every error
// into one line on stderr and a non-zero exit code.
#include <cstdio>
#include <exception>
#include <new>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/post_command.hpp"
#include "core/error.hpp"
#include "core/exit_codes.hpp"
#include "core/memory.hpp"
#include "core/memory_budget.hpp"
#include "core/stop_signal.hpp"
#include "frana/version.hpp"
#include "gis/crs.hpp"
#include "postprocess/versions.hpp"

namespace {

// Exit codes (core/exit_codes.hpp, README.md): 0 success, 1 bad input, 2 a run that diverged,
// 3 an internal error, 4 stopped by SIGINT/SIGTERM (resumable), 5 an output not written.
using frana::exit_code::bad_input;
using frana::exit_code::internal;
using frana::exit_code::ok;

int report(const char* kind, const std::exception& e, int code) {
    std::fprintf(stderr, "frana: %s%s\n", kind, e.what());
    return code;
}

} // namespace

int main(int argc, char** argv) {
    frana::tune_allocator();
    CLI::App cli{"Frana: 3D PFEM simulation of flow-like landslides and the waves they raise"};
    cli.require_subcommand(0, 1);
    bool version = false;
    cli.add_flag("--version", version, "print the version and the libraries linked in");
    frana::app::CommonOptions common;

    std::string case_file, out_dir;
    auto* info = cli.add_subcommand("info", "node counts, volumes, materials and cost of a case");
    info->add_option("case", case_file, "the case file (TOML)")->required();
    info->add_option("--threads", common.threads, "worker threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber);
    const char* const resolution_help =
        "an entry of the case's [resolution] (default: its `default`, else the first listed)";
    info->add_option("--resolution", common.resolution, resolution_help)->option_text("NAME");

    auto* prepare = cli.add_subcommand("prepare", "build the initial particles and mesh of a case");
    prepare->add_option("case", case_file, "the case file (TOML)")->required();
    prepare->add_option("-o,--out", out_dir, "output folder")->required();
    prepare->add_option("--threads", common.threads, "worker threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber);
    prepare->add_option("--resolution", common.resolution, resolution_help)->option_text("NAME");

    frana::app::RunCommandOptions run_options;
    auto* run = cli.add_subcommand("run", "run a case to its end time");
    run->add_option("case", case_file, "the case file (TOML)")->required();
    run->add_option("-o,--out", out_dir, "output folder")->required();
    run->add_option("--threads", common.threads, "worker threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber);
    run->add_option("--resolution", common.resolution, resolution_help)->option_text("NAME");
    run->add_option("--end-time", run_options.end_time, "stop at this time instead of time.end (s)")
        ->check(CLI::PositiveNumber);
    run->add_flag("--quiet", run_options.quiet, "no progress lines");
    run->add_flag("--restart", run_options.restart,
                  "continue from OUT/checkpoint.h5 (written for the same case file and "
                  "resolution)");

    frana::app::PostCommandOptions post_options;
    auto* post = cli.add_subcommand(
        "post", "run-up contours, deposit outline, GeoTIFF maps, metrics and PNG maps of a run");
    post->add_option("out", post_options.out, "the output folder of frana run")->required();
    post->add_option("--trimline", post_options.trimline,
                     "observed trimline, any vector file OGR reads (default: the case's "
                     "[gis.observations] trimline)")
        ->option_text("FILE");
    post->add_option("--deposit", post_options.deposit,
                     "observed deposit outline, any vector file OGR reads (default: the case's)")
        ->option_text("FILE");
    post->add_option("--threshold", post_options.threshold,
                     "deposit thickness of the outline, m (default: h / 2)")
        ->option_text("T");

    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return cli.exit(e);
        std::fprintf(stderr, "frana: %s (see frana --help)\n", e.what());
        return bad_input;
    }

    try {
        if (version) {
            fmt::print("frana {}\n{}, {}\n", frana::version_string, frana::gis::library_versions(),
                       frana::post::library_versions());
            return ok;
        }
        if (info->parsed()) return frana::app::info(case_file, common);
        if (prepare->parsed()) return frana::app::prepare(case_file, out_dir, common);
        if (post->parsed()) return frana::app::post(post_options);
        if (run->parsed()) {
            frana::install_stop_handlers();
            return frana::app::run(case_file, out_dir, common, run_options);
        }
        std::fputs(cli.help().c_str(), stdout);
        return ok;
    } catch (const frana::InputError& e) {
        return report("", e, bad_input);
    } catch (const frana::RuntimeFailure& e) {
        return report("", e, frana::exit_code::diverged);
    } catch (const frana::OutputFailure& e) {
        return report("", e, frana::exit_code::output_failed);
    } catch (const std::bad_alloc&) {
        // The memory guard estimates before seeding (core/memory_budget.hpp); a run can still
        // outgrow it (a mass spreading into many more tets, another process taking memory).
        const frana::MemoryLimit limit = frana::memory_limit();
        std::fprintf(stderr,
                     "frana: out of memory at a peak of %s (%s now %s): a larger spacing, a "
                     "smaller domain or more memory\n",
                     frana::memory_text(frana::peak_resident_bytes()).c_str(), limit.source.c_str(),
                     frana::memory_text(limit.bytes).c_str());
        return internal;
    } catch (const std::exception& e) {
        return report("internal error: ", e, internal);
    }
}
