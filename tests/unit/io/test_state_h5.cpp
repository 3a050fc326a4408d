#include <gtest/gtest.h>

#include "common/error_message.hpp"
#include "common/test_folder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

// The tests tamper with valid files through HDF5 itself (delete a group, change an attribute),
// which the public API rightly cannot do. The unit-test target gets no HDF5 include folder, so
// take Debian's serial HDF5 from its system location; libhdf5 is linked through frana_lib.
#if __has_include(<hdf5/serial/hdf5.h>)
#include <hdf5/serial/hdf5.h>
#else
#include <hdf5.h>
#endif

#include "core/error.hpp"
#include "io/state_h5.hpp"
#include "model/ParticleCloud.hpp"

namespace fs = std::filesystem;
using frana::index_t;
using frana::Vec3;
using frana::io::read_state;
using frana::io::SolverArray;
using frana::io::State;
using frana::io::StateHeader;
using frana::io::write_state;
using frana::model::Flags;
using frana::model::NodeFlag;
using frana::model::NodeInit;
using frana::model::ParticleCloud;
using frana::test::input_error_of;

namespace {

class StateH5 : public frana::test::TestFolder {
protected:
    [[nodiscard]] std::vector<std::string> listing(const fs::path& folder) const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(folder))
            names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
};

/// Closes an HDF5 id at scope exit (the test's own tampering only).
struct Id {
    Id(hid_t i, herr_t (*c)(hid_t)) : id(i), closer(c) {}
    Id(const Id&) = delete;
    Id& operator=(const Id&) = delete;
    ~Id() {
        if (id >= 0) closer(id);
    }
    hid_t id;
    herr_t (*closer)(hid_t);
};

/// Opens `file` read-write, hands the root group to `edit`, closes everything.
template <typename F>
void tamper(const fs::path& file, F&& edit) {
    const Id h5{H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(h5.id, 0) << file;
    const Id root{H5Gopen2(h5.id, "/", H5P_DEFAULT), H5Gclose};
    ASSERT_GE(root.id, 0);
    edit(root.id);
}

/// Replaces /particles/NAME by a 1-D double dataset of `rows` zeros.
void replace_with_doubles(hid_t root, const char* path, hsize_t rows) {
    ASSERT_GE(H5Ldelete(root, path, H5P_DEFAULT), 0);
    const Id space{H5Screate_simple(1, &rows, nullptr), H5Sclose};
    const Id dataset{
        H5Dcreate2(root, path, H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose};
    ASSERT_GE(dataset.id, 0);
    const std::vector<double> zeros(rows, 0.0);
    ASSERT_GE(H5Dwrite(dataset.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data()),
              0);
}

/// Layout and filter count of a dataset of a written file.
std::pair<H5D_layout_t, int> storage_of(const fs::path& file, const char* path) {
    const Id h5{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    const Id dataset{H5Dopen2(h5.id, path, H5P_DEFAULT), H5Dclose};
    const Id dcpl{H5Dget_create_plist(dataset.id), H5Pclose};
    return {H5Pget_layout(dcpl.id), H5Pget_nfilters(dcpl.id)};
}

/// The bit patterns of doubles: equality that sees -0.0 and NaN payloads.
std::vector<std::uint64_t> bits(std::span<const double> values) {
    std::vector<std::uint64_t> out;
    out.reserve(values.size());
    for (const double v : values) out.push_back(std::bit_cast<std::uint64_t>(v));
    return out;
}
std::vector<std::uint64_t> bits(std::span<const Vec3> values) {
    std::vector<std::uint64_t> out;
    for (const Vec3& v : values)
        for (int k = 0; k < 3; ++k) out.push_back(std::bit_cast<std::uint64_t>(v[k]));
    return out;
}
template <typename T>
std::vector<T> copy(std::span<const T> values) {
    return {values.begin(), values.end()};
}

/// n nodes of every kind with seeded random values: particles of materials 0..2 (some with
/// mesh-state flags), wall nodes (material -1) and basal nodes, and a few awkward doubles.
ParticleCloud mixed_cloud(index_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> coord(-1e4, 1e4);
    std::uniform_int_distribution<int> pick(0, 99);
    const auto random_vec = [&] { return Vec3(coord(rng), coord(rng), coord(rng)); };
    ParticleCloud cloud;
    std::vector<Flags> raw(static_cast<std::size_t>(n));
    for (index_t i = 0; i < n; ++i) {
        NodeInit node;
        node.position = random_vec();
        node.volume = std::abs(coord(rng)) * 1e-6;
        const int kind = pick(rng);
        if (kind < 10) { // wall
            node.flags = NodeFlag::wall;
            node.normal = random_vec().normalized();
            node.boundary = kind % 3;
        } else if (kind < 25) { // basal, sometimes active
            node.flags =
                kind % 2 ? Flags{NodeFlag::basal | NodeFlag::active} : Flags{NodeFlag::basal};
            node.normal = random_vec().normalized();
            node.boundary = 3 + kind % 2;
            node.area = std::abs(coord(rng)) * 1e-3;
        } else { // a particle of one of three materials
            node.material = kind % 3;
            node.velocity = random_vec() * 1e-3;
            node.pressure = coord(rng) * 1e3;
            node.acceleration = random_vec() * 1e-2;
            node.pressure_rate = coord(rng) * 1e5;
            node.flags = kind % 4 == 0   ? Flags{NodeFlag::free_surface | NodeFlag::active}
                         : kind % 4 == 1 ? Flags{NodeFlag::isolated}
                                         : Flags{NodeFlag::active};
        }
        raw[static_cast<std::size_t>(i)] = node.flags;
        cloud.add(node);
    }
    for (index_t i = 0; i < n; ++i) cloud.flags()[i] = raw[static_cast<std::size_t>(i)];
    if (n >= 4) { // values whose bits a careless round trip would change
        cloud.pressure()[0] = -0.0;
        cloud.pressure()[1] = std::numeric_limits<double>::denorm_min();
        cloud.volume()[2] = std::bit_cast<double>(std::uint64_t{0x7ff8'0000'dead'beefULL});
        cloud.velocity()[3] = Vec3(std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::max(), -1e-310);
    }
    return cloud;
}

StateHeader full_header() {
    StateHeader h;
    h.case_name = "vajont – 1963"; // non-ASCII on purpose
    h.case_hash = "sha256:9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08";
    h.crs_wkt = R"(PROJCRS["WGS 84 / UTM zone 33N",BASEGEOGCRS["WGS 84",DATUM["World Geodetic)"
                R"( System 1984",ELLIPSOID["WGS 84",6378137,298.257223563]]],ID["EPSG",32633]])";
    h.origin = {757000.25, 5130000.5, 600.125};
    h.time = 12.345678901234567;
    h.step = 987654321012LL;
    h.dt = 1.0 / 3.0;
    h.material_names = {"rock", "water", "debris"};
    return h;
}

