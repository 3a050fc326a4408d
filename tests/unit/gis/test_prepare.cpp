// The GIS pipeline on synthetic terrains with known volumes (issue "GIS preprocessor").
#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/error_message.hpp"
#include "common/test_folder.hpp"
#include "common/tolerances.hpp"
#include "core/error.hpp"
#include "gis/prepare.hpp"
#include "model/flags.hpp"
#include "unit/gis/gis_fixtures.hpp"

namespace fg = frana::gis;
namespace ft = frana::test::gis;
using frana::real;
using ::testing::HasSubstr;

namespace {

// An inclined plane in UTM 33N, 600 m x 500 m at 2 m pixels, rising eastwards at 30%.
constexpr double X0 = 600000, Y0 = 5100000;
constexpr double slope = 0.3;
constexpr double h = 5;
// A paraboloid release: depth D (1 - r^2 / R^2) below the plane, volume pi R^2 D / 2.
constexpr double CX = X0 + 300, CY = Y0 + 250, R = 100, D = 20;

double plane(double x, double /*y*/) {
    return 1000 + slope * (x - X0);
}
double paraboloid_depth(double x, double y) {
    const double r2 = (x - CX) * (x - CX) + (y - CY) * (y - CY);
    return std::max(0.0, D * (1 - r2 / (R * R)));
}
ft::RasterGrid utm_grid(double pixel = 2) {
    return {"EPSG:32633",
            X0,
            Y0 + 500,
            pixel,
            pixel,
            static_cast<int>(600 / pixel),
            static_cast<int>(500 / pixel),
            ""};
}
const std::string aoi =
    fmt::format("aoi = [{}, {}, {}, {}]\n", X0 + 10, Y0 + 10, X0 + 590, Y0 + 490);

std::string gis_head(const std::string& dem = "dem.tif") {
    return "[gis]\ndem = \"" + dem + "\"\ncrs = \"EPSG:32633\"\nspacing = 5\n" + aoi;
}

std::string error_of(const frana::model::CaseSpec& spec) {
    return frana::test::input_error_of([&] { return fg::prepare_case(spec); });
}

class GisPrepare : public frana::test::TestFolder {
protected:
    frana::model::CaseSpec with(const std::string& gis) { return ft::write_case(dir_, gis); }
    void write_plane_dem() { ft::write_raster(dir_ / "dem.tif", utm_grid(), plane); }
    void write_rupture() {
        ft::write_raster(dir_ / "rupture.tif", utm_grid(),
                         [](double x, double y) { return plane(x, y) - paraboloid_depth(x, y); });
    }
};

real moving_count(const fg::PreparedCase& p, frana::index_t material) {
    real n = 0;
    for (frana::index_t i = 0; i < p.cloud.size(); ++i)
        if (!p.cloud.is_fixed(i) && p.cloud.material()[i] == material) ++n;
    return n;
}

} // namespace

