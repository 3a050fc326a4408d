// Triangulated surfaces from STL (binary and ASCII) and OBJ files, and mesh walls in the case
// file: read back exactly, and bad files refused with one line naming them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <variant>

#include "../surface_fixtures.hpp"
#include "common/case_builder.hpp"
#include "common/error_message.hpp"
#include "common/test_folder.hpp"
#include "core/error.hpp"
#include "io/case_toml.hpp"
#include "io/surface_mesh.hpp"

namespace fi = frana::io;
namespace fmo = frana::model;
namespace ft = frana::test;
using frana::real;
using frana::Vec3;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

namespace {

/// Volume and area of the unit cube from float32 (binary STL) or decimal coordinates that are
/// exact in both: sums of 12 O(1) terms, a few ulps.
constexpr real roundoff = 1e-14;

class SurfaceMesh : public ft::TestFolder {
protected:
    /// The InputError message of loading `file`, or ft::no_input_error.
    static std::string error_of(const std::filesystem::path& file) {
        return ft::input_error_of([&] { return fi::load_surface(file); });
    }
    void write(const std::string& name, const std::string& text) const {
        std::ofstream(dir_ / name, std::ios::binary) << text;
    }
    /// The message starts with the file's name and is one line.
    void expect_error_naming(const std::string& message, const std::string& name) const {
        ft::expect_one_line_at(message, (dir_ / name).string());
    }
};

void expect_unit_cube(const fmo::TriangleSurface& s) {
    EXPECT_EQ(s.size(), 12);
    EXPECT_EQ(s.vertices().size(), 8u); // welded from the files' 36 or 8 vertices
    EXPECT_TRUE(s.closed());
    EXPECT_EQ(s.reoriented_components(), 0);
    EXPECT_NEAR(s.enclosed_volume(), 1.0, roundoff);
    EXPECT_NEAR(s.area(), 6.0, roundoff);
    EXPECT_EQ(s.bounding_box().lo, Vec3::Zero());
    EXPECT_EQ(s.bounding_box().hi, Vec3::Ones());
}

} // namespace

TEST_F(SurfaceMesh, BinaryStlCubeReadsBackClosed) {
    ft::write_binary_stl(dir_ / "cube.stl", ft::cube_mesh());
    const fmo::SurfaceMesh raw = fi::read_surface_mesh(dir_ / "cube.stl");
    EXPECT_EQ(raw.triangles.size(), 12u);
    EXPECT_EQ(raw.vertices.size(), 36u); // STL stores every facet's corners
    expect_unit_cube(*fi::load_surface(dir_ / "cube.stl"));
}

TEST_F(SurfaceMesh, AsciiStlCubeReadsBackClosed) {
    ft::write_ascii_stl(dir_ / "cube.STL", ft::cube_mesh());
    expect_unit_cube(*fi::load_surface(dir_ / "cube.STL"));
}

