#include <gtest/gtest.h>

#include "common/error_message.hpp"
#include "common/test_folder.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/error.hpp"
#include "io/vtk_output.hpp"
#include "mesh/TetMesh.hpp"
#include "model/ParticleCloud.hpp"

namespace fs = std::filesystem;
using frana::index_t;
using frana::InputError;
using frana::invalid_index;
using frana::real;
using frana::Tet;
using frana::Vec3;
using frana::io::PvdSeries;
using frana::io::read_pvd;
using frana::io::read_vtu;
using frana::io::VtuContents;
using frana::io::write_vtu;
using frana::mesh::TetMesh;
using frana::mesh::TetStatus;
using frana::model::NodeFlag;
using frana::model::NodeInit;
using frana::model::ParticleCloud;

namespace {

class VtkOutput : public frana::test::TestFolder {
protected:
};

std::string read_text(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The XML part of a .vtu (before the appended binary block).
std::string xml_header(const fs::path& file) {
    const std::string text = read_text(file);
    return text.substr(0, text.find("<AppendedData"));
}

/// read_vtu(file) must throw an InputError whose one-line message starts with the file name.
void expect_read_error_naming(const fs::path& file) {
    frana::test::expect_one_line_at(frana::test::input_error_of([&] { return read_vtu(file); }),
                                    file.string());
}

constexpr NodeFlag wall = NodeFlag::wall;
constexpr NodeFlag basal = NodeFlag::basal;
constexpr NodeFlag free_surface = NodeFlag::free_surface;
constexpr NodeFlag isolated = NodeFlag::isolated;
constexpr NodeFlag active = NodeFlag::active;

/// The 8 corners of the cube [0,2]^3 (corner i at 2*(i&1, i>>1&1, i>>2&1)), its centre (8) and a
/// free particle (9). Bottom corners 0-3 are wall nodes, corner 4 a basal node, the others
/// particles of materials 0 and 2. Values that are not short binary fractions test exactness.
ParticleCloud cube_cloud() {
    ParticleCloud cloud;
    const std::array<index_t, 10> material{
        invalid_index, invalid_index, invalid_index, invalid_index, invalid_index, 0, 2, 2, 0, 2};
    for (index_t i = 0; i < 10; ++i) {
        NodeInit n;
        n.position = i < 8    ? Vec3(2.0 * (i & 1), 2.0 * (i >> 1 & 1), 2.0 * (i >> 2 & 1))
                     : i == 8 ? Vec3(1, 1, 1)
                              : Vec3(5.1, -1.0 / 3.0, 1e-300);
        n.velocity = Vec3(0.1 * i, -1.0 / (i + 3), 1e6 + i);
        n.pressure = i * 1001.0 / 7.0;
        n.material = material[static_cast<std::size_t>(i)];
        n.volume = 0.01 * (i + 1);
        n.normal = i < 5 ? Vec3(0, 0.6, -0.8) : Vec3::Zero();
        cloud.add(n);
    }
    // Mesh-state flags are the mesher's; set them afterwards as it would.
    auto flags = cloud.flags();
    for (index_t i = 0; i < 4; ++i) flags[i] = wall | active;
    flags[4] = basal | active;
    flags[5] = free_surface | active;
    flags[6] = active;
    flags[7] = free_surface | active;
    flags[8] = active;
    flags[9] = isolated;
    return cloud;
}

/// Hand-made tets of the cube (all positively oriented). Tet 2 is dropped; tet 6 has only fixed
/// nodes (kept here only to exercise the "no moving node" rule of the cell material).
TetMesh cube_mesh() {
    TetMesh mesh;
    mesh.tets = {{0, 1, 2, 8}, {1, 3, 2, 8}, {0, 2, 4, 8}, {4, 6, 5, 8},
                 {5, 6, 7, 8}, {3, 7, 6, 8}, {0, 1, 2, 4}};
    mesh.status = {TetStatus::kept, TetStatus::kept, TetStatus::too_large, TetStatus::kept,
                   TetStatus::kept, TetStatus::kept, TetStatus::kept};
    mesh.kept = {0, 1, 3, 4, 5, 6};
    return mesh;
}

} // namespace

TEST_F(VtkOutput, RoundTripKeepsEveryNodeValueExactly) {
    const ParticleCloud cloud = cube_cloud();
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cloud, cube_mesh(), 0.5);
    const VtuContents back = read_vtu(file);

