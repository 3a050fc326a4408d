#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "common/error_message.hpp"
#include "common/test_folder.hpp"
#include "core/error.hpp"
#include "core/exit_codes.hpp"
#include "io/envelope_h5.hpp"

namespace fi = frana::io;
using frana::real;
using frana::Vec3;

namespace {

constexpr real not_a_number = std::numeric_limits<real>::quiet_NaN();

/// Three basal nodes, two materials (rock, water), a grid, NaNs where the contract allows them.
fi::EnvelopeData sample() {
    fi::EnvelopeData d;
    d.case_name = "vajont";
    d.frana_version = "0.1.0";
    d.crs_wkt = "PROJCRS[\"WGS 84 / UTM zone 33N\"]";
    d.origin = {600000.5, 5100000.25, 0};
    d.time = 41.5;
    d.spacing = 10;
    d.still_water_level = 722.5;
    d.arrival_threshold = 0.5;
    d.materials = {"rock", "water"};
    d.water = {0, 1};
    fi::EnvelopeGrid g;
    g.nx = 4;
    g.ny = 3;
    g.x0 = 0;
    g.y0 = 0;
    g.spacing = 10;
    g.ij = {{0, 0}, {3, 1}, {2, 2}};
    d.grid = g;
    d.position = {Vec3(0, 0, 700), Vec3(30, 10, 710.25), Vec3(20, 20, 1.0 / 3.0)};
    d.normal = {Vec3(0, 0, 1), Vec3(0.6, 0, 0.8), Vec3(0, -0.6, 0.8)};
    d.area = {25, 100, 50};
    d.surface = {0, 0, 1};
    d.initial_water_elevation = {722.5, not_a_number, not_a_number};
    d.max_flow_height = {0, 22.5, 3.125, 0, 0.1, not_a_number};
    d.flow_height = {0, 22, 2.5, 0, 1e-300, 0};
    d.max_surface_elevation = {760.75, not_a_number, 715};
    d.max_speed = {12.5, 0, 3};
    d.arrival_time = {not_a_number, 0.25, 4, not_a_number, 7.5, 9};
    d.wetted = {1, 0, 1};
    return d;
}

/// True when both vectors hold the same bytes (NaNs with their payload included).
template <typename T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

std::string error_of(const std::filesystem::path& file) {
    return frana::test::input_error_of([&] { return fi::read_envelope(file); });
}

} // namespace

class EnvelopeH5 : public frana::test::TestFolder {};

TEST_F(EnvelopeH5, RoundTripsBitwiseWithNaNs) {
    const fi::EnvelopeData d = sample();
    const auto file = dir_ / "envelope.h5";
    fi::write_envelope(file, d);
    const fi::EnvelopeData back = fi::read_envelope(file);

    EXPECT_EQ(back.case_name, d.case_name);
    EXPECT_EQ(back.frana_version, d.frana_version);
    EXPECT_EQ(back.crs_wkt, d.crs_wkt);
    EXPECT_EQ(back.origin, d.origin);
    EXPECT_EQ(back.time, d.time);
    EXPECT_EQ(back.spacing, d.spacing);
    EXPECT_EQ(back.still_water_level, d.still_water_level);
    EXPECT_EQ(back.arrival_threshold, d.arrival_threshold);
    EXPECT_EQ(back.materials, d.materials);
    EXPECT_EQ(back.water, d.water);
    ASSERT_TRUE(back.grid.has_value());
    EXPECT_EQ(*back.grid, *d.grid);
    ASSERT_EQ(back.nodes(), 3);
    ASSERT_EQ(back.material_count(), 2);
    for (std::size_t b = 0; b < 3; ++b) {
        EXPECT_EQ(std::memcmp(back.position[b].data(), d.position[b].data(), 3 * sizeof(real)), 0);
        EXPECT_EQ(std::memcmp(back.normal[b].data(), d.normal[b].data(), 3 * sizeof(real)), 0);
    }
    EXPECT_TRUE(same_bytes(back.area, d.area));
    EXPECT_EQ(back.surface, d.surface);
    EXPECT_TRUE(same_bytes(back.initial_water_elevation, d.initial_water_elevation));
    EXPECT_TRUE(same_bytes(back.max_flow_height, d.max_flow_height));
    EXPECT_TRUE(same_bytes(back.flow_height, d.flow_height));
    EXPECT_TRUE(same_bytes(back.max_surface_elevation, d.max_surface_elevation));
    EXPECT_TRUE(same_bytes(back.max_speed, d.max_speed));
    EXPECT_TRUE(same_bytes(back.arrival_time, d.arrival_time));
    EXPECT_EQ(back.wetted, d.wetted);
    EXPECT_TRUE(std::isnan(back.max_surface_elevation[1]));
    EXPECT_TRUE(std::isnan(back.arrival_time[0]));
}

TEST_F(EnvelopeH5, LabCaseWithoutGridOrWaterRoundTrips) {
    fi::EnvelopeData d = sample();
    d.grid.reset();
    d.crs_wkt.clear();
    d.still_water_level = not_a_number;
    const auto file = dir_ / "envelope.h5";
    fi::write_envelope(file, d);
    const fi::EnvelopeData back = fi::read_envelope(file);
    EXPECT_FALSE(back.grid.has_value());
    EXPECT_EQ(back.crs_wkt, "");
    EXPECT_TRUE(std::isnan(back.still_water_level));
    EXPECT_TRUE(same_bytes(back.max_flow_height, d.max_flow_height));
}