TEST_F(GisPrepare, ParaboloidRuptureOnInclinedPlaneHasItsVolume) {
    write_plane_dem();
    write_rupture();
    const auto spec =
        with(gis_head() + "[[gis.release]]\nmaterial = \"rock\"\nrupture = \"rupture.tif\"\n");
    const fg::PreparedCase p = fg::prepare_case(spec);
    const double analytic = M_PI * R * R * D / 2;
    ASSERT_EQ(p.data.bodies.size(), 1U);
    const auto& body = p.data.bodies[0];
    EXPECT_NEAR(body.volume_particles / analytic, 1.0, frana::test::gis_volume)
        << "particles " << body.volume_particles << " m3, analytic " << analytic << " m3";
    EXPECT_NEAR(body.volume_raster / analytic, 1.0, frana::test::gis_volume);
    EXPECT_DOUBLE_EQ(moving_count(p, 0) * h * h * h, body.volume_particles);
    std::printf("paraboloid release: analytic %.6g m3, raster %.6g m3 (%+.3f%%), particles %.6g "
                "m3 (%+.3f%%)\n",
                analytic, body.volume_raster, 100 * (body.volume_raster / analytic - 1),
                body.volume_particles, 100 * (body.volume_particles / analytic - 1));

    // The grid, the origin and the basal nodes: one per grid node, on the rupture surface.
    EXPECT_EQ(p.grid.nx, 117);
    EXPECT_EQ(p.grid.ny, 97);
    EXPECT_EQ(p.origin[0], X0 + 10);
    EXPECT_EQ(p.origin[1], Y0 + 10);
    EXPECT_EQ(p.basal_nodes, 117 * 97);
    const auto& s = p.data.sliding_surface;
    const double cx = CX - p.origin[0], cy = CY - p.origin[1];
    // The centre falls between pixel centres 1 m away on each axis: bilinear interpolation of
    // the paraboloid is off by (1 m)^2 z''/2 = 0.002 m per axis there.
    EXPECT_NEAR(s.z(cx, cy), plane(CX, CY) - D, 0.0041);
    const frana::Vec3 n_plane = frana::Vec3(-slope, 0, 1).normalized();
    EXPECT_LT((s.node_normal(5, 5) - n_plane).norm(), 1e-9);
    // Their tributary areas (the solver's slip acts over them): a third of each grid triangle
    // around a node, so h^2 sqrt(1 + slope^2) on the plane, and in all the area of the
    // triangulated surface, a little more than the plane's over the release's bowl.
    const frana::index_t node55 = 5 + 5 * 117; // the basal nodes come first, row by row
    ASSERT_TRUE(p.cloud.has(node55, frana::model::NodeFlag::basal));
    EXPECT_NEAR(p.cloud.area()[node55], h * h * std::sqrt(1 + slope * slope), 1e-9);
    double basal_area = 0;
    for (frana::index_t i = 0; i < p.cloud.size(); ++i)
        if (p.cloud.has(i, frana::model::NodeFlag::basal)) {
            EXPECT_GT(p.cloud.area()[i], 0);
            basal_area += p.cloud.area()[i];
        }
    const double plane_area = 116 * 96 * h * h * std::sqrt(1 + slope * slope);
    EXPECT_GT(basal_area, plane_area);
    EXPECT_LT(basal_area, 1.01 * plane_area);
    // Every particle lies between the sliding surface and the pre-event surface.
    const auto& t = p.data.terrain;
    for (frana::index_t i = 0; i < p.cloud.size(); ++i) {
        if (p.cloud.is_fixed(i)) continue;
        const frana::Vec3& x = p.cloud.position()[i];
        EXPECT_LE(x.z(), t.z(x.x(), x.y()) + 1e-9);
        EXPECT_GT(x.z(), s.z(x.x(), x.y()) + 0.25 * h);
    }
    EXPECT_NEAR(p.z_min, plane(X0 + 10, 0), 1e-6);
    EXPECT_NEAR(p.z_max, plane(X0 + 590, 0), 1e-6);
    EXPECT_NEAR(p.area, 117 * 97 * h * h, 1e-6);
}

TEST_F(GisPrepare, DemInLonLatAndInUtmGiveTheSameNodes) {
    // A hill on the plane, defined in UTM; sampled once on a UTM raster and once on a lon/lat
    // raster of about the same pixel size, with the release outline in each CRS.
    const auto terrain = [](double x, double y) {
        const double r2 = (x - CX) * (x - CX) + (y - CY) * (y - CY);
        return plane(x, y) + 30 * std::exp(-r2 / (150.0 * 150.0));
    };
    ft::write_raster(dir_ / "dem_utm.tif", utm_grid(), terrain);
    const auto sw = ft::transform_point("EPSG:32633", "EPSG:4326", X0 - 50, Y0 - 50);
    const auto ne = ft::transform_point("EPSG:32633", "EPSG:4326", X0 + 650, Y0 + 550);
    const double dlat = 2 / 111000.0, dlon = dlat / std::cos(sw[1] * M_PI / 180);
    ft::RasterGrid ll{"EPSG:4326",
                      sw[0],
                      ne[1],
                      dlon,
                      dlat,
                      static_cast<int>((ne[0] - sw[0]) / dlon) + 1,
                      static_cast<int>((ne[1] - sw[1]) / dlat) + 1,
                      ""};
    const ft::PointTransform to_utm("EPSG:4326", "EPSG:32633");
    ft::write_raster(dir_ / "dem_ll.tif", ll, [&](double lon, double lat) {
        const auto p = to_utm(lon, lat);
        return terrain(p[0], p[1]);
    });
    // A radius that no node lies on (node distances from the centre are 5 sqrt(n) m).
    const ft::Ring outline = ft::circle(CX, CY, 81.3);
    ft::Ring outline_ll;
    const ft::PointTransform to_lonlat("EPSG:32633", "EPSG:4326");
    for (const auto& q : outline) outline_ll.push_back(to_lonlat(q[0], q[1]));
    ft::write_geojson(dir_ / "release_utm.geojson", "32633", outline, true);
    ft::write_geojson(dir_ / "release_ll.geojson", "4326", outline_ll, true);

    const auto prepare = [&](const std::string& suffix) {
        return fg::prepare_case(with(gis_head("dem_" + suffix + ".tif") +
                                     "[[gis.release]]\nmaterial = \"rock\"\npolygon = \"release_" +
                                     suffix + ".geojson\"\ndepth = 12\n"));
    };
    const fg::PreparedCase utm = prepare("utm");
    const fg::PreparedCase lonlat = prepare("ll");
    ASSERT_EQ(utm.cloud.size(), lonlat.cloud.size());
    ASSERT_GT(moving_count(utm, 0), 0);
    double worst = 0;
    for (frana::index_t i = 0; i < utm.cloud.size(); ++i) {
        ASSERT_EQ(utm.cloud.flags()[i], lonlat.cloud.flags()[i]);
        worst = std::max(worst, (utm.cloud.position()[i] - lonlat.cloud.position()[i]).norm());
    }
    EXPECT_LT(worst, frana::test::gis_crs_agreement * h);
    RecordProperty("max_node_distance_m", std::to_string(worst));
    std::printf("EPSG:4326 vs UTM: largest node distance %.3g m (h = %g m)\n", worst, h);
}

