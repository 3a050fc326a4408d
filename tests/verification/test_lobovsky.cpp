// Dam break of Lobovsky et al. (2014), H = 300 mm, against the time the surge reaches the
// downstream wall: their bottom pressure sensor (z = 3 mm) rises at t sqrt(g/H) = 2.43
// (tests/data/lobovsky_p1.csv). Their gate opens in a few milliseconds, so unlike Koshizuka &
// Oka's column this one starts like the computed one. The run is cases/lab/lobovsky at H/25;
// the front series and a plot (front.png) go to the test's output folder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/case_runner.hpp"

namespace ft = frana::test;
using frana::real;

namespace {

constexpr real H = 0.3, tank = 1.61, g = 9.81;

/// The first t sqrt(g/H) at which the series (time, value) of `file`'s column `column`
/// reaches `level`; NaN if it never does.
real first_crossing(const std::filesystem::path& file, int column, real level) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line); // header
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::vector<real> v;
        for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
        if (static_cast<int>(v.size()) > column && v[column] >= level)
            return v[0] * std::sqrt(g / H);
    }
    return std::nan("");
}

/// The experiment's arrival: the first sample of the sensor above a tenth of rho g H (before
/// it, the sensor reads its offset, below 0.025).
real measured_arrival() {
    std::ifstream in(std::filesystem::path(FRANA_SOURCE_DIR) / "tests/data/lobovsky_p1.csv");
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto comma = line.find(',');
        const real t = std::stod(line.substr(0, comma)), p = std::stod(line.substr(comma + 1));
        if (p > 0.1) return t;
    }
    return std::nan("");
}

} // namespace

TEST(Lobovsky, SurgeReachesTheDownstreamWallWithinTenPercentOfTheExperiment) {
    const std::string name = "lobovsky";
    const auto run = ft::run_case(
        std::filesystem::path(FRANA_SOURCE_DIR) / "cases/lab/lobovsky/case.toml", name);
    const auto out = ft::test_output(name);
    // The front stops a tenth of a spacing off the wall nodes: arrival = within one spacing.
    const real h = 0.012;
    const real simulated = first_crossing(out / "probes.csv", 1, tank - h);
    const real measured = measured_arrival();
    {
        // The front series in the plot's units, and the plot.
        std::ifstream in(out / "probes.csv");
        std::ofstream sim(out / "front_simulated.csv");
        std::string line;
        std::getline(in, line);
        while (std::getline(in, line)) {
            std::stringstream ss(line);
            std::string t, x;
            std::getline(ss, t, ',');
            std::getline(ss, x, ',');
            sim << std::stod(t) * std::sqrt(g / H) << "," << std::stod(x) / H << "\n";
        }
    }
    const auto script =
        std::filesystem::path(FRANA_SOURCE_DIR) / "tests/verification/plots/lobovsky.gp";
    const std::string command =
        fmt::format("gnuplot -e \"folder='{}'\" {} 2>/dev/null", out.string(), script.string());
    if (std::system(command.c_str()) != 0) std::printf("no plot: gnuplot failed or is missing\n");
    std::printf("Lobovsky H = 300 mm: surge at the wall at t (g/H)^1/2 = %.3f, experiment %.3f "
                "(%+.1f %%); volume %+.2f %%\n",
                simulated, measured, 100 * (simulated / measured - 1), 100 * run.volume_change());
    ASSERT_TRUE(std::isfinite(measured));
    ASSERT_TRUE(std::isfinite(simulated)) << "the surge never reached the downstream wall";
    // 10 %: the scatter of the arrival between repeated runs and gate openings and the
    // sampling of the digitised series (0.15 in t (g/H)^1/2 before the rise) together. Two
    // runs of this case on 2 threads (whose summation order differs) arrived at -4.8 % and
    // +6.1 %: the thin tip amplifies round-off differences from t (g/H)^1/2 = 1 on.
    EXPECT_NEAR(simulated / measured, 1.0, 0.10);
}