    ASSERT_EQ(back.points.size(), 10U);
    ASSERT_EQ(back.velocity.size(), 10U);
    ASSERT_EQ(back.pressure.size(), 10U);
    ASSERT_EQ(back.material.size(), 10U);
    ASSERT_EQ(back.flags.size(), 10U);
    ASSERT_EQ(back.volume.size(), 10U);
    ASSERT_EQ(back.normal.size(), 10U);
    for (index_t i = 0; i < cloud.size(); ++i) {
        const auto k = static_cast<std::size_t>(i);
        EXPECT_EQ(back.points[k], cloud.position()[i]) << "node " << i;
        EXPECT_EQ(back.velocity[k], cloud.velocity()[i]) << "node " << i;
        EXPECT_EQ(back.pressure[k], cloud.pressure()[i]) << "node " << i;
        EXPECT_EQ(back.material[k], cloud.material()[i]) << "node " << i;
        EXPECT_EQ(back.flags[k], cloud.flags()[i]) << "node " << i;
        EXPECT_EQ(back.volume[k], cloud.volume()[i]) << "node " << i;
        EXPECT_EQ(back.normal[k], cloud.normal()[i]) << "node " << i;
    }
    EXPECT_EQ(back.material[0], -1); // wall node
    EXPECT_EQ(back.flags[4], basal | active);
}

TEST_F(VtkOutput, CellsAreTheKeptTetsInKeptOrder) {
    const TetMesh mesh = cube_mesh();
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cube_cloud(), mesh, 0);
    const VtuContents back = read_vtu(file);
    ASSERT_EQ(back.cells.size(), mesh.kept.size());
    for (index_t k = 0; k < mesh.kept_count(); ++k)
        EXPECT_EQ(back.cells[static_cast<std::size_t>(k)], mesh.kept_tet(k)) << "cell " << k;
    EXPECT_EQ(std::count(back.cells.begin(), back.cells.end(), Tet{0, 2, 4, 8}), 0);
}

TEST_F(VtkOutput, CellDataHoldsTetVolumeAndMajorityMovingMaterial) {
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cube_cloud(), cube_mesh(), 0);
    const VtuContents back = read_vtu(file);
    // Five tets of a face and the centre of the cube of side 2: |det| = 4; the corner tet: 8.
    const std::vector<real> volume{4.0 / 6, 4.0 / 6, 4.0 / 6, 4.0 / 6, 4.0 / 6, 8.0 / 6};
    EXPECT_EQ(back.cell_volume, volume);
    // {wall x3, 0} -> 0; {wall x2, 0 (node 8)} -> 0; {basal, 2, 0, 0} -> 0;
    // {0, 2, 2, 0} tie -> smallest 0; {wall, 2, 2, 0} -> 2; fixed only -> -1.
    const std::vector<index_t> material{0, 0, 0, 0, 2, -1};
    EXPECT_EQ(back.cell_material, material);
}