void expect_same_cloud(const ParticleCloud& a, const ParticleCloud& b) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(bits(a.position()), bits(b.position()));
    EXPECT_EQ(bits(a.velocity()), bits(b.velocity()));
    EXPECT_EQ(bits(a.pressure()), bits(b.pressure()));
    EXPECT_EQ(copy(a.material()), copy(b.material()));
    EXPECT_EQ(copy(a.flags()), copy(b.flags()));
    EXPECT_EQ(bits(a.volume()), bits(b.volume()));
    EXPECT_EQ(bits(a.normal()), bits(b.normal()));
    EXPECT_EQ(copy(a.boundary()), copy(b.boundary()));
    EXPECT_EQ(bits(a.area()), bits(b.area()));
    EXPECT_EQ(bits(a.acceleration()), bits(b.acceleration()));
    EXPECT_EQ(bits(a.pressure_rate()), bits(b.pressure_rate()));
}

} // namespace

TEST_F(StateH5, MixedCloudAndFullHeaderRoundTripBitwise) {
    const ParticleCloud cloud = mixed_cloud(1000, 42);
    ASSERT_GT(cloud.count(NodeFlag::wall), 0);
    ASSERT_GT(cloud.count(NodeFlag::basal), 0);
    ASSERT_GT(cloud.count(NodeFlag::isolated), 0); // mesh-state flags are really in the cloud
    ASSERT_GT(cloud.count(NodeFlag::free_surface), 0);
    const StateHeader header = full_header();
    const fs::path file = dir_ / "case.h5";

    write_state(file, header, cloud);
    const State state = read_state(file);

    EXPECT_EQ(state.header, header);
    expect_same_cloud(state.cloud, cloud);
    EXPECT_TRUE(state.solver.empty());
    EXPECT_EQ(listing(dir_), std::vector<std::string>{"case.h5"}); // no temporary left
}

TEST_F(StateH5, DefaultHeaderCarriesTheFranaVersion) {
    EXPECT_EQ(StateHeader{}.frana_version, std::string(frana::version_string));
    EXPECT_FALSE(StateHeader{}.frana_version.empty());
}