TEST_F(GisPrepare, ThicknessRasterAndEquivalentRuptureGiveTheSameNodes) {
    write_plane_dem();
    write_rupture();
    ft::write_raster(dir_ / "thickness.tif", utm_grid(), paraboloid_depth);
    const auto a = fg::prepare_case(
        with(gis_head() + "[[gis.release]]\nmaterial = \"rock\"\nrupture = \"rupture.tif\"\n"));
    const auto b = fg::prepare_case(
        with(gis_head() + "[[gis.release]]\nmaterial = \"rock\"\nthickness = \"thickness.tif\"\n"));
    ASSERT_EQ(a.cloud.size(), b.cloud.size());
    for (frana::index_t i = 0; i < a.cloud.size(); ++i)
        ASSERT_LT((a.cloud.position()[i] - b.cloud.position()[i]).norm(),
                  frana::test::gis_same_nodes)
            << "node " << i;
    EXPECT_NEAR(a.data.bodies[0].volume_raster, b.data.bodies[0].volume_raster, 1e-6);
}

namespace {
// Two bowls 40 m deep of radius 120 m in a plain at 540 m, 300 m apart; level 530 m fills the
// inner r < R sqrt(3/4) of each, pi R^2 11.25 m3 apiece.
constexpr double AX = X0 + 150, BX = X0 + 450, BY = Y0 + 250, BR = 120;
double bowls(double x, double y) {
    const auto bowl = [&](double cx) {
        const double r2 = (x - cx) * (x - cx) + (y - BY) * (y - BY);
        return 40 * std::max(0.0, 1 - r2 / (BR * BR));
    };
    return 540 - bowl(AX) - bowl(BX);
}
} // namespace

