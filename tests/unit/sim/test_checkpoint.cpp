#include <gtest/gtest.h>

#include "common/case_builder.hpp"
#include "common/error_message.hpp"
#include "common/test_folder.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "frana/version.hpp"
#include "io/case_toml.hpp"
#include "io/state_h5.hpp"
#include "sim/checkpoint.hpp"
#include "unit/sim/envelope_fixtures.hpp"

namespace {

namespace fs = std::filesystem;
using frana::index_t;
using frana::real;
using frana::Vec3;
using namespace frana::sim;

/// The small case (a 0.1 m box of water at h = 0.01 m) with a second material, a wall and probes.
const std::string case_text =
    frana::test::CaseText{.info = "name = \"checkpointed\"\n",
                          .time = "end = 1.0\ndt = 1e-3\n",
                          .materials = frana::test::CaseText::water + R"([[material]]
name = "mud"
model = "bingham"
density = 1800
viscosity = 10
yield_stress = 100
)",
                          .walls = "[[wall]]\nbox = [[0, 0, 0], [1, 1, 1]]\n",
                          .tail = R"([[probe]]
name = "front"
kind = "front"
material = "mud"
axis = "x"
[[probe]]
name = "c"
kind = "centroid"
material = "water"
)"}
        .text();

std::string read(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class CheckpointTest : public frana::test::TestFolder {
protected:
    void SetUp() override {
        TestFolder::SetUp();
        spec_ = frana::io::parse_case(case_text, dir_ / "case.toml");
        // Moving nodes of both materials and wall nodes, with every flag bit in use and values
        // that only a bitwise copy keeps (subnormal, -0, the last bit of a mantissa).
        for (index_t i = 0; i < 500; ++i) {
            frana::model::NodeInit n;
            const real s = static_cast<real>(i);
            n.position = Vec3(0.1 * s, std::nextafter(s, 1e9), -0.0);
            n.velocity = Vec3(std::numeric_limits<real>::denorm_min() * s, 1.0 / 3.0, -s);
            n.pressure = 1e5 / (s + 1);
            n.volume = 1e-6 * s;
            if (i % 5 == 0) {
                n.flags = frana::model::NodeFlag::wall;
                n.boundary = 0;
                n.normal = Vec3(0, 0, 1);
            } else {
                n.material = i % 2;
            }
            cloud_.add(n);
            cloud_.flags()[i] |= static_cast<frana::model::Flags>(i % 64 & 0b111001);
        }
        state_.time = 0.25;
        state_.step = 250;
        state_.dt = 1e-3;
        state_.next_output = 0.3;
        state_.next_checkpoint = std::numeric_limits<real>::infinity();
        state_.courant_h = 0.0047;
        state_.speed_limit = 12.5;
        state_.node_steps = 1.25e5;
        state_.nodes_max = 499;
        state_.wall_seconds = 12.0;
        state_.restarts = 1;
        state_.timings = {1, 2, 3, 4, 5};
        state_.volume_start = {1e-3, 2e-3};
        state_.ledger = VolumeLedger(state_.volume_start, std::vector<real>{0, 1e-6 / 3});
        (void)state_.ledger.step(std::vector<real>{1e-3, 2e-3}, std::vector<real>{0.9e-3, 2e-3},
                                 std::vector<real>{0, 1e-6}, std::vector<real>{0, 1e-7});
        state_.ledger.count_nodes(std::vector<index_t>{3, 1}, std::vector<index_t>{7, 2});
        state_.warnings = {"step 3: Picard stopped", "second, with UTF-8: \u00e9"};
        state_.retries = 3; // of this segment: not stored
        state_.resumed_from = state_.checkpoint_time = 0.125;
        state_.status = "stopped";
        probes_.samples = 251;
        probes_.time = 0.25;
        const real nan = std::numeric_limits<real>::quiet_NaN();
        probes_.row = {nan, 0.05, 0.05, 0.05}; // front of an empty material is NaN
        probes_.min = {nan, 0.04, 0.04, 0.04};
        probes_.max = {nan, 0.06, 0.06, 0.06};
        file_ = dir_ / "checkpoint.h5";
        write_checkpoint(file_, spec_, "0123456789abcdef", cloud_, state_, probes_);
    }

    std::string input_error_of(const fs::path& file, const std::string& hash = "0123456789abcdef") {
        return frana::test::input_error_of([&] { return read_checkpoint(file, spec_, hash); });
    }

    frana::model::CaseSpec spec_;
    frana::model::ParticleCloud cloud_;
    RunState state_;
    ProbeState probes_;
    fs::path file_;
};

template <typename T>
bool same_bits(std::span<const T> a, std::span<const T> b) {
    if (a.size() != b.size()) return false;
    return a.empty() || std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

TEST_F(CheckpointTest, RoundTripsEveryFieldBitwise) {
    const Checkpoint c = read_checkpoint(file_, spec_, "0123456789abcdef");
    ASSERT_EQ(c.cloud.size(), cloud_.size());
    EXPECT_TRUE(same_bits<Vec3>(c.cloud.position(), cloud_.position()));
    EXPECT_TRUE(same_bits<Vec3>(c.cloud.velocity(), cloud_.velocity()));
    EXPECT_TRUE(same_bits<Vec3>(c.cloud.normal(), cloud_.normal()));
    EXPECT_TRUE(same_bits<real>(c.cloud.pressure(), cloud_.pressure()));
    EXPECT_TRUE(same_bits<real>(c.cloud.volume(), cloud_.volume()));
    EXPECT_TRUE(same_bits<index_t>(c.cloud.material(), cloud_.material()));
    EXPECT_TRUE(same_bits<index_t>(c.cloud.boundary(), cloud_.boundary()));
    EXPECT_TRUE(same_bits<frana::model::Flags>(c.cloud.flags(), cloud_.flags()));

    const RunState& p = c.state;
    EXPECT_EQ(p.time, 0.25);
    EXPECT_EQ(p.step, 250);
    EXPECT_EQ(p.dt, 1e-3);
    EXPECT_EQ(p.next_output, 0.3);
    EXPECT_TRUE(std::isinf(p.next_checkpoint));
    EXPECT_EQ(p.courant_h, 0.0047);
    EXPECT_EQ(p.speed_limit, 12.5);
    EXPECT_EQ(p.node_steps, 1.25e5);
    EXPECT_EQ(p.nodes_max, 499);
    EXPECT_EQ(p.wall_seconds, 12.0);
    EXPECT_EQ(p.wall_earlier, 12.0); // the segments before the one that reads it
    EXPECT_EQ(p.restarts, 1);
    EXPECT_EQ(p.timings.other, 5);
    EXPECT_EQ(p.volume_start, state_.volume_start);
    EXPECT_EQ(p.ledger.values(), state_.ledger.values());
    EXPECT_EQ(p.warnings, state_.warnings);
    // What belongs to one segment of the run is not stored.
    EXPECT_EQ(p.retries, 0);
    EXPECT_FALSE(p.resumed_from.has_value());
    EXPECT_FALSE(p.checkpoint_time.has_value());
    EXPECT_EQ(p.status, "completed");
    EXPECT_EQ(c.probes.samples, 251);
    EXPECT_TRUE(same_bits<real>(c.probes.row, probes_.row));
    EXPECT_TRUE(same_bits<real>(c.probes.min, probes_.min));
    EXPECT_TRUE(same_bits<real>(c.probes.max, probes_.max));
    EXPECT_EQ(c.frana_version, frana::version_string);
}

TEST_F(CheckpointTest, AdvectedDomainRoundTripsAndABadIndexIsRefused) {
    // The last step's domain (numerics.advected_alpha): its positions bitwise, its tets and the
    // map from the cloud's nodes to its rows (-1: a node added since) as they were.
    frana::mesh::AdvectedDomainData d;
    d.x = {Vec3(0, 0, 0), Vec3(1e-3, 0, 0), Vec3(0, 1e-3, 0), Vec3(0, 0, 1e-3),
           Vec3(1e-3, 1e-3, 1e-3 / 3)};
    d.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
    d.captured_of.assign(static_cast<std::size_t>(cloud_.size()), frana::invalid_index);
    for (index_t i = 0; i < 5; ++i) d.captured_of[static_cast<std::size_t>(2 * i)] = i;
    write_checkpoint(file_, spec_, "0123456789abcdef", cloud_, state_, probes_, nullptr, &d);
    const Checkpoint c = read_checkpoint(file_, spec_, "0123456789abcdef");
    ASSERT_TRUE(c.advected.has_value());
    EXPECT_TRUE(same_bits<Vec3>(c.advected->x, d.x));
    EXPECT_EQ(c.advected->tets, d.tets);
    EXPECT_EQ(c.advected->captured_of, d.captured_of);
    // Without the arrays (a run with the domain off) there is none.
    write_checkpoint(file_, spec_, "0123456789abcdef", cloud_, state_, probes_);
    EXPECT_FALSE(read_checkpoint(file_, spec_, "0123456789abcdef").advected.has_value());
    // A tet vertex beyond the captured positions: one line naming the array.
    d.tets[1][3] = 5;
    write_checkpoint(file_, spec_, "0123456789abcdef", cloud_, state_, probes_, nullptr, &d);
    const std::string msg = input_error_of(file_);
    EXPECT_NE(msg.find("/solver/mesh.advected_tets: holds 5"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST_F(CheckpointTest, RewriteKeepsTheOldFileUntilTheNewOneIsComplete) {
    const std::string before = read(file_);
    // A write that fails (a material id with no name) leaves the old file as it was.
    frana::model::ParticleCloud bad = cloud_;
    bad.material()[1] = 7;
    EXPECT_THROW(write_checkpoint(file_, spec_, "h", bad, state_, probes_), std::exception);
    EXPECT_EQ(read(file_), before);
    for (const auto& e : fs::directory_iterator(dir_))
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(CheckpointTest, CaseHashMismatchIsOneLineNamingBothHashes) {
    const std::string msg = input_error_of(file_, "fedcba9876543210");
    EXPECT_NE(msg.find(file_.string() + ": written for a case file with hash 0123456789abcdef"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("fedcba9876543210"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST_F(CheckpointTest, OtherProbesAreRefused) {
    spec_.probes.pop_back(); // the case now has 1 column, the checkpoint 4
    const std::string msg = input_error_of(file_);
    EXPECT_NE(msg.find("/solver/probes.row: has 4 values (expected 1 for this case)"),
              std::string::npos)
        << msg;
}

TEST_F(CheckpointTest, CaseStateFileIsNotACheckpoint) {
    frana::io::StateHeader h;
    h.case_hash = "0123456789abcdef";
    h.dt = 1e-3;
    h.material_names = {"water", "mud"};
    const fs::path file = dir_ / "case.h5";
    frana::io::write_state(file, h, cloud_);
    const std::string msg = input_error_of(file);
    EXPECT_NE(msg.find("missing: not a checkpoint written by frana run"), std::string::npos) << msg;
}

// Every truncation of the file is a clear InputError naming it: never a crash, never another
// exception (16 lengths from 0 to the whole file less one byte).
TEST_F(CheckpointTest, EveryTruncationIsAnInputError) {
    const std::string bytes = read(file_);
    for (int k = 0; k < 16; ++k) {
        const std::size_t length = k == 15 ? bytes.size() - 1 : bytes.size() * k / 15;
        const fs::path cut = dir_ / fmt::format("cut_{}.h5", k);
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, length);
        const std::string msg = input_error_of(cut);
        EXPECT_NE(msg.find(cut.string()), std::string::npos) << length << " bytes: " << msg;
    }
}

// A changed byte anywhere (64 positions over the file): an InputError or, where the byte is
// unused padding, the same content as before; never a crash or a silently different state.
// A changed byte in the particle data is caught by the content hash.
TEST_F(CheckpointTest, CorruptedBytesAreCaughtOrHarmless) {
    const std::string bytes = read(file_);
    int refused = 0;
    for (int k = 0; k < 64; ++k) {
        std::string damaged = bytes;
        const std::size_t at = (bytes.size() - 1) * static_cast<std::size_t>(k) / 63;
        damaged[at] = static_cast<char>(damaged[at] ^ 0x5a);
        const fs::path file = dir_ / fmt::format("flip_{}.h5", k);
        std::ofstream(file, std::ios::binary) << damaged;
        try {
            const Checkpoint c = read_checkpoint(file, spec_, "0123456789abcdef");
            EXPECT_TRUE(same_bits<Vec3>(c.cloud.position(), cloud_.position())) << "byte " << at;
            EXPECT_TRUE(same_bits<Vec3>(c.cloud.velocity(), cloud_.velocity())) << "byte " << at;
            EXPECT_TRUE(same_bits<real>(c.cloud.pressure(), cloud_.pressure())) << "byte " << at;
        } catch (const frana::InputError& e) {
            EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
            ++refused;
        }
    }
    EXPECT_GT(refused, 32); // most bytes of the file are data or checked metadata

    // A position coordinate found by its bytes (unique in the file): its change is invisible
    // to HDF5 and only the content hash sees it.
    const real v = cloud_.position()[123].y();
    const std::string pattern(reinterpret_cast<const char*>(&v), sizeof v);
    const std::size_t at = bytes.find(pattern);
    ASSERT_NE(at, std::string::npos);
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 1);
    const fs::path file = dir_ / "flipped_velocity.h5";
    std::ofstream(file, std::ios::binary) << damaged;
    const std::string msg = input_error_of(file);
    EXPECT_NE(msg.find("does not match its content_hash"), std::string::npos) << msg;
}

// The envelope of a case with basal nodes travels in the checkpoint, bitwise (NaN arrival
// times and surfaces included); a run resumed from it continues the maxima exactly as the
// unbroken run; a checkpoint without envelope arrays starts the envelope afresh.
class CheckpointEnvelopeTest : public frana::test::TestFolder {};

TEST_F(CheckpointEnvelopeTest, ResumedEnvelopeContinuesTheMaxima) {
    frana::model::CaseSpec spec = frana::io::parse_case(case_text, dir_ / "case.toml");
    spec.materials.set_water(0, true);
    frana::test::Layer layer(5, 4);
    const auto node = layer.block(
        0, 4, 0, 3, 2, layer.h, [](int, int, int) { return 0; }, 0.15);
    const auto set_top = [&](real z, real speed) {
        for (const auto& column : node)
            for (const auto& n : column) {
                layer.cloud.position()[n.back()].z() = z;
                layer.cloud.velocity()[n.back()] = Vec3(speed, 0, 0);
            }
    };
    // The case's materials are water (id 0) and mud: the layer's nodes are water.
    const auto envelope_of = [&](const frana::model::ParticleCloud& cloud) {
        frana::sim::EnvelopeOptions o;
        o.spacing = layer.h;
        return Envelope(cloud, spec.materials, o);
    };
    Envelope unbroken = envelope_of(layer.cloud);
    unbroken.update(0, layer.cloud, layer.mesh);
    set_top(3.5 * layer.h, 2.0);
    unbroken.update(0.1, layer.cloud, layer.mesh);

    const fs::path file = dir_ / "checkpoint.h5";
    const EnvelopeState saved = unbroken.state();
    RunState state;
    state.dt = 1e-3;
    state.volume_start = {0, 0};
    ProbeState probes;
    probes.row = probes.min = probes.max = {0, 0, 0, 0};
    write_checkpoint(file, spec, "h", layer.cloud, state, probes, &saved);
    set_top(1.25 * layer.h, 0.5);
    unbroken.update(0.2, layer.cloud, layer.mesh);

    Checkpoint c = read_checkpoint(file, spec, "h");
    ASSERT_TRUE(c.envelope.has_value());
    const EnvelopeState& r = *c.envelope;
    EXPECT_EQ(r.started, saved.started);
    EXPECT_EQ(r.time, 0.1);
    EXPECT_TRUE(same_bits<real>(r.max_flow_height, saved.max_flow_height));
    EXPECT_TRUE(same_bits<real>(r.flow_height, saved.flow_height));
    EXPECT_TRUE(same_bits<real>(r.arrival_time, saved.arrival_time));
    EXPECT_TRUE(same_bits<real>(r.max_surface_elevation, saved.max_surface_elevation));
    EXPECT_TRUE(same_bits<real>(r.initial_water_elevation, saved.initial_water_elevation));
    EXPECT_TRUE(same_bits<real>(r.max_speed, saved.max_speed));
    EXPECT_EQ(r.wetted, saved.wetted);
    EXPECT_TRUE(same_bits<real>(std::span<const real>(&r.still_water_level, 1),
                                std::span<const real>(&saved.still_water_level, 1)));

    // Continue on the checkpoint's cloud (the same nodes in the same order).
    Envelope resumed = envelope_of(c.cloud);
    resumed.restore(r);
    set_top(1.25 * layer.h, 0.5);
    resumed.update(0.2, layer.cloud, layer.mesh);
    const auto& a = unbroken.data();
    const auto& b = resumed.data();
    EXPECT_TRUE(same_bits<real>(a.max_flow_height, b.max_flow_height));
    EXPECT_TRUE(same_bits<real>(a.flow_height, b.flow_height));
    EXPECT_TRUE(same_bits<real>(a.arrival_time, b.arrival_time));
    EXPECT_TRUE(same_bits<real>(a.max_surface_elevation, b.max_surface_elevation));
    EXPECT_TRUE(same_bits<real>(a.initial_water_elevation, b.initial_water_elevation));
    EXPECT_TRUE(same_bits<real>(a.max_speed, b.max_speed));
    EXPECT_EQ(a.wetted, b.wetted);
    // The maxima are those of the raised state, not of the last one.
    const index_t inside = layer.row_of(1, 1);
    EXPECT_NEAR(b.max_flow_height[static_cast<std::size_t>(2 * inside)], 3.5 * layer.h, 1e-15);
    EXPECT_NEAR(b.flow_height[static_cast<std::size_t>(2 * inside)], 1.25 * layer.h, 1e-15);
    EXPECT_EQ(b.max_speed[static_cast<std::size_t>(inside)], 2.0);

    // Without an envelope: none read back. With one of the wrong size: refused on writing.
    write_checkpoint(file, spec, "h", layer.cloud, state, probes);
    EXPECT_FALSE(read_checkpoint(file, spec, "h").envelope.has_value());
    EnvelopeState short_state = saved;
    short_state.max_flow_height.pop_back();
    EXPECT_THROW(write_checkpoint(file, spec, "h", layer.cloud, state, probes, &short_state),
                 std::invalid_argument);
}

} // namespace
