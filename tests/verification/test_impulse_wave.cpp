// The impulse wave of cases/lab/impulse_wave (quick resolution, h = 0.025 m, to t = 1.5 s: a
// few minutes on 2 cores, so label `nightly`): 0.008 m3 of gravel slides down a 45 degree ramp
// into still water d = 0.3 m deep in a flume with free-slip sides, gauges at 0.5, 1.0, 1.5 and
// 2.0 m from the shore line. The far wall's reflection reaches the last gauge after t = 2 s,
// so each gauge's highest elevation in the run is the leading crest.
//
// - Each material's volume within 3 % (the bound).
// - The leading crest travels between the second and the last gauge at the solitary-wave
//   speed sqrt(g (d + a)) within 10 % (the bound; a = the mean crest amplitude at those
//   gauges). The first gauge, 0.5 m from the shore, is left out: the slide's front passes it
//   while the crest forms there (the gravel front is at x = 0.2-0.46 m for t = 0.5-0.6 s).
// - The crest amplitude decays with distance: the last gauge's is below the first one's, and
//   the least-squares slope of amplitude against distance over the four is negative.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/case_runner.hpp"

namespace {
using frana::real;
namespace ft = frana::test;

constexpr real g = 9.81, d = 0.3;
constexpr std::array<real, 4> distance{0.5, 1.0, 1.5, 2.0}; ///< from the shore line, m

struct Wave {
    std::array<real, 4> amplitude{}; ///< highest elevation above d, m
    std::array<real, 4> time{};      ///< when, s
    real gravel_volume = 0, water_volume = 0;
};

const Wave& wave() {
    static const Wave w = [] {
        const std::string name = ft::shared_run_name("impulse_wave");
        const auto run = ft::run_case(std::filesystem::path(FRANA_SOURCE_DIR) /
                                          "cases/lab/impulse_wave/case.toml",
                                      name, 1.5);
        Wave r;
        r.gravel_volume = run.volume_change(0);
        r.water_volume = run.volume_change(1);
        const auto c = ft::read_columns(ft::test_output(name) / "probes.csv",
                                        {"time", "g1", "g2", "g3", "g4"});
        for (std::size_t k = 0; k < 4; ++k) {
            const auto& z = c[k + 1];
            std::size_t best = 0;
            for (std::size_t i = 0; i < z.size(); ++i)
                if (z[i] > z[best]) best = i;
            r.amplitude[k] = z[best] - d;
            r.time[k] = c[0][best];
            std::printf("gauge %zu (%.1f m): crest %.4f m at t = %.4f s\n", k + 1, distance[k],
                        r.amplitude[k], r.time[k]);
        }
        std::printf("volume: gravel %+.2f %%, water %+.2f %%\n", 100 * r.gravel_volume,
                    100 * r.water_volume);
        // The gauges and the solitary-wave arrival times from the second gauge's crest.
        const real speed = std::sqrt(g * (d + 0.5 * (r.amplitude[1] + r.amplitude[3])));
        const auto script =
            std::filesystem::path(FRANA_SOURCE_DIR) / "tests/verification/plots/impulse_wave.gp";
        const std::string command = fmt::format(
            "gnuplot -e \"folder='{}'; t3={}; t4={}\" {} 2>/dev/null",
            ft::test_output(name).string(), r.time[1] + (distance[2] - distance[1]) / speed,
            r.time[1] + (distance[3] - distance[1]) / speed, script.string());
        if (std::system(command.c_str()) != 0)
            std::printf("no plot: gnuplot failed or is missing\n");
        return r;
    }();
    return w;
}

TEST(ImpulseWaveNightly, WaterVolumeWithinThreePercent) {
    EXPECT_LT(std::abs(wave().water_volume), 0.03);
}

// With the case's volume relaxation (10 steps): measured -0.1 % at t = 1.5 s (-1.4 ... +1.7 %
// over the run); without it +3.1 % (6 % at worst, while the slide accelerates on the ramp;
// docs/solver.md "Volume relaxation").
TEST(ImpulseWaveNightly, GravelVolumeWithinThreePercent) {
    EXPECT_LT(std::abs(wave().gravel_volume), 0.03);
}

TEST(ImpulseWaveNightly, CrestTravelsAtTheSolitaryWaveSpeed) {
    const Wave& w = wave();
    const real speed = (distance[3] - distance[1]) / (w.time[3] - w.time[1]);
    const real a = 0.5 * (w.amplitude[1] + w.amplitude[3]);
    const real expected = std::sqrt(g * (d + a));
    std::printf("crest speed %.3f m/s, sqrt(g (d + a)) = %.3f m/s (a = %.4f m): %+.1f %%\n", speed,
                expected, a, 100 * (speed / expected - 1));
    EXPECT_NEAR(speed, expected, 0.10 * expected);
}

TEST(ImpulseWaveNightly, AmplitudeDecaysWithDistance) {
    const Wave& w = wave();
    EXPECT_LT(w.amplitude[3], w.amplitude[0]);
    real mx = 0, ma = 0;
    for (std::size_t k = 0; k < 4; ++k) {
        mx += distance[k] / 4;
        ma += w.amplitude[k] / 4;
    }
    real sxy = 0, sxx = 0;
    for (std::size_t k = 0; k < 4; ++k) {
        sxy += (distance[k] - mx) * (w.amplitude[k] - ma);
        sxx += (distance[k] - mx) * (distance[k] - mx);
    }
    std::printf("amplitude slope %.4f m per m\n", sxy / sxx);
    EXPECT_LT(sxy / sxx, 0.0);
}

} // namespace
