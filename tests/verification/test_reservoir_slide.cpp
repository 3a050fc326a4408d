// A landslide into a reservoir (cases/lab/reservoir_slide, quick resolution): gravel released
// on the 40 deg flank of a small valley plunges into the water held in it, and the wave it
// raises runs up the 30 deg flank opposite. One run to the case's end time carries the run-up
// and the volumes; pairs of shorter runs on the same thread count check that the envelope they
// leave (OUT/envelope.h5) is the same to the bit. Numbers measured are in the case's README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "common/case_runner.hpp"
#include "io/envelope_h5.hpp"

namespace frana::test {
namespace {

namespace fsys = std::filesystem;

fsys::path case_file() {
    return fsys::path(FRANA_SOURCE_DIR) / "cases/lab/reservoir_slide/case.toml";
}

/// Largest finite value of the column `name` of probes.csv (NaN where no node was wet).
real probe_max(const fsys::path& probes, const std::string& name) {
    std::ifstream in(probes);
    std::string line;
    std::getline(in, line);
    std::stringstream header(line);
    int column = -1;
    int k = 0;
    for (std::string cell; std::getline(header, cell, ','); ++k)
        if (cell == name) column = k;
    real best = -std::numeric_limits<real>::infinity();
    while (column >= 0 && std::getline(in, line)) {
        std::stringstream row(line);
        std::string cell;
        for (int j = 0; j <= column && std::getline(row, cell, ','); ++j) {
        }
        const real v = std::strtod(cell.c_str(), nullptr);
        if (std::isfinite(v)) best = std::max(best, v);
    }
    return best;
}

/// Sum of the basal area of the wetted nodes, and the highest water surface over them.
struct Wetted {
    real area = 0;
    real max_surface = -std::numeric_limits<real>::infinity();
    index_t nodes = 0;
};

Wetted wetted(const io::EnvelopeData& e) {
    Wetted w;
    for (index_t b = 0; b < e.nodes(); ++b) {
        const auto i = static_cast<std::size_t>(b);
        if (e.wetted[i] == 0) continue;
        w.area += e.area[i];
        ++w.nodes;
        if (std::isfinite(e.max_surface_elevation[i]))
            w.max_surface = std::max(w.max_surface, e.max_surface_elevation[i]);
    }
    return w;
}

class ReservoirSlide : public ::testing::Test {
public:
    /// The run to the case's end time, shared by the tests of the suite.
    static const CaseRun& run() {
        static const CaseRun r = [] {
            CaseRun c = run_case(case_file(), shared_run_name("reservoir_slide"));
            std::printf("reservoir slide: %ld steps to t = %.3f s, %.1f s, %.1f us per node-step\n",
                        static_cast<long>(c.summary.steps), c.summary.end_time,
                        c.summary.wall_seconds, c.summary.us_per_node_step());
            return c;
        }();
        return r;
    }
    static fsys::path out() { return test_output(shared_run_name("reservoir_slide")); }
};

// The wave wets the far flank above the still level. The run-up probe is laid across the 30 deg
// flank at the middle of the slide's length; it reads the highest basal node under water. The
// flank's basal nodes are about h apart along the slope, h/2 apart in height, so the shoreline
// of the still reservoir is known to within h/2 in z: a rise of more than one spacing h is two
// rows of nodes up the flank, beyond that quantisation (measured: about 3 h). The upper bound is
// the valley's rim, 0.35 m: water above it would have left the valley.
TEST_F(ReservoirSlide, WaveRunsUpTheFarFlankAboveTheStillLevel) {
    const CaseRun& r = run();
    ASSERT_EQ(r.summary.status, "completed") << r.summary.failure;
    const io::EnvelopeData e = io::read_envelope(out() / "envelope.h5");
    const real still = e.still_water_level;
    const real h = e.spacing;
    const real runup = probe_max(out() / "probes.csv", "runup");
    std::printf("still-water level %.4f m, run-up %.4f m: %.4f m = %.2f h above it\n", still, runup,
                runup - still, (runup - still) / h);
    ASSERT_TRUE(std::isfinite(still));
    EXPECT_GT(runup - still, h);
    EXPECT_LT(runup, 0.35);
    // The envelope agrees: some basal node of the far flank (y > 0.1 m, beyond the valley's
    // bottom) had water above it higher than the still level by the same margin.
    real far_flank = -std::numeric_limits<real>::infinity();
    for (index_t b = 0; b < e.nodes(); ++b) {
        const auto i = static_cast<std::size_t>(b);
        if (e.wetted[i] != 0 && e.position[i].y() > 0.1)
            far_flank = std::max(far_flank, e.position[i].z());
    }
    const Wetted w = wetted(e);
    std::printf("highest wetted basal node on the far flank: z = %.4f m; wetted area %.4f m2 "
                "(%ld nodes), highest water surface %.4f m\n",
                far_flank, w.area, static_cast<long>(w.nodes), w.max_surface);
    EXPECT_GT(far_flank - still, h);
}

/// Runs the case to `end` on threads[0], then on threads[1] threads, and compares the envelopes
/// they leave: the wetted area (sum of the basal areas of the wetted nodes) and the highest water
/// surface to the bit, and every row of the arrays they come from. The envelope sums its pieces
/// in a fixed order (docs/envelope.md), so a difference is the runs' own.
void expect_same_envelope(std::array<int, 2> threads, real end) {
    std::vector<io::EnvelopeData> e;
    for (int run = 0; run < 2; ++run) {
        const std::string name = "reservoir_slide_" + std::to_string(threads[0]) + "_" +
                                 std::to_string(threads[1]) + "_threads_" + "ab"[run];
        const CaseRun r = run_case(case_file(), name, end, threads[run]);
        ASSERT_EQ(r.summary.status, "completed") << r.summary.failure;
        e.push_back(io::read_envelope(test_output(name) / "envelope.h5"));
    }
    const Wetted a = wetted(e[0]), b = wetted(e[1]);
    std::printf("%d / %d thread(s): wetted area %.17g / %.17g m2 (%ld / %ld nodes), max surface "
                "%.17g / %.17g m\n",
                threads[0], threads[1], a.area, b.area, static_cast<long>(a.nodes),
                static_cast<long>(b.nodes), a.max_surface, b.max_surface);
    EXPECT_GT(a.nodes, 0);
    EXPECT_EQ(a.area, b.area);
    EXPECT_EQ(a.max_surface, b.max_surface);
    ASSERT_EQ(e[0].nodes(), e[1].nodes());
    EXPECT_EQ(e[0].wetted, e[1].wetted);
    // NaN (never wet) compares unequal to itself.
    const auto same = [](const std::vector<real>& x, const std::vector<real>& y) {
        return x.size() == y.size() &&
               std::equal(x.begin(), x.end(), y.begin(),
                          [](real p, real q) { return std::isnan(p) ? std::isnan(q) : p == q; });
    };
    EXPECT_TRUE(same(e[0].max_surface_elevation, e[1].max_surface_elevation));
    EXPECT_TRUE(same(e[0].max_flow_height, e[1].max_flow_height));
}

// The runs stop at 0.35 s, once the slide is in the water and the wave is out in the reservoir
// (the gauge in front of the slide peaks at 0.4 s), to keep the test's time.
constexpr real repeat_end = 0.35;

// Two threads: CGAL's parallel Delaunay hands out the tets in an order of its own each run, which
// src/mesh/delaunay.cpp puts in a canonical one; before that, two runs parted in the 16th digit of
// the kept volume before the first step, and by t = 0.35 s their wetted areas differed by 4e-10 m2
// and their highest water surfaces by 4 mm.
TEST_F(ReservoirSlide, EnvelopeIsTheSameToTheBitInTwoRunsOnTwoThreads) {
    expect_same_envelope({2, 2}, repeat_end);
}

TEST_F(ReservoirSlide, EnvelopeIsTheSameToTheBitInTwoRunsOnOneThread) {
    expect_same_envelope({1, 1}, repeat_end);
}

TEST_F(ReservoirSlide, EnvelopeIsTheSameToTheBitOnOneAndOnTwoThreads) {
    expect_same_envelope({1, 2}, repeat_end);
}

// The bound: each material's kept volume within 3 % of its start, at t = 1 s.
// The kept volume of one material by name, printed.
real volume_change_of(const CaseRun& r, const std::string& name) {
    const auto& materials = r.simulation->spec().materials;
    for (index_t k = 0; k < materials.size(); ++k)
        if (materials[k].name == name) {
            std::printf("%s: volume %.6g -> %.6g m3 (%+.2f %%)\n", name.c_str(),
                        r.summary.volume_start.at(k), r.summary.volume_end.at(k),
                        100 * r.volume_change(k));
            return r.volume_change(k);
        }
    ADD_FAILURE() << "no material " << name;
    return std::nan("");
}

// The water: -0.92 % at 1 s (2 threads; -3.4 % at worst on the way) with the advected domain
// (numerics.advected_alpha = 2), -11.5 to -13.2 % without it, -22.4 % at 0.9 s without the
// volume control either.
TEST_F(ReservoirSlide, WaterVolumeWithinThreePercent) {
    const CaseRun& r = run();
    ASSERT_EQ(r.summary.status, "completed") << r.summary.failure;
    EXPECT_LT(std::abs(volume_change_of(r, "water")), 0.03);
}

// The gravel's volume at 1 s, with the case's volume relaxation (10 steps): measured +0.2 %
// (+3.4 % at worst, while it plunges in). Without it +7.7 % (+29 % at 0.2-0.3 s): the mass
// gains at its lateral contact line as it spreads (docs/solver.md).
TEST_F(ReservoirSlide, GravelVolumeWithinThreePercent) {
    const CaseRun& r = run();
    ASSERT_EQ(r.summary.status, "completed") << r.summary.failure;
    EXPECT_LT(std::abs(volume_change_of(r, "gravel")), 0.03);
}

} // namespace
} // namespace frana::test