TEST_F(EnvelopeH5, NoNodesRoundTrips) {
    fi::EnvelopeData d;
    d.materials = {"water"};
    d.water = {1};
    const auto file = dir_ / "envelope.h5";
    fi::write_envelope(file, d);
    const fi::EnvelopeData back = fi::read_envelope(file);
    EXPECT_EQ(back.nodes(), 0);
    EXPECT_EQ(back.materials, d.materials);
}

TEST_F(EnvelopeH5, MismatchedSizesAreRefusedBeforeWriting) {
    fi::EnvelopeData d = sample();
    d.max_flow_height.pop_back();
    const auto file = dir_ / "envelope.h5";
    const std::string what = frana::test::input_error_of([&] { fi::write_envelope(file, d); });
    EXPECT_NE(what.find("max_flow_height has 5 values"), std::string::npos) << what;
    EXPECT_FALSE(std::filesystem::exists(file));

    d = sample();
    d.grid->ij[1] = {4, 0}; // outside the 4 x 3 grid
    EXPECT_THROW(fi::write_envelope(file, d), frana::InputError);
}

// A resumed run and an unbroken one are compared file to file: the same envelope written at
// two different wall-clock seconds gives the same bytes (no object timestamps in the file).
TEST_F(EnvelopeH5, SameEnvelopeGivesTheSameBytes) {
    const auto bytes = [](const std::filesystem::path& f) {
        std::ifstream in(f, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    fi::write_envelope(dir_ / "a.h5", sample());
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    fi::write_envelope(dir_ / "b.h5", sample());
    const std::string a = bytes(dir_ / "a.h5"), b = bytes(dir_ / "b.h5");
    ASSERT_GT(a.size(), 0u);
    EXPECT_TRUE(a == b) << "files differ (" << a.size() << " and " << b.size() << " bytes)";
}

TEST_F(EnvelopeH5, TruncatedFileIsAnInputError) {
    const auto file = dir_ / "envelope.h5";
    fi::write_envelope(file, sample());
    const auto size = std::filesystem::file_size(file);
    for (const auto keep : {size / 2, size - 1, std::uintmax_t{100}}) {
        const auto cut = dir_ / ("cut" + std::to_string(keep) + ".h5");
        std::filesystem::copy_file(file, cut);
        std::filesystem::resize_file(cut, keep);
        const std::string e = error_of(cut);
        EXPECT_EQ(e.rfind(cut.string() + ": ", 0), 0u) << e;
    }
}

TEST_F(EnvelopeH5, ForeignFilesAreInputErrors) {
    // An HDF5 file of another program.
    const auto foreign = dir_ / "foreign.h5";
    {
        const hid_t f = H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        ASSERT_GE(f, 0);
        const hsize_t n = 4;
        const hid_t space = H5Screate_simple(1, &n, nullptr);
        const hid_t set = H5Dcreate2(f, "temperature", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT);
        const double v[4] = {1, 2, 3, 4};
        H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
        H5Dclose(set);
        H5Sclose(space);
        H5Fclose(f);
    }
    EXPECT_EQ(error_of(foreign),
              foreign.string() +
                  ": not a frana envelope file (no attribute format = \"frana-envelope\" on /) "
                  "(expected an envelope file written by frana run (OUT/envelope.h5))");

    const auto text = dir_ / "envelope.txt";
    std::ofstream(text) << "time,front\n0,1\n";
    EXPECT_NE(error_of(text).find(": not an HDF5 file"), std::string::npos);

    const auto missing = dir_ / "none.h5";
    EXPECT_EQ(error_of(missing).rfind(missing.string() + ": no such file", 0), 0u);
}

TEST_F(EnvelopeH5, InconsistentArraysInTheFileAreInputErrors) {
    const auto file = dir_ / "envelope.h5";
    fi::write_envelope(file, sample());
    {
        // Replace /basal/max_speed by a dataset with one row too few.
        const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        ASSERT_GE(f, 0);
        ASSERT_GE(H5Ldelete(f, "/basal/max_speed", H5P_DEFAULT), 0);
        const hsize_t n = 2;
        const hid_t space = H5Screate_simple(1, &n, nullptr);
        const hid_t set = H5Dcreate2(f, "/basal/max_speed", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT);
        const double v[2] = {1, 2};
        H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
        H5Dclose(set);
        H5Sclose(space);
        H5Fclose(f);
    }
    EXPECT_EQ(error_of(file), file.string() +
                                  ": /basal/max_speed: has shape 2, inconsistent with 3 basal "
                                  "nodes in /basal/position (expected 3)");
}

TEST_F(EnvelopeH5, AnUnwritableFileIsAnOutputFailure) {
    const auto file = dir_ / "no_such_folder" / "envelope.h5";
    try {
        fi::write_envelope(file, sample());
        FAIL() << "no error";
    } catch (const frana::OutputFailure& e) {
        EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": cannot write the file (", 0), 0u)
            << e.what();
    }
}