TEST_F(GisPrepare, OnlyTheSeededBasinIsFilled) {
    ft::write_raster(dir_ / "dem.tif", utm_grid(), bowls);
    const auto spec = with(gis_head() + fmt::format("[[gis.reservoir]]\nmaterial = \"water\"\n"
                                                    "level = 530\nseed = [{}, {}]\n",
                                                    AX + 10, BY - 5));
    const fg::PreparedCase p = fg::prepare_case(spec);
    // The raster integral of the depth below the level over basin A, at the DEM's 2 m pixels.
    double integral = 0;
    for (double x = X0 + 1; x < X0 + 300; x += 2)
        for (double y = Y0 + 1; y < Y0 + 500; y += 2)
            integral += 4 * std::max(0.0, 530 - bowls(x, y));
    ASSERT_EQ(p.data.bodies.size(), 1U);
    const auto& body = p.data.bodies[0];
    EXPECT_NEAR(body.volume_particles / integral, 1.0, frana::test::gis_volume)
        << body.volume_particles << " m3 of particles, raster integral " << integral << " m3";
    EXPECT_NEAR(body.volume_raster / integral, 1.0, frana::test::gis_volume);
    EXPECT_NEAR(integral / (M_PI * BR * BR * 11.25), 1.0, 0.01); // the pixels resolve the bowl
    std::printf("basin A: raster integral %.6g m3 (analytic %.6g), on the grid %.6g m3 (%+.3f%%), "
                "particles %.6g m3 (%+.3f%%)\n",
                integral, M_PI * BR * BR * 11.25, body.volume_raster,
                100 * (body.volume_raster / integral - 1), body.volume_particles,
                100 * (body.volume_particles / integral - 1));
    const double r_wet = BR * std::sqrt(0.75);
    for (frana::index_t i = 0; i < p.cloud.size(); ++i) {
        if (p.cloud.is_fixed(i)) continue;
        const frana::Vec3 x = p.cloud.position()[i] + frana::Vec3(p.origin[0], p.origin[1], 0);
        EXPECT_LT(std::hypot(x.x() - AX, x.y() - BY), r_wet + h) << "water outside basin A";
        EXPECT_LE(x.z(), 530 + 1e-9);
    }
    EXPECT_TRUE(p.warnings.empty());
}

TEST_F(GisPrepare, AWallRingHoldsTheWaterOfAFlatPlain) {
    ft::write_raster(dir_ / "dem.tif", utm_grid(), [](double, double) { return 500.0; });
    ft::Ring ring = ft::circle(CX, CY, 60);
    ring.push_back(ring.front());
    ft::write_geojson(dir_ / "dam.geojson", "32633", ring, false);
    const auto spec = with(gis_head() + fmt::format("[[gis.wall]]\nfile = \"dam.geojson\"\n"
                                                    "crest = 510\nthickness = 8\n"
                                                    "[[gis.reservoir]]\nmaterial = \"water\"\n"
                                                    "level = 505\nseed = [{}, {}]\n",
                                                    CX, CY));
    const fg::PreparedCase p = fg::prepare_case(spec);
    EXPECT_TRUE(p.warnings.empty()) << p.warnings.front();
    EXPECT_GT(p.wall_nodes, 0);
    // Inside the ring (radius 60 - 4 m to the dam's inner face) the water is 5 m deep.
    const double inner = M_PI * 56 * 56 * 5;
    EXPECT_NEAR(p.data.bodies[0].volume_particles / inner, 1.0, 0.05); // rim of +-h/2 on r = 56
    for (frana::index_t i = 0; i < p.cloud.size(); ++i) {
        const frana::Vec3 x = p.cloud.position()[i] + frana::Vec3(p.origin[0], p.origin[1], 0);
        const double r = std::hypot(x.x() - CX, x.y() - CY);
        if (p.cloud.has(i, frana::model::NodeFlag::wall)) {
            EXPECT_NEAR(r, 60, 4 + 0.5 * h);
            EXPECT_LE(x.z(), 510 + 1e-9);
        } else if (!p.cloud.is_fixed(i)) { // particles are jittered by up to 0.1 h per axis
            EXPECT_LT(r, 56 + std::sqrt(2.0) * fg::particle_jitter * h);
        }
    }
}

// --- bad input: one line naming the key, the file and what is wrong ------------------------------