TEST_F(VtkOutput, FlagArraysAreZeroOneViewsOfTheFlags) {
    const ParticleCloud cloud = cube_cloud();
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cloud, cube_mesh(), 0);
    const VtuContents back = read_vtu(file);
    const std::array<std::pair<const char*, NodeFlag>, 5> named{{{"free_surface", free_surface},
                                                                 {"wall", wall},
                                                                 {"basal", basal},
                                                                 {"isolated", isolated},
                                                                 {"active", active}}};
    for (const auto& [name, bit] : named) {
        ASSERT_EQ(back.point_arrays.count(name), 1U) << name;
        const std::vector<real>& values = back.point_arrays.at(name);
        ASSERT_EQ(values.size(), 10U) << name;
        for (index_t i = 0; i < cloud.size(); ++i)
            EXPECT_EQ(values[static_cast<std::size_t>(i)], cloud.has(i, bit) ? 1.0 : 0.0)
                << name << " node " << i;
    }
    const auto ones = [&](const char* name) {
        const auto& v = back.point_arrays.at(name);
        return std::count(v.begin(), v.end(), 1.0);
    };
    EXPECT_EQ(ones("wall"), 4);
    EXPECT_EQ(ones("basal"), 1);
    EXPECT_EQ(ones("free_surface"), 2);
    EXPECT_EQ(ones("isolated"), 1);
    EXPECT_EQ(ones("active"), 9);
}

TEST_F(VtkOutput, TimeIsStoredAsFieldData) {
    const fs::path file = dir_ / "step.vtu";
    const double time = 12.375 + 1e-9;
    write_vtu(file, cube_cloud(), cube_mesh(), time);
    EXPECT_EQ(read_vtu(file).time, time);
}

TEST_F(VtkOutput, FileIsZlibCompressedAppendedBinary) {
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cube_cloud(), cube_mesh(), 0);
    const std::string header = xml_header(file);
    EXPECT_NE(header.find("type=\"UnstructuredGrid\""), std::string::npos) << header;
    EXPECT_NE(header.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos) << header;
    EXPECT_NE(header.find("format=\"appended\""), std::string::npos) << header;
    EXPECT_EQ(header.find("format=\"ascii\""), std::string::npos) << header;
    EXPECT_NE(read_text(file).find("<AppendedData encoding=\"raw\">"), std::string::npos);
}

TEST_F(VtkOutput, ArraysHaveTheDocumentedTypes) {
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cube_cloud(), cube_mesh(), 0);
    const std::string header = xml_header(file);
    for (const char* expected :
         {"type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"",
          "type=\"Float64\" Name=\"pressure\"", "type=\"Int32\" Name=\"material\"",
          "type=\"UInt8\" Name=\"flags\"", "type=\"UInt8\" Name=\"free_surface\"",
          "type=\"UInt8\" Name=\"wall\"", "type=\"UInt8\" Name=\"basal\"",
          "type=\"UInt8\" Name=\"isolated\"", "type=\"UInt8\" Name=\"active\"",
          "type=\"Float64\" Name=\"volume\"",
          "type=\"Float64\" Name=\"normal\" NumberOfComponents=\"3\"",
          "type=\"Float64\" Name=\"time\""})
        EXPECT_NE(header.find(expected), std::string::npos) << expected << "\n" << header;
}

TEST_F(VtkOutput, CompressionShrinksRepetitiveData) {
    ParticleCloud cloud;
    const index_t n = 20000;
    for (index_t i = 0; i < n; ++i) cloud.add(NodeInit{});
    const fs::path file = dir_ / "zeros.vtu";
    write_vtu(file, cloud, TetMesh{}, 0);
    // Uncompressed, the Float64 arrays alone take 11 values x 8 bytes per node.
    EXPECT_LT(fs::file_size(file), static_cast<std::uintmax_t>(n) * 8);
    EXPECT_EQ(read_vtu(file).points.size(), static_cast<std::size_t>(n));
}

TEST_F(VtkOutput, MeshWithoutKeptTetsWritesTheNodesOnly) {
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cube_cloud(), TetMesh{}, 1);
    const VtuContents back = read_vtu(file);
    EXPECT_EQ(back.points.size(), 10U);
    EXPECT_TRUE(back.cells.empty());
    EXPECT_TRUE(back.cell_volume.empty());
}

