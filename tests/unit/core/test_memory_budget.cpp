#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error_message.hpp"
#include "core/memory_budget.hpp"

namespace {

using frana::check_memory_budget;
using frana::MemoryLimit;
using frana::NodeDemand;
using frana::test::expect_one_line_at;
using frana::test::input_error_of;
using frana::test::no_input_error;
using ::testing::HasSubstr;

// spacing_for_nodes and spacing_for_bytes invert nodes(h) and peak_bytes(h) for a surface, a
// volume and both: to the bisection's relative 1e-12 in h, i.e. 3e-12 in the counts.
TEST(NodeDemand, TheSpacingsInvertTheCountAndTheMemory) {
    for (const NodeDemand d :
         {NodeDemand{6.0, 0.0}, NodeDemand{0.0, 1.0}, NodeDemand{6.0, 1.0}, NodeDemand{1e6, 3e7}}) {
        for (const double count : {1e3, 1e6, 2.5e8}) {
            const double h = d.spacing_for_nodes(count);
            ASSERT_GT(h, 0);
            EXPECT_NEAR(d.nodes(h) / count, 1.0, 1e-9) << d.area << " " << d.volume;
            const double bytes = frana::base_bytes + 1e4 * count;
            const double hb = d.spacing_for_bytes(bytes);
            ASSERT_GT(hb, 0);
            EXPECT_NEAR(d.peak_bytes(hb) / bytes, 1.0, 1e-9) << d.area << " " << d.volume;
        }
    }
    EXPECT_EQ(NodeDemand{}.spacing_for_nodes(1e6), 0);
    const NodeDemand tank{6.0, 1.0};
    EXPECT_EQ(tank.spacing_for_bytes(0.5 * frana::base_bytes), 0);
}

// The mesh holds the body particles and the wall nodes they touch, never more than the cloud.
TEST(NodeDemand, TheMeshIsTheBodiesAndTheSurfacesTheyTouch) {
    const NodeDemand tank{6.0, 1.0};
    EXPECT_DOUBLE_EQ(tank.mesh_nodes(0.1), frana::mesh_per_particle * 1000);
    const NodeDemand no_walls{0.06, 1.0};
    EXPECT_DOUBLE_EQ(no_walls.mesh_nodes(0.1), no_walls.nodes(0.1));
}

// The case: a 0.1 m box at h = 1e-5 m asks for 1e12 nodes; refused against any
// machine, in one line naming the key and a spacing that would fit.
TEST(MemoryBudget, RefusesACaseFarBeyondTheMachine) {
    const NodeDemand box{0.0, 1e-3};
    const MemoryLimit limit{24.0 * (1u << 30), "available memory"};
    const std::string msg = input_error_of(
        [&] { check_memory_budget(box, 1e-5, "case.toml", "numerics.spacing", limit); });
    expect_one_line_at(msg, "case.toml: numerics.spacing");
    EXPECT_THAT(msg, HasSubstr("1e+12 nodes"));
    EXPECT_THAT(msg, HasSubstr("available memory is 24 GiB"));
    EXPECT_THAT(msg, HasSubstr("a spacing of at least"));
}

// The spacing the message offers fits, and one a little smaller does not: the guard and its
// advice agree (the advice is rounded up to three digits, at most 1 %).
TEST(MemoryBudget, TheSpacingOfferedFits) {
    const NodeDemand tank{6.0, 1.0};
    const MemoryLimit limit{2e9, "ulimit -v"};
    const std::string msg = input_error_of(
        [&] { check_memory_budget(tank, 0.005, "case.toml", "numerics.spacing", limit); });
    ASSERT_NE(msg, no_input_error);
    const auto at = msg.find("at least ");
    ASSERT_NE(at, std::string::npos) << msg;
    const double offered = std::stod(msg.substr(at + 9));
    EXPECT_EQ(input_error_of([&] {
                  check_memory_budget(tank, offered, "case.toml", "numerics.spacing", limit);
              }),
              no_input_error);
    EXPECT_NE(input_error_of([&] {
                  check_memory_budget(tank, 0.98 * offered, "case.toml", "numerics.spacing", limit);
              }),
              no_input_error);
}

// Within the machine nothing is said: a tank of 54,000 nodes (about 590 MB) against 1 GB.
TEST(MemoryBudget, ASmallCasePasses) {
    const NodeDemand dambreak{4.0, 0.35};
    EXPECT_EQ(input_error_of([&] {
                  check_memory_budget(dambreak, 0.02, "case.toml", "numerics.spacing",
                                      MemoryLimit{1e9, "available memory"});
              }),
              no_input_error);
}

// Beyond the node index (2^31 / 8 nodes), on a machine that has the memory, the line says so.
TEST(MemoryBudget, RefusesMoreNodesThanTheIndexHolds) {
    const std::string msg = input_error_of([&] {
        check_memory_budget(NodeDemand{0.0, 1.0}, 1e-3, "c.toml", "gis.spacing",
                            MemoryLimit{1e18, "available memory"});
    });
    expect_one_line_at(msg, "c.toml: gis.spacing");
    EXPECT_THAT(msg, HasSubstr("a run can index"));
}

// This process's own limit is finite, positive and no more than the system's memory; its peak
// resident size is at least a megabyte (the test executable and its libraries).
TEST(MemoryBudget, ThisProcessHasAFiniteLimitAndAPeak) {
    const MemoryLimit m = frana::memory_limit();
    EXPECT_GT(m.bytes, 0);
    EXPECT_LT(m.bytes, 1e15);
    EXPECT_FALSE(m.source.empty());
    EXPECT_GT(frana::peak_resident_bytes(), 1e6);
}

} // namespace