TEST_F(GisPrepare, DemWithoutCrsIsRefused) {
    ft::RasterGrid g = utm_grid();
    g.crs.clear();
    ft::write_raster(dir_ / "dem.tif", g, plane);
    const std::string msg = error_of(with(gis_head()));
    EXPECT_THAT(msg, HasSubstr("gis.dem: "));
    EXPECT_THAT(msg, HasSubstr("dem.tif: has no CRS"));
    EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST_F(GisPrepare, NodataUnderAReleaseIsRefused) {
    ft::write_raster(dir_ / "dem.tif", utm_grid(), [](double x, double y) {
        return std::hypot(x - CX, y - CY) < 20 ? NAN : plane(x, y);
    });
    write_rupture();
    const std::string msg = error_of(
        with(gis_head() + "[[gis.release]]\nmaterial = \"rock\"\nrupture = \"rupture.tif\"\n"));
    EXPECT_THAT(msg, HasSubstr("gis.dem: "));
    EXPECT_THAT(msg, HasSubstr("no data under release[1] at "));
}

TEST_F(GisPrepare, RuptureAboveTheSurfaceNamesTheCellsAndWhere) {
    write_plane_dem();
    // On pixels that coincide with the nodes (5 m, centred on them): 3 x 3 nodes 2 m above.
    ft::RasterGrid g{"EPSG:32633", X0 + 7.5, Y0 + 492.5, 5, 5, 116, 97, ""};
    ft::write_raster(dir_ / "rupture.tif", g, [](double x, double y) {
        const bool patch = std::abs(x - (X0 + 300)) < 6 && std::abs(y - (Y0 + 250)) < 6;
        return plane(x, y) + (patch ? 2.0 : 0.0) - paraboloid_depth(x + 150, y);
    });
    const std::string msg = error_of(
        with(gis_head() + "[[gis.release]]\nmaterial = \"rock\"\nrupture = \"rupture.tif\"\n"));
    EXPECT_THAT(msg, HasSubstr("gis.release[1].rupture: "));
    EXPECT_THAT(msg, HasSubstr("the rupture surface is above the DEM at 9 nodes (first at x = "
                               "600295.0, y = 5100245.0"));
    EXPECT_THAT(msg, HasSubstr("by up to 2.00 m"));
}

TEST_F(GisPrepare, AoiOutsideTheDemIsRefused) {
    write_plane_dem();
    const std::string msg =
        error_of(with("[gis]\ndem = \"dem.tif\"\ncrs = \"EPSG:32633\"\nspacing = 5\n" +
                      fmt::format("aoi = [{}, {}, {}, {}]\n", X0 + 2000, Y0, X0 + 2500, Y0 + 400)));
    EXPECT_THAT(msg, HasSubstr("gis.aoi: the area of interest"));
    EXPECT_THAT(msg, HasSubstr("lies outside the DEM"));
}

TEST_F(GisPrepare, ReservoirLevelBelowTheWholeBasinIsRefused) {
    ft::write_raster(dir_ / "dem.tif", utm_grid(), bowls);
    const std::string msg = error_of(
        with(gis_head() + fmt::format("[[gis.reservoir]]\nmaterial = \"water\"\nlevel = 480\n"
                                      "seed = [{}, {}]\n",
                                      AX, BY)));
    EXPECT_THAT(msg, HasSubstr("gis.reservoir[1].level: 480 m is below the whole basin"));
    EXPECT_THAT(msg, HasSubstr("(expected a level above 500.0"));
}

TEST_F(GisPrepare, SeedOutsideTheAoiIsRefused) {
    ft::write_raster(dir_ / "dem.tif", utm_grid(), bowls);
    const std::string msg = error_of(
        with(gis_head() + fmt::format("[[gis.reservoir]]\nmaterial = \"water\"\nlevel = 530\n"
                                      "seed = [{}, {}]\n",
                                      X0 + 700, BY)));
    EXPECT_THAT(msg, HasSubstr("gis.reservoir[1].seed: the seed (600700.0, 5100250.0) lies "
                               "outside the area of interest"));
}

TEST_F(GisPrepare, UnreadableFilesAreRefused) {
    EXPECT_THAT(
        error_of(with(gis_head("missing.tif"))),
        HasSubstr("gis.dem: " + (dir_ / "missing.tif").string() + ": cannot read (no such file)"));
    std::ofstream(dir_ / "garbage.tif") << "not a raster\n";
    EXPECT_THAT(error_of(with(gis_head("garbage.tif"))),
                HasSubstr("garbage.tif: cannot read as a raster"));
}

TEST_F(GisPrepare, PolygonWithoutPrjIsRefused) {
    write_plane_dem();
    ft::write_shapefile_without_prj(dir_ / "outline.shp", ft::circle(CX, CY, 50, 32));
    const std::string msg = error_of(
        with(gis_head() +
             "[[gis.release]]\nmaterial = \"rock\"\npolygon = \"outline.shp\"\ndepth = 5\n"));
    EXPECT_THAT(msg, HasSubstr("gis.release[1].polygon: "));
    EXPECT_THAT(msg, HasSubstr("outline.shp: layer \"outline\" has no CRS"));
    EXPECT_THAT(msg, HasSubstr(".prj"));
}

TEST_F(GisPrepare, GeographicWorkingCrsIsRefused) {
    write_plane_dem();
    const std::string msg =
        error_of(with("[gis]\ndem = \"dem.tif\"\ncrs = \"EPSG:4326\"\nspacing = 5\n"));
    EXPECT_THAT(msg, HasSubstr("gis.crs: \"EPSG:4326\" is not a projected CRS in metres"));
}

TEST_F(GisPrepare, AutoCrsPicksTheUtmZoneOfTheCentre) {
    write_plane_dem();
    const auto p = fg::prepare_case(with("[gis]\ndem = \"dem.tif\"\nspacing = 10\n"));
    EXPECT_THAT(p.crs_name, HasSubstr("UTM zone 33N"));
    // No AOI: the extent of the DEM's pixel centres, 1 m inside its edges.
    EXPECT_NEAR(p.origin[0], X0 + 1, 1e-6);
    EXPECT_NEAR(p.origin[1], Y0 + 1, 1e-6);
    EXPECT_EQ(p.grid.nx, 60);
    EXPECT_EQ(p.grid.ny, 50);
}

TEST_F(GisPrepare, ObservationsAreReprojectedIntoLocalCoordinates) {
    write_plane_dem();
    const ft::Ring trim_utm = {{X0 + 100, Y0 + 100}, {X0 + 200, Y0 + 300}, {X0 + 250, Y0 + 320}};
    ft::Ring trim_ll;
    const ft::PointTransform to_lonlat("EPSG:32633", "EPSG:4326");
    for (const auto& q : trim_utm) trim_ll.push_back(to_lonlat(q[0], q[1]));
    ft::write_geojson(dir_ / "trimline.geojson", "4326", trim_ll, false);
    ft::write_geojson(dir_ / "deposit.geojson", "32633", ft::circle(CX, CY, 50, 16), true);
    const auto p = fg::prepare_case(with(gis_head() + "[gis.observations]\n"
                                                      "trimline = \"trimline.geojson\"\n"
                                                      "deposit = \"deposit.geojson\"\n"
                                                      "runout_length = 1234\nsource = \"test\"\n"));
    const auto& obs = p.data.observations;
    ASSERT_EQ(obs.trimline.size(), 1U);
    ASSERT_EQ(obs.trimline[0].size(), 3U);
    for (std::size_t k = 0; k < 3; ++k) {
        // PROJ round trips UTM <-> lon/lat to well below a millimetre.
        EXPECT_NEAR(obs.trimline[0][k][0], trim_utm[k][0] - p.origin[0], 1e-6);
        EXPECT_NEAR(obs.trimline[0][k][1], trim_utm[k][1] - p.origin[1], 1e-6);
    }
    ASSERT_EQ(obs.deposit.size(), 1U);
    EXPECT_EQ(obs.deposit[0].size(), 17U); // closed ring
    EXPECT_NEAR(obs.deposit[0][0][0], CX + 50 - p.origin[0], 1e-6);
    ASSERT_EQ(obs.figures.size(), 1U);
    EXPECT_EQ(obs.figures[0].second, 1234);
    EXPECT_EQ(obs.source, "test");
}

TEST_F(GisPrepare, OutlinesAreThePolygonsOfTheBodyNodes) {
    write_plane_dem();
    write_rupture();
    const auto spec = with(gis_head() + "[[gis.release]]\nname = \"slide\"\nmaterial = \"rock\"\n"
                                        "rupture = \"rupture.tif\"\n");
    const auto p = fg::prepare_case(spec);
    const auto j = nlohmann::json::parse(fg::outlines_geojson(p, spec, true));
    ASSERT_EQ(j["features"].size(), 1U);
    const auto& f = j["features"][0];
    EXPECT_EQ(f["properties"]["name"], "slide");
    EXPECT_EQ(f["properties"]["material"], "rock");
    EXPECT_EQ(f["properties"]["kind"], "release");
    double xmin = HUGE_VAL, xmax = -HUGE_VAL;
    for (const auto& q : f["geometry"]["coordinates"][0]) {
        xmin = std::min(xmin, q[0].get<double>());
        xmax = std::max(xmax, q[0].get<double>());
    }
    // Pixels around the nodes with thickness > 0 (r < R): their outer edges lie within h/2
    // beyond the outermost nodes, which are within h of the circle.
    EXPECT_NEAR(xmin, CX - R, h);
    EXPECT_NEAR(xmax, CX + R, h);
    const auto none = nlohmann::json::parse(fg::outlines_geojson(p, spec, false));
    EXPECT_EQ(none["features"].size(), 0U);
}

TEST_F(GisPrepare, AnAoiPolygonKeepsOnlyItsNodesAndPicksTheAutoZone) {
    write_plane_dem();
    ft::write_geojson(dir_ / "aoi.geojson", "32633", ft::circle(CX, CY, 200, 64), true);
    const auto p =
        fg::prepare_case(with("[gis]\ndem = \"dem.tif\"\nspacing = 5\naoi = \"aoi.geojson\"\n"));
    EXPECT_THAT(p.crs_name, HasSubstr("UTM zone 33N"));
    // Nodes inside the circle: its area / h^2, to within the rim of nodes (2 pi r h / h^2).
    const double expected = M_PI * 200 * 200 / (h * h), rim = 2 * M_PI * 200 / h;
    EXPECT_NEAR(p.basal_nodes, expected, rim);
    EXPECT_NEAR(p.area, p.basal_nodes * h * h, 1e-6);
    for (frana::index_t i = 0; i < p.cloud.size(); ++i) {
        const frana::Vec3 x = p.cloud.position()[i] + frana::Vec3(p.origin[0], p.origin[1], 0);
        EXPECT_LE(std::hypot(x.x() - CX, x.y() - CY), 200 + 1e-6);
    }
}

TEST_F(GisPrepare, SeedAsLonLatFillsTheSameBasin) {
    ft::write_raster(dir_ / "dem.tif", utm_grid(), bowls);
    const auto ll = ft::transform_point("EPSG:32633", "EPSG:4326", AX + 10, BY - 5);
    const auto a = fg::prepare_case(
        with(gis_head() +
             fmt::format("[[gis.reservoir]]\nmaterial = \"water\"\nlevel = 530\nseed = [{}, {}]\n",
                         AX + 10, BY - 5)));
    const auto b = fg::prepare_case(
        with(gis_head() + fmt::format("[[gis.reservoir]]\nmaterial = \"water\"\nlevel = "
                                      "530\nseed_lonlat = [{:.12f}, {:.12f}]\n",
                                      ll[0], ll[1])));
    EXPECT_EQ(a.data.bodies[0].volume_particles, b.data.bodies[0].volume_particles);
    EXPECT_GT(a.data.bodies[0].volume_particles, 0);
}

TEST_F(GisPrepare, PolygonWithADepthRasterNeedsDataUnderIt) {
    write_plane_dem();
    ft::write_geojson(dir_ / "outline.geojson", "32633", ft::circle(CX, CY, 60, 64), true);
    ft::write_raster(dir_ / "depth.tif", utm_grid(),
                     [](double x, double y) { return x > CX + 30 ? NAN : 10 + 0 * y; });
    const std::string msg = error_of(with(gis_head() + "[[gis.release]]\nmaterial = \"rock\"\n"
                                                       "polygon = \"outline.geojson\"\n"
                                                       "depth = \"depth.tif\"\n"));
    EXPECT_THAT(msg, HasSubstr("gis.release[1].depth: "));
    EXPECT_THAT(msg, HasSubstr("depth.tif: no data under release[1] at "));
    // With data everywhere: a cylinder 10 m deep, pi 60^2 10 m3 to within the node rim.
    ft::write_raster(dir_ / "depth.tif", utm_grid(), [](double, double) { return 10.0; });
    const auto p = fg::prepare_case(with(gis_head() + "[[gis.release]]\nmaterial = \"rock\"\n"
                                                      "polygon = \"outline.geojson\"\n"
                                                      "depth = \"depth.tif\"\n"));
    const double cylinder = M_PI * 60 * 60 * 10, rim = 2 * M_PI * 60 * h * 10;
    EXPECT_NEAR(p.data.bodies[0].volume_particles, cylinder, 0.5 * rim);
}

TEST_F(GisPrepare, ElevationsInFeetAreRefused) {
    ft::RasterGrid g = utm_grid();
    g.unit = "ft";
    ft::write_raster(dir_ / "dem.tif", g, plane);
    EXPECT_THAT(error_of(with(gis_head())), HasSubstr("dem.tif: elevations are in \"ft\""));
}