TEST_F(VtkOutput, WritingLeavesOnlyTheFinalFileAndReplacesAnOldOne) {
    const fs::path file = dir_ / "vtk" / "step_00003.vtu";
    write_vtu(file, cube_cloud(), cube_mesh(), 1);
    write_vtu(file, cube_cloud(), cube_mesh(), 2);
    EXPECT_EQ(read_vtu(file).time, 2.0);
    std::vector<fs::path> files(fs::directory_iterator(dir_ / "vtk"), fs::directory_iterator{});
    ASSERT_EQ(files.size(), 1U);
    EXPECT_EQ(files[0].filename(), "step_00003.vtu");
}

TEST_F(VtkOutput, TetOutsideTheCloudIsRejectedBeforeAnyFileIsWritten) {
    TetMesh mesh = cube_mesh();
    mesh.tets[4] = {5, 6, 7, 10};
    const fs::path file = dir_ / "step.vtu";
    EXPECT_THROW(write_vtu(file, cube_cloud(), mesh, 0), std::invalid_argument);
    EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(VtkOutput, UnwritablePathThrowsInputErrorNamingTheFile) {
    const fs::path blocker = dir_ / "plain_file";
    std::ofstream(blocker) << "x";
    const fs::path file = blocker / "step.vtu";
    const std::string what =
        frana::test::input_error_of([&] { write_vtu(file, cube_cloud(), cube_mesh(), 0); });
    EXPECT_EQ(what.rfind(file.string() + ": cannot write (", 0), 0U) << what;
}

TEST_F(VtkOutput, ReadingAMissingFileThrowsInputErrorNamingIt) {
    const fs::path file = dir_ / "absent.vtu";
    const std::string what = frana::test::input_error_of([&] { return read_vtu(file); });
    EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0U) << what;
}

TEST_F(VtkOutput, ReadingGarbageThrowsInputError) {
    const fs::path file = dir_ / "garbage.vtu";
    std::ofstream(file) << "this is not a VTK file\n";
    expect_read_error_naming(file);
}

TEST_F(VtkOutput, ReadingATruncatedFileThrowsInputError) {
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cube_cloud(), cube_mesh(), 0);
    fs::resize_file(file, fs::file_size(file) / 2);
    expect_read_error_naming(file);
}

TEST_F(VtkOutput, ReadingAFileWithMissingBinaryDataThrowsInputError) {
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cube_cloud(), cube_mesh(), 0);
    std::string text = read_text(file);
    const auto data = text.find("<AppendedData encoding=\"raw\">");
    ASSERT_NE(data, std::string::npos);
    text.erase(data + 40, 200); // the XML stays well formed, the compressed blocks do not
    std::ofstream(file, std::ios::binary) << text;
    expect_read_error_naming(file);
}

TEST_F(VtkOutput, ReadingAFileWithoutAPressureArrayThrowsInputErrorNamingIt) {
    const fs::path file = dir_ / "step.vtu";
    write_vtu(file, cube_cloud(), cube_mesh(), 0);
    std::string text = read_text(file);
    const auto at = text.find("Name=\"pressure\"");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 15, "Name=\"pressurX\""); // same length: the binary offsets stay valid
    std::ofstream(file, std::ios::binary) << text;
    const std::string what = frana::test::input_error_of([&] { return read_vtu(file); });
    EXPECT_NE(what.find("'pressure'"), std::string::npos) << what;
}