TEST_F(SurfaceMesh, ObjCubeOfQuadsIsTriangulated) {
    const fmo::SurfaceMesh cube = ft::cube_mesh();
    // The six faces as quads, counter-clockwise seen from outside.
    ft::write_obj(
        dir_ / "cube.obj", cube.vertices,
        {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
    const fmo::SurfaceMesh raw = fi::read_surface_mesh(dir_ / "cube.obj");
    EXPECT_EQ(raw.vertices.size(), 8u);
    expect_unit_cube(*fi::load_surface(dir_ / "cube.obj"));
}

TEST_F(SurfaceMesh, BadFilesAreOneLineNamingTheFile) {
    std::string m = error_of(dir_ / "missing.stl");
    expect_error_naming(m, "missing.stl");
    EXPECT_THAT(m, HasSubstr("no such file"));

    write("obstacle.ply", "ply\n");
    m = error_of(dir_ / "obstacle.ply");
    expect_error_naming(m, "obstacle.ply");
    EXPECT_THAT(m, HasSubstr("unknown surface format"));

    write("empty.stl", "");
    m = error_of(dir_ / "empty.stl");
    expect_error_naming(m, "empty.stl");
    EXPECT_THAT(m, HasSubstr("is empty"));

    write("garbage.stl", "garbage\n");
    m = error_of(dir_ / "garbage.stl");
    expect_error_naming(m, "garbage.stl");
    EXPECT_THAT(m, HasSubstr("cannot read as STL"));

    write("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    m = error_of(dir_ / "nofaces.obj");
    expect_error_naming(m, "nofaces.obj");
    EXPECT_THAT(m, HasSubstr("no triangle"));

    write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n");
    m = error_of(dir_ / "flat.obj");
    expect_error_naming(m, "flat.obj");
    EXPECT_THAT(m, HasSubstr("zero area"));

    write("nan.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                     "vertex nan 1 0\nendloop\nendfacet\nendsolid s\n");
    m = error_of(dir_ / "nan.stl");
    expect_error_naming(m, "nan.stl");
    EXPECT_THAT(m, HasSubstr("vertex 3 has a non-finite coordinate"));

    write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
    m = error_of(dir_ / "nan.obj");
    expect_error_naming(m, "nan.obj");
    EXPECT_THAT(m, HasSubstr("line 3: vertex coordinate 1 \"nan\" is not a finite number"));

    write("twisted.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 4 3\n");
    m = error_of(dir_ / "twisted.obj");
    expect_error_naming(m, "twisted.obj");
    EXPECT_THAT(m, HasSubstr("not consistently oriented"));
}

TEST_F(SurfaceMesh, CaseFileMeshWallIsReadFromTheCaseFolder) {
    std::filesystem::create_directories(dir_ / "geometry");
    ft::write_binary_stl(dir_ / "geometry" / "column.stl", ft::cube_mesh(Vec3(0.2, 0, 0), 0.1));
    const std::string base = ft::CaseText{.info = "name = \"t\"\n"}.text();
    const auto case_file = dir_ / "case.toml";
    const fmo::CaseSpec spec = fi::parse_case(
        base + "[[wall]]\nmesh = \"geometry/column.stl\"\nvelocity = [0.1, 0, 0]\n", case_file);
    ASSERT_EQ(spec.walls.size(), 1u);
    ASSERT_TRUE(std::holds_alternative<fmo::MeshWall>(spec.walls[0].geometry));
    const auto& w = std::get<fmo::MeshWall>(spec.walls[0].geometry);
    EXPECT_EQ(w.file, dir_ / "geometry" / "column.stl");
    EXPECT_EQ(w.surface->size(), 12);
    // Each float32 coordinate is off by up to 2^-24 of itself: the side 0.3 - 0.2 by up to
    // 3e-8 (3e-7 relative), the sides 0.1 by 6e-9 each; 4.2e-7 of the volume in all.
    EXPECT_NEAR(w.surface->enclosed_volume(), 1e-3, 4.2e-10);
    EXPECT_EQ(spec.walls[0].velocity, Vec3(0.1, 0, 0));
    EXPECT_FALSE(spec.walls[0].slip);

    const auto error = [&](const std::string& wall) {
        return ft::input_error_of([&] { return fi::parse_case(base + wall, case_file); });
    };
    std::string m = error("[[wall]]\nmesh = \"geometry/absent.stl\"\n");
    EXPECT_THAT(m, StartsWith(case_file.string() + ": wall[1].mesh: " +
                              (dir_ / "geometry" / "absent.stl").string() + ": "));
    EXPECT_THAT(m, HasSubstr("no such file"));
    m = error("[[wall]]\nmesh = \"geometry/column.stl\"\nopen_top = true\n");
    EXPECT_THAT(m, StartsWith(case_file.string() + ": wall[1].open_top: "));
    EXPECT_THAT(m, HasSubstr("does not apply to a mesh wall"));
    m = error("[[wall]]\nmesh = \"geometry/column.stl\"\nextent = [[0, 0], [1, 1]]\n");
    EXPECT_THAT(m, StartsWith(case_file.string() + ": wall[1].extent: "));
    m = error("[[wall]]\nmesh = 3\n");
    EXPECT_THAT(m, StartsWith(case_file.string() + ": wall[1].mesh: "));
}