TEST_F(StateH5, EmptyCloudAndEmptyHeaderRoundTrip) {
    const fs::path file = dir_ / "empty.h5";
    StateHeader header;
    header.frana_version = ""; // every string empty, no materials
    write_state(file, header, ParticleCloud{});
    const State state = read_state(file);
    EXPECT_EQ(state.header, header);
    EXPECT_EQ(state.cloud.size(), 0);
}

TEST_F(StateH5, LargeCloudIsChunkedCompressedAndRoundTrips) {
    // More than two chunks of 32768 rows, the last one partial.
    const ParticleCloud cloud = mixed_cloud(70001, 7);
    const fs::path file = dir_ / "checkpoint.h5";
    write_state(file, full_header(), cloud);
    expect_same_cloud(read_state(file).cloud, cloud);

    const auto [layout, filters] = storage_of(file, "/particles/position");
    EXPECT_EQ(layout, H5D_CHUNKED);
    EXPECT_EQ(filters, 2); // shuffle + deflate
    const auto [flags_layout, flags_filters] = storage_of(file, "/particles/flags");
    EXPECT_EQ(flags_layout, H5D_CHUNKED);
    EXPECT_EQ(flags_filters, 2);
}

TEST_F(StateH5, SmallArraysAreContiguous) {
    const fs::path file = dir_ / "case.h5";
    write_state(file, full_header(), mixed_cloud(1000, 1));
    const auto [layout, filters] = storage_of(file, "/particles/position");
    EXPECT_EQ(layout, H5D_CONTIGUOUS);
    EXPECT_EQ(filters, 0);
}

TEST_F(StateH5, CrsWktLongerThanACompactAttributeRoundTrips) {
    StateHeader header = full_header();
    header.crs_wkt.clear();
    while (header.crs_wkt.size() < 100000) header.crs_wkt += full_header().crs_wkt;
    const fs::path file = dir_ / "case.h5";
    write_state(file, header, mixed_cloud(10, 3));
    EXPECT_EQ(read_state(file).header.crs_wkt, header.crs_wkt);
}

TEST_F(StateH5, SolverArraysRoundTripInNameOrder) {
    const std::vector<SolverArray> solver = {
        {"velocity_previous", 3, {1.5, -2.25, 3.0, 4.0, 5.0, -0.0}},
        {"max_speed", 1, {0.5, 0.25, 0.125}},
        {"empty", 2, {}},
    };
    const fs::path file = dir_ / "checkpoint.h5";
    write_state(file, full_header(), mixed_cloud(2, 5), solver);
    const State state = read_state(file);
    const std::vector<SolverArray> expected = {solver[2], solver[1], solver[0]}; // by name
    ASSERT_EQ(state.solver.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(state.solver[i].name, expected[i].name);
        EXPECT_EQ(state.solver[i].columns, expected[i].columns);
        EXPECT_EQ(bits(state.solver[i].values), bits(expected[i].values)) << expected[i].name;
    }
}

TEST_F(StateH5, InvalidDataIsRefusedBeforeAnyFileIsWritten) {
    const fs::path file = dir_ / "case.h5";
    StateHeader header = full_header();
    header.material_names.resize(2); // the cloud uses material 2
    EXPECT_THROW(write_state(file, header, mixed_cloud(100, 9)), std::invalid_argument);
    const std::vector<SolverArray> ragged = {{"a", 3, {1, 2, 3, 4}}};
    EXPECT_THROW(write_state(file, full_header(), ParticleCloud{}, ragged), std::invalid_argument);
    const std::vector<SolverArray> slash = {{"a/b", 1, {1}}};
    EXPECT_THROW(write_state(file, full_header(), ParticleCloud{}, slash), std::invalid_argument);
    const std::vector<SolverArray> twice = {{"a", 1, {1}}, {"a", 1, {2}}};
    EXPECT_THROW(write_state(file, full_header(), ParticleCloud{}, twice), std::invalid_argument);
    EXPECT_TRUE(listing(dir_).empty());
}

TEST_F(StateH5, RewriteReplacesTheFile) {
    const fs::path file = dir_ / "checkpoint.h5";
    write_state(file, full_header(), mixed_cloud(500, 1));
    StateHeader later = full_header();
    later.step = 2;
    const ParticleCloud cloud = mixed_cloud(300, 2);
    write_state(file, later, cloud);
    const State state = read_state(file);
    EXPECT_EQ(state.header.step, 2);
    expect_same_cloud(state.cloud, cloud);
    EXPECT_EQ(listing(dir_), std::vector<std::string>{"checkpoint.h5"});
}