TEST_F(VtkOutput, PvdListsStepsInOrderAndASecondStepKeepsTheFirst) {
    const fs::path pvd = dir_ / "results.pvd";
    PvdSeries series(pvd);
    EXPECT_EQ(series.size(), 0U);
    EXPECT_FALSE(fs::exists(pvd));

    write_vtu(dir_ / "vtk" / "step_00000.vtu", cube_cloud(), cube_mesh(), 0);
    series.add(0, dir_ / "vtk" / "step_00000.vtu");
    ASSERT_EQ(read_pvd(pvd).size(), 1U);

    write_vtu(dir_ / "vtk" / "step_00001.vtu", cube_cloud(), cube_mesh(), 0.1 + 0.2);
    series.add(0.1 + 0.2, dir_ / "vtk" / "step_00001.vtu");
    EXPECT_EQ(series.size(), 2U);

    const auto entries = read_pvd(pvd);
    ASSERT_EQ(entries.size(), 2U);
    EXPECT_EQ(entries[0].time, 0.0);
    EXPECT_EQ(entries[0].file, fs::path("vtk/step_00000.vtu"));
    EXPECT_EQ(entries[1].time, 0.1 + 0.2); // written with round-trip precision
    EXPECT_EQ(entries[1].file, fs::path("vtk/step_00001.vtu"));

    const std::string text = read_text(pvd);
    EXPECT_NE(text.find("type=\"Collection\""), std::string::npos) << text;
    const auto first =
        text.find("timestep=\"0\" group=\"\" part=\"0\" file=\"vtk/step_00000.vtu\"");
    const auto second = text.find("file=\"vtk/step_00001.vtu\"");
    ASSERT_NE(first, std::string::npos) << text;
    ASSERT_NE(second, std::string::npos) << text;
    EXPECT_LT(first, second);
    // The listed files are where the .pvd says, relative to its folder.
    EXPECT_EQ(read_vtu(dir_ / entries[1].file).time, 0.1 + 0.2);
}

TEST_F(VtkOutput, PvdStepAtAnEarlierTimeReplacesTheLaterOnes) {
    const fs::path pvd = dir_ / "results.pvd";
    PvdSeries series(pvd);
    series.add(0, dir_ / "a.vtu");
    series.add(1, dir_ / "b.vtu");
    series.add(2, dir_ / "c.vtu");
    series.add(1, dir_ / "b2.vtu"); // a resumed run recomputing from t = 1
    const auto entries = read_pvd(pvd);
    ASSERT_EQ(entries.size(), 2U);
    EXPECT_EQ(entries[0].file, fs::path("a.vtu"));
    EXPECT_EQ(entries[1].file, fs::path("b2.vtu"));
    EXPECT_EQ(entries[1].time, 1.0);
    EXPECT_EQ(series.entries().size(), 2U);
}

TEST_F(VtkOutput, PvdResumedFromItsFileKeepsTheOldSteps) {
    const fs::path pvd = dir_ / "results.pvd";
    {
        PvdSeries first_run(pvd);
        first_run.add(0, dir_ / "s0.vtu");
        first_run.add(0.5, dir_ / "s1.vtu");
    }
    PvdSeries resumed(pvd, read_pvd(pvd));
    resumed.add(1, dir_ / "s2.vtu");
    const auto entries = read_pvd(pvd);
    ASSERT_EQ(entries.size(), 3U);
    EXPECT_EQ(entries[1].time, 0.5);
    EXPECT_EQ(entries[2].file, fs::path("s2.vtu"));
}

TEST_F(VtkOutput, PvdFileNamesAreXmlEscaped) {
    const fs::path pvd = dir_ / "results.pvd";
    PvdSeries series(pvd);
    series.add(0, dir_ / "a&b \"c\".vtu");
    EXPECT_NE(read_text(pvd).find("file=\"a&amp;b &quot;c&quot;.vtu\""), std::string::npos);
    EXPECT_EQ(read_pvd(pvd).at(0).file, fs::path("a&b \"c\".vtu"));
}

TEST_F(VtkOutput, PvdIntoAnUnwritablePathThrowsAndKeepsTheSeries) {
    const fs::path blocker = dir_ / "plain_file";
    std::ofstream(blocker) << "x";
    PvdSeries series(blocker / "results.pvd");
    EXPECT_THROW(series.add(0, dir_ / "a.vtu"), InputError);
    EXPECT_EQ(series.size(), 0U);
}

TEST_F(VtkOutput, ReadingAMissingPvdThrowsInputError) {
    EXPECT_THROW((void)read_pvd(dir_ / "absent.pvd"), InputError);
}
