// The [gis] section and [[basal]] surface = "gis" of a case file.
#include <filesystem>
#include <string>
#include <variant>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/case_builder.hpp"
#include "common/error_message.hpp"
#include "core/error.hpp"
#include "io/case_toml.hpp"

namespace fi = frana::io;
namespace fm = frana::model;
namespace ft = frana::test;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

const std::filesystem::path case_file = "cases/valley/case.toml";

/// [case] and the materials, no [numerics] (the spacing is gis.spacing) and no blocks.
const std::string head = ft::CaseText{.info = "name = \"valley\"\n",
                                      .numerics = "",
                                      .materials = ft::CaseText::rock + ft::CaseText::water,
                                      .blocks = ""}
                             .text();

const std::string gis = R"toml(
[gis]
dem = "data/dem.tif"
crs = "EPSG:32633"
aoi = [600000, 5100000, 604000, 5103000]
spacing = 10
[[gis.release]]
name = "slide"
material = "rock"
rupture = "data/rupture.tif"
[[gis.release]]
material = "rock"
polygon = "/abs/outline.gpkg"
depth = 12.5
[[gis.release]]
material = "rock"
polygon = "data/outline2.geojson"
depth = "data/depth.tif"
[[gis.reservoir]]
material = "water"
level = 722.5
seed_lonlat = [12.33, 46.27]
[[gis.wall]]
file = "data/dam.geojson"
crest = 725
thickness = 20
[gis.observations]
trimline = "obs/trimline.geojson"
deposit = "obs/deposit.shp"
runout_length = 2000
max_runup_elevation = 935
source = "survey 1963"
[[basal]]
surface = "gis"
slip = [{material = "rock", h_slip = 0.5, friction_angle = 25}]
)toml";

std::string error_of(const std::string& text) {
    return ft::input_error_of([&] { return fi::parse_case(text, case_file); });
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
}

} // namespace

TEST(CaseTomlGis, EveryKeyIsReadAndPathsAreRelativeToTheCase) {
    const fm::CaseSpec spec = fi::parse_case(head + gis, case_file);
    ASSERT_TRUE(spec.gis);
    const fm::GisSpec& g = *spec.gis;
    EXPECT_EQ(g.dem, std::filesystem::path("cases/valley/data/dem.tif"));
    EXPECT_EQ(g.crs, "EPSG:32633");
    ASSERT_TRUE(g.aoi_box);
    EXPECT_EQ((*g.aoi_box)[2], 604000);
    EXPECT_EQ(g.spacing, 10);
    EXPECT_EQ(spec.numerics.spacing, 10); // [numerics] left out: the gis spacing
    ASSERT_EQ(g.releases.size(), 3U);
    EXPECT_EQ(g.releases[0].name, "slide");
    EXPECT_EQ(g.releases[0].kind, fm::GisRelease::Kind::rupture);
    EXPECT_EQ(g.releases[1].name, "release[2]");
    EXPECT_EQ(g.releases[1].polygon, std::filesystem::path("/abs/outline.gpkg"));
    EXPECT_EQ(g.releases[1].depth, 12.5);
    EXPECT_EQ(g.releases[2].depth_raster, std::filesystem::path("cases/valley/data/depth.tif"));
    ASSERT_EQ(g.reservoirs.size(), 1U);
    EXPECT_EQ(g.reservoirs[0].material, 1);
    EXPECT_EQ(g.reservoirs[0].level, 722.5);
    ASSERT_TRUE(g.reservoirs[0].seed_lonlat);
    EXPECT_FALSE(g.reservoirs[0].seed);
    ASSERT_EQ(g.walls.size(), 1U);
    EXPECT_EQ(g.walls[0].crest, 725);
    EXPECT_EQ(g.walls[0].thickness, 20);
    EXPECT_EQ(g.observations.deposit, std::filesystem::path("cases/valley/obs/deposit.shp"));
    ASSERT_EQ(g.observations.figures.size(), 2U);
    EXPECT_EQ(g.observations.figures[1].first, "max_runup_elevation");
    EXPECT_EQ(g.observations.source, "survey 1963");
    ASSERT_EQ(spec.basal.size(), 1U);
    EXPECT_TRUE(std::holds_alternative<fm::GisSurface>(spec.basal[0].geometry));
    EXPECT_EQ(spec.basal[0].slip[0].h_slip, 0.5);
    EXPECT_TRUE(spec.blocks.empty());
}

TEST(CaseTomlGis, MistakesNameTheirKey) {
    const std::string text = head + gis;
    const std::string file = case_file.string() + ": ";
    EXPECT_THAT(error_of(replaced(text, "spacing = 10", "spacing = 10\nspcing = 3")),
                StartsWith(file + "gis.spcing: unknown key"));
    EXPECT_THAT(error_of(replaced(text, "rupture = \"data/rupture.tif\"",
                                  "rupture = \"r.tif\"\nthickness = \"t.tif\"")),
                StartsWith(file + "gis.release[1]: more than one body geometry"));
    EXPECT_THAT(error_of(replaced(text, "rupture = \"data/rupture.tif\"",
                                  "rupture = \"r.tif\"\ndepth = 3")),
                StartsWith(file + "gis.release[1].depth: does not apply"));
    EXPECT_THAT(error_of(replaced(text, "depth = 12.5", "depth = -1")),
                StartsWith(file + "gis.release[2].depth: -1 is out of range"));
    EXPECT_THAT(error_of(replaced(text, "seed_lonlat = [12.33, 46.27]", "")),
                StartsWith(file + "gis.reservoir[1]: no seed"));
    EXPECT_THAT(
        error_of(replaced(text, "seed_lonlat = [12.33, 46.27]", "seed_lonlat = [46.27, 123.3]")),
        StartsWith(file + "gis.reservoir[1].seed_lonlat: [46.27, 123.3] is not a longitude"));
    EXPECT_THAT(
        error_of(replaced(text, "material = \"water\"\nlevel", "material = \"mud\"\nlevel")),
        StartsWith(file + "gis.reservoir[1].material: unknown material \"mud\""));
    EXPECT_THAT(error_of(replaced(text, "crs = \"EPSG:32633\"", "crs = \"auto\"")),
                StartsWith(file + "gis.aoi: a box needs an explicit working CRS"));
    EXPECT_THAT(error_of(replaced(text, "aoi = [600000, 5100000, 604000, 5103000]",
                                  "aoi = [600000, 5100000, 600000, 5103000]")),
                StartsWith(file + "gis.aoi: the minimum is not below the maximum"));
    EXPECT_THAT(error_of(replaced(text, "h_slip = 0.5", "h_slip = -0.5")),
                StartsWith(file + "basal[1].slip[1].h_slip: -0.5 is out of range"));
    EXPECT_THAT(error_of(head + "[numerics]\nspacing = 5\n" + gis),
                StartsWith(file + "numerics.spacing: 5 differs from gis.spacing = 10"));
    EXPECT_EQ(error_of(head + "[numerics]\nspacing = 10\n" + gis), ft::no_input_error);
    EXPECT_THAT(error_of(head + gis + "[[wall]]\nbox = [[0, 0, 0], [1, 1, 1]]\n"),
                StartsWith(file + "wall: [[wall]] cannot be combined with [gis]"));
}