TEST_F(StateH5, MissingFileIsAnInputErrorNamingIt) {
    const fs::path file = dir_ / "no_such.h5";
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
}

TEST_F(StateH5, NonHdf5FileIsAnInputErrorNamingIt) {
    const fs::path file = dir_ / "case.h5";
    std::ofstream(file) << "[case]\nname = \"not hdf5\"\n";
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("not an HDF5 file"), std::string::npos) << msg;
}

TEST_F(StateH5, TruncatedFileIsAnInputErrorNamingIt) {
    const fs::path whole = dir_ / "whole.h5";
    write_state(whole, full_header(), mixed_cloud(1000, 11));
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const fs::path file = dir_ / "half.h5";
    std::ofstream(file, std::ios::binary) << bytes.substr(0, bytes.size() / 2);

    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot read"), std::string::npos) << msg;
}

TEST_F(StateH5, Hdf5FileOfAnotherProgramIsNotAFranaStateFile) {
    const fs::path file = dir_ / "other.h5";
    {
        const Id h5{H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
        ASSERT_GE(h5.id, 0);
    }
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("not a frana state file"), std::string::npos) << msg;
}

TEST_F(StateH5, FileWithoutParticlesIsAnInputErrorNamingTheGroup) {
    const fs::path file = dir_ / "case.h5";
    write_state(file, full_header(), mixed_cloud(100, 13));
    tamper(file, [](hid_t root) { ASSERT_GE(H5Ldelete(root, "particles", H5P_DEFAULT), 0); });
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("/particles: missing group"), std::string::npos) << msg;
}

TEST_F(StateH5, MissingDatasetIsAnInputErrorNamingIt) {
    const fs::path file = dir_ / "case.h5";
    write_state(file, full_header(), mixed_cloud(100, 13));
    tamper(file,
           [](hid_t root) { ASSERT_GE(H5Ldelete(root, "particles/normal", H5P_DEFAULT), 0); });
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("/particles/normal: missing dataset"), std::string::npos) << msg;
}

TEST_F(StateH5, WrongFormatVersionIsAnInputError) {
    const fs::path file = dir_ / "case.h5";
    write_state(file, full_header(), mixed_cloud(100, 17));
    tamper(file, [](hid_t root) {
        const Id attr{H5Aopen(root, "format_version", H5P_DEFAULT), H5Aclose};
        const std::int32_t two = 2;
        ASSERT_GE(H5Awrite(attr.id, H5T_NATIVE_INT32, &two), 0);
    });
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("format_version: 2 is not supported"), std::string::npos) << msg;
}

TEST_F(StateH5, ArrayShorterThanTheCountIsAnInputError) {
    const fs::path file = dir_ / "case.h5";
    write_state(file, full_header(), mixed_cloud(100, 19));
    tamper(file, [](hid_t root) { replace_with_doubles(root, "particles/pressure", 99); });
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("/particles/pressure: has shape 99"), std::string::npos) << msg;
}

TEST_F(StateH5, ArrayOfTheWrongTypeIsAnInputError) {
    const fs::path file = dir_ / "case.h5";
    write_state(file, full_header(), mixed_cloud(100, 23));
    tamper(file, [](hid_t root) { replace_with_doubles(root, "particles/material", 100); });
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find("/particles/material: has the wrong type"), std::string::npos) << msg;
}

TEST_F(StateH5, MaterialIdWithoutANameIsAnInputError) {
    const fs::path file = dir_ / "case.h5";
    write_state(file, full_header(), mixed_cloud(100, 29));
    tamper(file, [](hid_t root) {
        const Id dataset{H5Dopen2(root, "particles/material", H5P_DEFAULT), H5Dclose};
        std::vector<std::int32_t> material(100, 7);
        ASSERT_GE(
            H5Dwrite(dataset.id, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, material.data()),
            0);
    });
    const std::string msg = input_error_of([&] { (void)read_state(file); });
    EXPECT_NE(msg.find("/particles/material: node 0 has material 7"), std::string::npos) << msg;
}

TEST_F(StateH5, UnwritablePathIsAnInputErrorAndLeavesNoTemporary) {
    const fs::path blocker = dir_ / "not_a_folder";
    std::ofstream(blocker) << "a regular file where the output folder should be\n";
    const fs::path file = blocker / "case.h5";
    const std::string msg =
        input_error_of([&] { write_state(file, full_header(), mixed_cloud(10, 31)); });
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_EQ(listing(dir_), std::vector<std::string>{"not_a_folder"});
}
