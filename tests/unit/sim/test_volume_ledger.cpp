#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/ParticleCloud.hpp"
#include "sim/volume_ledger.hpp"

namespace {

using frana::real;
using frana::sim::VolumeLedger;

// Volumes of order 1: the sums telescope, so they hold to a few ulps of the largest term.
constexpr real tight = 1e-14;

// The parts add up to the change whatever moves volume between kept, flying and outflow:
// total(n) = total(0) + sum(solver) + sum(remesh).
TEST(VolumeLedger, PartsAddUpToTheChangeOfEachMaterial) {
    VolumeLedger ledger(std::vector<real>{1.0, 2.0}, std::vector<real>{0.0, 0.1});
    // step 1: the solver loses 1 %, nothing remeshed yet
    auto s = ledger.step(std::vector<real>{1.0, 2.0}, std::vector<real>{0.99, 2.02},
                         std::vector<real>{0.0, 0.1}, std::vector<real>{0.0, 0.0});
    EXPECT_NEAR(s.solver[0], -0.01, tight);
    EXPECT_NEAR(s.remesh[0], 0.0, tight);
    EXPECT_NEAR(s.solver[1], 0.02, tight);
    // step 2: the remesh drops 0.05 of material 0; 0.03 of material 1 starts flying (kept
    // loses it, flying gains it: no remesh loss), and 0.2 leaves the domain
    s = ledger.step(std::vector<real>{0.94, 2.02 - 0.03 - 0.2}, std::vector<real>{0.94, 1.79},
                    std::vector<real>{0.0, 0.13}, std::vector<real>{0.0, 0.2});
    EXPECT_NEAR(s.solver[0], 0.0, tight);
    EXPECT_NEAR(s.remesh[0], -0.05, tight);
    EXPECT_NEAR(s.remesh[1], 0.0, tight);
    for (std::size_t m = 0; m < 2; ++m)
        EXPECT_NEAR(ledger.total()[m], ledger.start()[m] + ledger.solver()[m] + ledger.remesh()[m],
                    tight);
    EXPECT_NEAR(ledger.total()[0], 0.94, tight);
    EXPECT_NEAR(ledger.total()[1], 1.79 + 0.13 + 0.2, tight);
    // the last remesh: the flying volume of material 1 lands and the mesh gains 0.01 more
    ledger.close(std::vector<real>{0.94, 1.79 + 0.13 + 0.01}, std::vector<real>{0.0, 0.0},
                 std::vector<real>{0.0, 0.2});
    EXPECT_NEAR(ledger.remesh()[1], 0.01, tight);
    EXPECT_NEAR(ledger.total()[1] - ledger.start()[1], 0.02 + 0.01, tight);
}

// The checkpoint's array gives back the same ledger; a wrong length is refused.
TEST(VolumeLedger, ValuesRoundTrip) {
    VolumeLedger ledger(std::vector<real>{1.0, 2.0, 3.0}, std::vector<real>{0.0, 0.0, 0.5});
    (void)ledger.step(std::vector<real>{1.0, 2.0, 3.0}, std::vector<real>{0.9, 2.1, 3.0},
                      std::vector<real>{0.0, 0.0, 0.4}, std::vector<real>{0.0, 0.0, 0.0});
    ledger.count_nodes(std::vector<frana::index_t>{4, 0, 1}, std::vector<frana::index_t>{2});
    const VolumeLedger back = VolumeLedger::from_values(ledger.values(), 3);
    EXPECT_EQ(back.values(), ledger.values());
    EXPECT_EQ(back.added(), (std::vector<real>{4, 0, 1}));
    EXPECT_EQ(back.removed(), (std::vector<real>{2, 0, 0}));
    EXPECT_THROW((void)VolumeLedger::from_values(ledger.values(), 2), std::invalid_argument);
}

// Flying volume: what the isolated moving particles carry, by material; others do not count.
TEST(VolumeLedger, FlyingVolumeIsTheIsolatedParticlesVolume) {
    frana::model::ParticleCloud cloud;
    for (int i = 0; i < 4; ++i) {
        frana::model::NodeInit n;
        n.material = i % 2;
        n.volume = 0.5 + i;
        cloud.add(n);
    }
    cloud.flags()[1] |= frana::model::NodeFlag::isolated;
    cloud.flags()[2] |= frana::model::NodeFlag::isolated;
    const auto f = frana::sim::flying_volume(cloud, 2);
    EXPECT_DOUBLE_EQ(f[0], 2.5);
    EXPECT_DOUBLE_EQ(f[1], 1.5);
}

} // namespace
