// The lab cases of granular flows on inclined planes (thesis chapters 5.9.2 and 6), each run
// from its case file at the `quick` resolution on one thread (a run is then reproducible, and
// its figures are those of the case's README.md):
//   cases/lab/chute_two_plane/gravel.toml  37.5 deg onto 22.6 deg: the front passes the break
//                                          and stops on the lower plane;
//   cases/lab/erodible/slope40.toml        sand over a 5 mm bed of the same sand: the bed moves
//                                          and is taken up into the flow;
//   cases/lab/moriguchi/case.toml          sand onto a rigid plate: the normal force rises
//                                          from zero, peaks and falls to the deposit's load.
// Each is several minutes of one core: nightly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/case_runner.hpp"
#include "core/parallel.hpp"

namespace frana::test {
namespace {

/// One thread, as the README figures were measured: run_case passes the count to the driver,
/// but the thread limit is the caller's (core/parallel.hpp).
CaseRun run_one_thread(const std::string& file, const std::string& name) {
    const ThreadLimit limit(1);
    return run_case(std::filesystem::path(FRANA_SOURCE_DIR) / "cases/lab" / file, name,
                    std::nullopt, 1);
}

/// probes.csv as columns by name ("time" first).
struct Probes {
    std::vector<std::string> names;
    std::vector<std::vector<real>> columns;

