#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "io/case_toml.hpp"
#include "model/seeding.hpp"

namespace {

// The memory guard's node count (model::node_demand: walls and surfaces over h^2, blocks over
// h^3) against the particles the shipped lab cases really get at their default resolution. The
// seeded count differs by the lattice's end points, a factor (1 + h/L)^3 on a block L/h cells
// across, and by the clearance that drops block particles within h/2 of a wall: each an O(3h/L)
// relative term, and L/h >= 10 in these cases, so 30 % either way.
TEST(NodeDemand, CountsTheNodesTheLabCasesAreSeededWith) {
    for (const std::string name : {"dambreak", "chute45", "impulse_wave", "obstacle", "couette"}) {
        const auto spec = frana::io::load_case(std::string(FRANA_SOURCE_DIR) + "/cases/lab/" +
                                               name + "/case.toml");
        const double estimated = frana::model::node_demand(spec).nodes(spec.numerics.spacing);
        const double seeded = frana::model::seed_particles(spec).size();
        std::printf("%-14s seeded %8.0f, estimated %8.0f (%+.1f %%)\n", name.c_str(), seeded,
                    estimated, 100 * (estimated / seeded - 1));
        EXPECT_NEAR(estimated / seeded, 1.0, 0.3) << name;
    }
}

} // namespace
