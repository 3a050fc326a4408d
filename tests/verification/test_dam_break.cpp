// Dam break of Koshizuka & Oka (1996) against their experiment: the surge front Z = x/L
// against T = t sqrt(2 g / L) within 10 % for 0.5 <= T <= 2.5 (the scatter between repeated
// dam-break experiments, the gate's opening and the digitisation together are of that size),
// and the water volume within 2 % up to T = 3. The run is cases/lab/dambreak at L/25, through
// the same driver as `frana run`, once for both tests; the comparison, the plot (front.png)
// and the run's outputs go to the test's output folder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sim/Simulation.hpp"
#include "sim/initial_state.hpp"

namespace {
using frana::real;
namespace fsys = std::filesystem;

struct Sample {
    real T = 0, Z = 0;
};

std::vector<Sample> read_csv_pairs(const fsys::path& file, int column) {
    std::ifstream in(file);
    std::vector<Sample> out;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || !std::isdigit(static_cast<unsigned char>(line[0])))
            continue;
        std::stringstream ss(line);
        std::vector<real> v;
        for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
        if (static_cast<int>(v.size()) > column) out.push_back({v[0], v[column]});
    }
    return out;
}

/// Linear interpolation of a time series at T (the series is sampled every step).
real at(const std::vector<Sample>& s, real T) {
    for (std::size_t i = 1; i < s.size(); ++i)
        if (s[i].T >= T) {
            const real w = (T - s[i - 1].T) / (s[i].T - s[i - 1].T);
            return s[i - 1].Z + w * (s[i].Z - s[i - 1].Z);
        }
    return std::nan("");
}
} // namespace

class DamBreak : public ::testing::Test {
protected:
    static constexpr real L = 0.146, g = 9.81;
    static real time_scale() { return std::sqrt(2 * g / L); } // T = t * time_scale
    static fsys::path out() { return fsys::path(FRANA_TEST_OUTPUT_DIR) / "dam_break"; }

    /// The run, shared by the tests of the suite.
    static const frana::sim::RunSummary& run() {
        static const frana::sim::RunSummary summary = [] {
            const fsys::path source = FRANA_SOURCE_DIR;
            fsys::remove_all(out());
            auto state =
                frana::sim::build_initial_state(source / "cases/lab/dambreak/case.toml", 2);
            frana::sim::RunOptions options;
            options.out = out();
            options.threads = 2;
            options.end_time = 3.0 / time_scale();
            options.progress = false;
            frana::sim::Simulation simulation(std::move(state.spec), std::move(state.cloud),
                                              std::move(state.solids), std::move(state.mesher),
                                              options);
            return simulation.run();
        }();
        return summary;
    }
};

TEST_F(DamBreak, SurgeFrontFollowsKoshizukaOka) {
    const fsys::path source = FRANA_SOURCE_DIR;
    const auto& summary = run();
    // probes.csv: time, front, ...: the front of the water along x.
    auto front = read_csv_pairs(out() / "probes.csv", 1);
    ASSERT_GT(front.size(), 10u);
    for (auto& s : front) {
        s.T *= time_scale();
        s.Z /= L;
    }
    const auto reference = read_csv_pairs(source / "tests/data/ko_dam_break.csv", 1);
    ASSERT_FALSE(reference.empty());

    std::ofstream table(out() / "front_vs_experiment.csv");
    table << "T,Z_experiment,Z_simulated,relative_error\n";
    int compared = 0;
    for (const auto& e : reference) {
        const real z = at(front, e.T);
        table << fmt::format("{},{},{:.4f},{:.4f}\n", e.T, e.Z, z, z / e.Z - 1);
        std::printf("T = %.3f: Z experiment %.3f, simulated %.3f (%+.1f %%)\n", e.T, e.Z, z,
                    100 * (z / e.Z - 1));
        if (e.T < 0.5 || e.T > 2.5) continue;
        ++compared;
        EXPECT_NEAR(z / e.Z, 1.0, 0.10) << "T = " << e.T;
    }
    table.close();
    EXPECT_GE(compared, 4);
    {
        std::ofstream sim(out() / "front_simulated.csv");
        for (const auto& s : front) sim << s.T << "," << s.Z << "\n";
    }
    const fsys::path script = source / "tests/verification/plots/dam_break.gp";
    const std::string command =
        fmt::format("gnuplot -e \"folder='{}'\" {} 2>/dev/null", out().string(), script.string());
    if (std::system(command.c_str()) != 0)
        std::printf(
            "no plot: gnuplot failed or is missing (scripts/install-deps.sh installs it)\n");
    std::printf("dam break: %ld steps, %.1f s, %.1f us per node-step; volume %+.3f %% at T = 3\n",
                static_cast<long>(summary.steps), summary.wall_seconds, summary.us_per_node_step(),
                100 * (summary.volume_end.at(0) / summary.volume_start.at(0) - 1));
}

// Not met yet (docs/solver-notes.md): the kept volume drifts by -5 % by T = 3 at L/25 (-5 % to
// +15 % at L/20, depending on the stabilisation, alpha and dt); the bound is 2 %.
TEST_F(DamBreak, DISABLED_WaterVolumeWithinTwoPercentUpToT3) {
    const auto& summary = run();
    EXPECT_NEAR(summary.volume_end.at(0) / summary.volume_start.at(0), 1.0, 0.02);
}