    [[nodiscard]] const std::vector<real>& operator[](const std::string& name) const {
        const auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end()) ADD_FAILURE() << "no column " << name << " in probes.csv";
        return columns.at(static_cast<std::size_t>(it - names.begin()));
    }
    /// The value of column `name` at the last row with time <= t.
    [[nodiscard]] real at(const std::string& name, real t) const {
        const auto& time = (*this)["time"];
        const auto& c = (*this)[name];
        std::size_t k = 0;
        while (k + 1 < time.size() && time[k + 1] <= t) ++k;
        return c.at(k);
    }
};

Probes read_probes(const std::filesystem::path& file) {
    Probes p;
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    {
        std::stringstream s(line);
        for (std::string c; std::getline(s, c, ',');) p.names.push_back(c);
    }
    p.columns.resize(p.names.size());
    while (std::getline(in, line)) {
        std::stringstream s(line);
        std::size_t k = 0;
        for (std::string c; std::getline(s, c, ',') && k < p.columns.size(); ++k)
            p.columns[k].push_back(std::stod(c));
    }
    EXPECT_FALSE(p.columns.empty() || p.columns[0].empty()) << file;
    return p;
}

/// The volume-weighted centroid (x, z) of the centroid probe `name` at time t.
Vec3 centroid_at(const Probes& p, const std::string& name, real t) {
    return {p.at(name + ".x", t), p.at(name + ".y", t), p.at(name + ".z", t)};
}

/// The two-plane chute with gravel: the flow passes the break (x = 0) onto the 22.6 degree
/// plane and comes to rest there, well before the plane's end (x = 2.5 cos 22.6 = 2.31 m): the
/// kinetic energy falls below 1 % of its peak and the centroid moves less than h/5 over the
/// last 0.5 s. The front probe itself (the farthest node in a kept tet) does not stop: a few
/// nodes of the thinned fringe, where the sheet has lost most of its volume, still creep at
/// about 0.25 m/s at the end (README.md); it is bounded, not asserted to stop. The case's
/// yield_alpha (sqrt 3) is what lets the mass stop at all: with the seed's 1 the gravel's
/// simple-shear friction, 21 deg, is below the slope, and the front left the 2.5 m plane.
/// Measured (this test, 1 thread): front 1.105 m, centroid (0.055, 0.012) m moving 3.3 mm in
/// the last 0.5 s, E 0.0019 J of a peak 18.9 J, volume -75.2 % (not asserted; docs/basal-slip.md).
/// (`frana run --threads 1` gave 1.130 m, 1.9 mm, -76.3 %: the two runs are not bitwise equal.)
TEST(LabChutesNightly, TwoPlaneChutePassesTheBreakAndStops) {
    const auto run = run_one_thread("chute_two_plane/gravel.toml", "chute_two_plane_gravel");
    ASSERT_EQ(run.summary.status, "completed");
    const Probes p = read_probes(test_output("chute_two_plane_gravel") / "probes.csv");
    const real end = p["time"].back(), h = 0.025;
    const real front = p["front"].back();
    const Vec3 c = centroid_at(p, "c", end), c_before = centroid_at(p, "c", end - 0.5);
    const auto& energy = p["E"];
    const real peak = *std::max_element(energy.begin(), energy.end());
    std::printf("chute_two_plane gravel: front %.3f m at t = %.2f s, centroid (%.3f, %.3f) m, "
                "moved %.4f m in the last 0.5 s, E %.3g J (peak %.3g J), volume %+.1f %%\n",
                front, end, c.x(), c.z(), (c - c_before).norm(), energy.back(), peak,
                100 * run.volume_change());
    EXPECT_GT(front, 10 * h); // on the lower plane, 10 spacings past the break
    EXPECT_LT(front, 2.5 * std::cos(22.6 * std::numbers::pi / 180));
    EXPECT_LT((c - c_before).norm(), h / 5);
    EXPECT_LT(energy.back(), 0.01 * peak);
}

/// Sand over an erodible bed on a 40 degree slope: the bed ("bed", the release's sand under
/// another name, no-slip on the slope) is set moving and carried by the flow. The bed also
/// creeps by itself (its simple-shear friction, 19.8 deg, is below the slope), but slower than
/// a bound: it is one element thick, t = 5 mm, between the no-slip slope's nodes and its own,
/// so its shear stress is the weight of the layer along the slope, rho g t sin 40, and its
/// viscosity at least 2/3 mu (the frictional term only adds), which bounds its top's speed by
///   u_creep = rho g t^2 sin 40 / (2/3 mu) = 0.336 m/s
/// (measured in a run of the bed alone: 0.223 m/s at most, its centroid 0.190 m in 1 s).
/// Asserted: the bed's centroid moves down the slope by more than h and by more than u_creep
/// times the run's duration, and at the end at least 5 % of the bed's nodes (in kept tets) move
/// faster than 1.5 u_creep: only the flow can drive them so. Measured (this test, 1 thread):
/// 0.446 m and 759 of 2,316 nodes above 0.504 m/s, sand -31.7 %, bed -49.8 % (`frana run
/// --threads 1`: 0.438 m, 723 of 2,323; none in the bed-only run).
/// Material tags travel with the nodes and are never rewritten (a node the remesh adds takes
/// the majority tag of its tet), so no node changes material; nothing reports such a change,
/// and none is counted. Volumes are printed, not asserted.
TEST(LabChutesNightly, ErodibleBedIsEntrained) {
    const auto run = run_one_thread("erodible/slope40.toml", "erodible_slope40");
    ASSERT_EQ(run.summary.status, "completed");
    const Probes p = read_probes(test_output("erodible_slope40") / "probes.csv");
    const real h = 0.008, t = 0.005, theta = 40 * std::numbers::pi / 180;
    const real rho = 1420, g = 9.81, mu = 1.0;
    const real creep = rho * g * t * t * std::sin(theta) / (2.0 / 3.0 * mu);
    const Vec3 down(std::cos(theta), 0, -std::sin(theta));
    const real end = p["time"].back();
    const real shift = (centroid_at(p, "c_bed", end) - centroid_at(p, "c_bed", 0)).dot(down);
    const auto& c = run.cloud();
    index_t fast = 0, bed_nodes = 0;
    for (index_t i = 0; i < c.size(); ++i)
        if (!c.is_fixed(i) && c.material()[i] == 1 && !c.has(i, model::NodeFlag::isolated)) {
            ++bed_nodes;
            if (c.velocity()[i].norm() > 1.5 * creep) ++fast;
        }
    std::printf("erodible 40 deg: bed centroid %.4f m down the slope by t = %.2f s (own creep at "
                "most %.3f m), %d of %d bed nodes faster than %.3f m/s, volume sand %+.1f %%, "
                "bed %+.1f %%\n",
                shift, end, creep * end, fast, bed_nodes, 1.5 * creep, 100 * run.volume_change(0),
                100 * run.volume_change(1));
    EXPECT_GT(shift, h);
    EXPECT_GT(shift, creep * end);
    EXPECT_GT(fast, bed_nodes / 20);
}

/// Sand down a 45 degree flume onto a rigid plate across it: the force normal to the plate
/// (F.x in the flume's frame) is zero until the front arrives, rises to a peak, and falls to
/// a residual, the deposit's load. In x the static balance of the sand is F.x + (shear of the
/// floor on it) = W sin 45 (free-slip side walls carry no shear, the plate's shear is along
/// z), and the floor's shear resists the sand's downslope creep, so the residual is at most
/// W sin 45, W the weight of the sand still upstream of the plate (some overtops it). It is
/// not bounded below by the Coulomb share W (sin 45 - cos 45 tan phi_b): the slip law's viscous
/// part mu_b / h_slip (mu_b the apparent viscosity at phi_b) holds a creeping deposit more
/// than friction would. Asserted beyond that: the peak of the force's 50 ms running mean
/// exceeds its lowest value after the peak by 5 % and the residual (the mean over the last
/// 0.25 s), and the residual is at least half of W sin 45. Measured (1 thread): 0 N before
/// arrival, peak 267.2 N at t = 1.018 s, lowest after it 222.3 N (1.20 times less), residual
/// 237.7 N against W sin 45 = 315.9 N (0.75 of it), volume +0.12 %.
TEST(LabChutesNightly, MoriguchiForceRisesPeaksAndDecays) {
    const auto run = run_one_thread("moriguchi/case.toml", "moriguchi");
    ASSERT_EQ(run.summary.status, "completed");
    const Probes p = read_probes(test_output("moriguchi") / "probes.csv");
    const auto& time = p["time"];
    const auto& fx = p["F.x"];
    const auto& front = p["front"];
    const std::size_t n = time.size();
    // Before the front is within 2 h of the plate no face of it is wetted.
    real before = 0;
    for (std::size_t k = 0; k < n && front[k] < -0.05; ++k)
        before = std::max(before, std::abs(fx[k]));
    // The peak of the 50 ms running mean: the raw signal has spikes of one step.
    std::vector<real> smooth(n);
    for (std::size_t k = 0, lo = 0; k < n; ++k) {
        while (time[lo] < time[k] - 0.05) ++lo;
        real sum = 0;
        for (std::size_t j = lo; j <= k; ++j) sum += fx[j];
        smooth[k] = sum / static_cast<real>(k + 1 - lo);
    }
    const auto peak = std::max_element(smooth.begin(), smooth.end());
    const real t_peak = time[static_cast<std::size_t>(peak - smooth.begin())];
    const real dip = *std::min_element(peak, smooth.end()); // the decay after the peak
    // The residual: the mean over the last 0.25 s (the force of a deposit at rest fluctuates
    // from step to step with the remesh).
    real residual = 0;
    int count = 0;
    for (std::size_t k = 0; k < n; ++k)
        if (time[k] >= time.back() - 0.25) {
            residual += fx[k];
            ++count;
        }
    residual /= count;
    // The weight of the sand upstream of the plate, from the kept volume and the nodal volumes.
    const auto& c = run.cloud();
    real upstream = 0, all = 0;
    for (index_t i = 0; i < c.size(); ++i)
        if (!c.is_fixed(i)) {
            all += c.volume()[i];
            if (c.position()[i].x() < 0) upstream += c.volume()[i];
        }
    const real rho = 1379, g = 9.81, s = std::sin(std::numbers::pi / 4);
    const real load = rho * g * run.summary.volume_end.at(0) * (upstream / all) * s;
    std::printf("moriguchi: F.x before arrival %.3g N, peak (50 ms mean) %.1f N at t = %.3f s, "
                "lowest after it %.1f N, residual %.1f N (W sin 45 = %.1f N of the %.1f %% "
                "upstream), volume %+.2f %%\n",
                before, *peak, t_peak, dip, residual, load, 100 * upstream / all,
                100 * run.volume_change());
    EXPECT_EQ(before, 0);
    EXPECT_GT(*peak, 1.05 * dip);
    EXPECT_GT(*peak, residual);
    EXPECT_LT(residual, load);
    EXPECT_GT(residual, 0.5 * load);
}

} // namespace
} // namespace frana::test
