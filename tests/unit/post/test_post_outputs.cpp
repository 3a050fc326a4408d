// `frana post` as a library call on a synthetic OUT folder (synthetic.hpp plus a case.h5 with
// the terrain, a release and the observations): the files, their georeference and the metrics.
// tests/cli/post.sh uses two of these tests as helpers: with FRANA_POST_FIXTURE_DIR set,
// WritesTheOutFolder only writes the folder there; with FRANA_POST_CHECK_DIR set,
// GeoTiffsCarryTheCrs checks the GeoTIFFs that `frana post` wrote there.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include "common/error_message.hpp"
#include "common/test_folder.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/gis_h5.hpp"
#include "io/state_h5.hpp"
#include "postprocess/maps.hpp"
#include "postprocess/post.hpp"
#include "postprocess/writers.hpp"
#include "unit/post/synthetic.hpp"

namespace fs = std::filesystem;
namespace fi = frana::io;
namespace fp = frana::post;
namespace syn = frana::test::synthetic;

namespace {

constexpr double shift = 20;   // the trimline lies 20 m outside the analytic run-up circle
constexpr double offset = 100; // the observed deposit lies 100 m east of the simulated one

/// OUT/envelope.h5, OUT/case.h5 (terrain, a release west of the deposit, observations) and
/// OUT/probes.csv of the synthetic case.
void write_out_folder(const fs::path& out) {
    fs::create_directories(out);
    const fi::EnvelopeData env = syn::envelope();
    fi::write_atomically(out / "envelope.h5",
                         [&](const fs::path& tmp) { fi::write_envelope(tmp, env); });

    frana::model::ParticleCloud cloud;
    for (int k = 0; k < 9; ++k) { // a 3 x 3 release block centred at (400, 250)
        frana::model::NodeInit node;
        node.position = {390.0 + 10 * (k % 3), 240.0 + 10 * (k / 3), syn::slope * 400 + 5};
        node.material = 0;
        cloud.add(node);
    }
    fi::StateHeader header;
    header.case_name = env.case_name;
    header.crs_wkt = env.crs_wkt;
    header.origin = env.origin;
    header.material_names = env.materials;
    fi::GisData gis;
    std::vector<double> z;
    for (int j = 0; j < syn::n; ++j)
        for (int i = 0; i < syn::n; ++i) z.push_back(syn::slope * i * syn::h);
    gis.terrain = frana::model::HeightField(0, 0, syn::h, syn::n, syn::n, z);
    gis.sliding_surface = gis.terrain;
    const double cx = syn::runup_centre_x(), r = syn::runup_radius();
    const double span = 50 * std::numbers::pi / 180;
    std::vector<std::array<double, 2>> trim;
    for (int k = 0; k <= 200; ++k) {
        const double a = -span + 2 * span * k / 200;
        trim.push_back({cx + (r + shift) * std::cos(a), syn::wave_y + (r + shift) * std::sin(a)});
    }
    gis.observations.trimline = {trim};
    const double rd = syn::deposit_outline_radius(0.5 * syn::h);
    std::vector<std::array<double, 2>> ring;
    for (int k = 0; k <= 720; ++k) {
        const double a = 2 * std::numbers::pi * k / 720;
        ring.push_back(
            {syn::deposit_x + offset + rd * std::cos(a), syn::deposit_y + rd * std::sin(a)});
    }
    gis.observations.deposit = {ring};
    gis.observations.figures = {{"deposit_area", std::numbers::pi * rd * rd},
                                {"max_runup_elevation", 140}};
    gis.observations.source = "synthetic survey";
    fi::write_atomically(out / "case.h5", [&](const fs::path& tmp) {
        fi::write_state(tmp, header, cloud);
        fi::append_gis_data(tmp, gis);
    });
    std::ofstream(out / "probes.csv")
        << "time,front,F.x,F.y,F.z\n0,1,0,0,0\n1,2,1,0,-1\n2,2.5,1.5,0,"
           "-1.5\n";
}

/// Checks the CRS, georeference and one value of a GeoTIFF written by frana post.
void check_geotiff(const fs::path& file, double expected_centre_value, int i, int j) {
    GDALAllRegister();
    GDALDataset* d = GDALDataset::Open(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
    ASSERT_NE(d, nullptr) << file;
    const OGRSpatialReference* srs = d->GetSpatialRef();
    ASSERT_NE(srs, nullptr) << file << " has no CRS";
    OGRSpatialReference utm;
    utm.importFromEPSG(32633);
    EXPECT_TRUE(srs->IsSame(&utm)) << file;
    double gt[6];
    ASSERT_EQ(d->GetGeoTransform(gt), CE_None);
    // Pixel centres at the nodes: the west edge h/2 west of node (0, 0), rows north first.
    EXPECT_DOUBLE_EQ(gt[0], syn::origin_x - syn::h / 2);
    EXPECT_DOUBLE_EQ(gt[1], syn::h);
    EXPECT_DOUBLE_EQ(gt[3], syn::origin_y + (syn::n - 1) * syn::h + syn::h / 2);
    EXPECT_DOUBLE_EQ(gt[5], -syn::h);
    EXPECT_EQ(d->GetRasterXSize(), syn::n);
    EXPECT_EQ(d->GetRasterYSize(), syn::n);
    float v = 0;
    ASSERT_EQ(d->GetRasterBand(1)->RasterIO(GF_Read, i, syn::n - 1 - j, 1, 1, &v, 1, 1, GDT_Float32,
                                            0, 0, nullptr),
              CE_None);
    EXPECT_NEAR(v, expected_centre_value, 1e-3) << file;
    GDALClose(d);
}

nlohmann::json read_json(const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
}

} // namespace

class PostOutputs : public frana::test::TestFolder {};

TEST_F(PostOutputs, WritesTheOutFolder) {
    if (const char* dir = std::getenv("FRANA_POST_FIXTURE_DIR")) {
        write_out_folder(dir); // the helper of tests/cli/post.sh
        return;
    }
    const fs::path out = dir_ / "out";
    write_out_folder(out);
    const fp::PostResult r = fp::postprocess({out, {}, {}, std::nullopt, true});
    const fs::path post = out / "post";
    for (const char* f :
         {"terrain.tif", "max_flow_height_rock.tif", "max_flow_height_water.tif",
          "max_surface_elevation.tif", "max_wave_height.tif", "max_speed.tif",
          "arrival_time_rock.tif", "arrival_time_water.tif", "deposit_thickness.tif",
          "runup.geojson", "shoreline_initial.geojson", "deposit_outline.geojson",
          "runup_profile.csv", "metrics.json", "report.md"})
        EXPECT_TRUE(fs::exists(post / f)) << f;
    // No temporary file is left behind.
    for (const auto& e : fs::directory_iterator(post))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();

    // Node (50, 50) at x = 500 m: the wave's crest 150 m, 50 m above still water.
    check_geotiff(post / "max_wave_height.tif", syn::wave, 50, 50);
    check_geotiff(post / "max_surface_elevation.tif", syn::level + syn::wave, 50, 50);
    check_geotiff(post / "deposit_thickness.tif", syn::deposit_depth, 70, 25);

    // The profile's highest run-up above still water: s (cx + r) - L = 33.97 m.
    {
        std::ifstream csv(post / "runup_profile.csv");
        std::string line;
        std::getline(csv, line);
        EXPECT_EQ(line, "line,distance_m,x,y,elevation_m,runup_above_still_water_m");
        double highest = -1e9;
        while (std::getline(csv, line))
            highest = std::max(highest, std::stod(line.substr(line.rfind(',') + 1)));
        EXPECT_NEAR(highest,
                    syn::slope * (syn::runup_centre_x() + syn::runup_radius()) - syn::level, 0.01);
    }
    const nlohmann::json m = read_json(post / "metrics.json");
    EXPECT_NEAR(m["trimline"]["mean_distance_observed_to_simulated_m"].get<double>(), shift, 1);
    const double rd = syn::deposit_outline_radius(0.5 * syn::h);
    const double lens = 2 * rd * rd * std::acos(offset / (2 * rd)) -
                        0.5 * offset * std::sqrt(4 * rd * rd - offset * offset);
    EXPECT_NEAR(m["deposit_observed"]["iou"].get<double>(),
                lens / (2 * std::numbers::pi * rd * rd - lens), 0.005);
    // The release (centred at (400, 250)) lies west of the deposit (700, 250): the flow runs
    // east, and the runout reaches from the release's rear (x = 390) to the toe (700 + rd).
    const auto d = m["deposit"]["flow_direction"];
    EXPECT_NEAR(d[0].get<double>(), 1, 1e-3);
    EXPECT_NEAR(m["deposit"]["runout_length_m"].get<double>(), syn::deposit_x + rd - 390, 0.5);
    EXPECT_NEAR(m["runup"]["max_elevation_m"].get<double>(),
                syn::slope * (syn::runup_centre_x() + syn::runup_radius()), 1);
    for (const auto& f : m["figures"]) {
        if (f["name"] == "deposit_area") {
            EXPECT_NEAR(f["relative_error"].get<double>(), 0, 0.005);
        }
    }
    if (fp::maps_unavailable().empty()) { // gnuplot is there: every map and plot is drawn
        EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
        for (const char* f : {"overview.png", "max_wave_height.png", "deposit_thickness.png",
                              "runup_profile.png", "probe_F.png", "probe_front.png"})
            EXPECT_TRUE(fs::exists(post / f)) << f;
    }
}

TEST_F(PostOutputs, GeoTiffsCarryTheCrs) {
    const char* dir = std::getenv("FRANA_POST_CHECK_DIR");
    if (dir == nullptr) GTEST_SKIP() << "a helper of tests/cli/post.sh";
    check_geotiff(fs::path(dir) / "max_wave_height.tif", syn::wave, 50, 50);
    check_geotiff(fs::path(dir) / "terrain.tif", syn::slope * 50 * syn::h, 50, 50);
}

TEST_F(PostOutputs, BadInputIsRefusedBeforeAnythingIsWritten) {
    const fs::path out = dir_ / "out";
    const auto error = [](const fp::PostOptions& o) {
        return frana::test::input_error_of([&] { return fp::postprocess(o); });
    };
    fs::create_directories(out);
    EXPECT_EQ(error({out, {}, {}, std::nullopt, false}),
              out.string() + ": has no envelope.h5 (expected the output folder of frana run, "
                             "holding envelope.h5)");
    write_out_folder(out);
    EXPECT_EQ(error({out, {}, {}, 0.0, false}),
              "--threshold: 0 is not a thickness (expected a deposit thickness in metres > 0)");
    std::ofstream(dir_ / "trim.geojson") << "{ not json";
    EXPECT_EQ(error({out, dir_ / "trim.geojson", {}, std::nullopt, false})
                  .rfind("--trimline: " + (dir_ / "trim.geojson").string() + ": cannot read", 0),
              0u);
    EXPECT_EQ(error({out, {}, dir_ / "none.shp", std::nullopt, false}),
              "--deposit: " + (dir_ / "none.shp").string() +
                  ": no such file (expected a vector file OGR reads (GeoJSON, GeoPackage, "
                  "Shapefile with its .prj, KML, ...))");
    // A deposit file without a polygon, and a trimline without a CRS whose coordinates are
    // longitude and latitude (taken as the case CRS, they lie nowhere near the case).
    std::ofstream(dir_ / "empty.geojson") << R"({"type": "FeatureCollection", "features": []})";
    EXPECT_EQ(error({out, {}, dir_ / "empty.geojson", std::nullopt, false}),
              "--deposit: " + (dir_ / "empty.geojson").string() +
                  ": has no polygons (expected Polygon or MultiPolygon features)");
    {
        // A Shapefile without its .prj, in longitude and latitude.
        GDALAllRegister();
        GDALDriver* shp = GetGDALDriverManager()->GetDriverByName("ESRI Shapefile");
        ASSERT_NE(shp, nullptr);
        GDALDataset* ds = shp->Create((dir_ / "nocrs.shp").c_str(), 0, 0, 0, GDT_Unknown, nullptr);
        ASSERT_NE(ds, nullptr);
        OGRLayer* layer = ds->CreateLayer("trimline", nullptr, wkbLineString, nullptr);
        OGRFeature* f = OGRFeature::CreateFeature(layer->GetLayerDefn());
        OGRLineString line;
        line.addPoint(12.33, 46.27);
        line.addPoint(12.35, 46.28);
        f->SetGeometry(&line);
        ASSERT_EQ(layer->CreateFeature(f), OGRERR_NONE);
        OGRFeature::DestroyFeature(f);
        GDALClose(GDALDataset::ToHandle(ds));
    }
    const std::string far = error({out, dir_ / "nocrs.shp", {}, std::nullopt, false});
    EXPECT_EQ(far.rfind("--trimline: " + (dir_ / "nocrs.shp").string() +
                            ": no vertex lies over the case's area",
                        0),
              0u)
        << far;
    EXPECT_FALSE(fs::exists(out / "post"));
}

TEST_F(PostOutputs, LabCaseWithoutGridOrWaterIsRasterised) {
    // A lab chute: basal nodes every h = 1 cm over 0.5 m x 0.2 m (no grid, no CRS, no water), a
    // sand deposit t = 4 cm (1 - r^2 / (5 cm)^2) around (0.3, 0.1): outline at h/2 = 5 mm is the
    // circle of radius 5 cm sqrt(1 - 0.5 / 4) = 4.677 cm.
    fi::EnvelopeData env;
    env.case_name = "chute";
    env.spacing = 0.01;
    env.time = 2;
    env.still_water_level = std::nan("");
    env.materials = {"sand"};
    env.water = {0};
    for (int j = 0; j <= 20; ++j)
        for (int i = 0; i <= 50; ++i) {
            const double x = 0.01 * i, y = 0.01 * j;
            const double r2 = (x - 0.3) * (x - 0.3) + (y - 0.1) * (y - 0.1);
            const double t = std::max(0.0, 0.04 * (1 - r2 / 0.0025));
            env.position.emplace_back(x, y, 0.1 - 0.2 * x);
            env.normal.emplace_back(0, 0, 1);
            env.area.push_back(1e-4);
            env.surface.push_back(0);
            env.initial_water_elevation.push_back(std::nan(""));
            env.max_flow_height.push_back(t);
            env.flow_height.push_back(t);
            env.max_surface_elevation.push_back(std::nan(""));
            env.max_speed.push_back(t > 0 ? 1 : 0);
            env.arrival_time.push_back(t > 0 ? 1 : std::nan(""));
            env.wetted.push_back(0);
        }
    const fs::path out = dir_ / "out";
    fs::create_directories(out);
    fi::write_envelope(out / "envelope.h5", env);
    const fp::PostResult r = fp::postprocess({out, {}, {}, std::nullopt, true});
    EXPECT_TRUE(r.warnings.empty() || !fp::maps_unavailable().empty());
    for (const char* f : {"terrain.tif", "max_flow_height_sand.tif", "deposit_thickness.tif",
                          "runup.geojson", "deposit_outline.geojson", "metrics.json", "report.md"})
        EXPECT_TRUE(fs::exists(out / "post" / f)) << f;
    EXPECT_FALSE(fs::exists(out / "post" / "max_wave_height.tif")); // no water in this case

    GDALAllRegister();
    GDALDataset* d = GDALDataset::Open((out / "post" / "deposit_thickness.tif").c_str(),
                                       GDAL_OF_RASTER | GDAL_OF_READONLY);
    ASSERT_NE(d, nullptr);
    // A local case has no CRS: GeoTIFF records an unnamed local one at most.
    const OGRSpatialReference* srs = d->GetSpatialRef();
    EXPECT_TRUE(srs == nullptr || srs->IsLocal());
    const char* grid = d->GetMetadataItem("FRANA_GRID");
    ASSERT_NE(grid, nullptr);
    EXPECT_NE(std::string(grid).find("rasterised onto a regular grid of spacing h = 0.01 m"),
              std::string::npos)
        << grid;
    EXPECT_EQ(d->GetRasterXSize(), 51);
    EXPECT_EQ(d->GetRasterYSize(), 21);
    GDALClose(d);

    const nlohmann::json m = read_json(out / "post" / "metrics.json");
    const double radius = 0.05 * std::sqrt(1 - 0.5 / 4);
    EXPECT_NEAR(m["deposit"]["area_m2"].get<double>(), std::numbers::pi * radius * radius,
                0.005 * std::numbers::pi * radius * radius);
    EXPECT_EQ(m["runup"]["lines"].get<int>(), 0);
    EXPECT_TRUE(m["still_water_level"].is_null());
}

TEST_F(PostOutputs, ObservationsAreReprojectedToTheCaseCrs) {
    // A trimline given in WGS 84 longitude/latitude: read back in the case's local coordinates.
    OGRSpatialReference utm, lonlat;
    utm.importFromEPSG(32633);
    lonlat.importFromEPSG(4326);
    utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    lonlat.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    OGRCoordinateTransformation* t = OGRCreateCoordinateTransformation(&utm, &lonlat);
    ASSERT_NE(t, nullptr);
    double x[2] = {syn::origin_x + 500, syn::origin_x + 700};
    double y[2] = {syn::origin_y + 400, syn::origin_y + 450};
    ASSERT_TRUE(t->Transform(2, x, y));
    OGRCoordinateTransformation::DestroyCT(t);
    const fs::path file = dir_ / "trimline_lonlat.geojson";
    std::ofstream(file) << fmt::format(
        "{{\"type\": \"FeatureCollection\", \"features\": [{{\"type\": \"Feature\", "
        "\"properties\": {{}}, \"geometry\": {{\"type\": \"LineString\", \"coordinates\": "
        "[[{:.12f}, {:.12f}], [{:.12f}, {:.12f}]]}}}}]}}",
        x[0], y[0], x[1], y[1]);
    const fp::Georeference geo{syn::utm33_wkt(), {syn::origin_x, syn::origin_y, 0}};
    const fp::Lines lines = fp::read_lines(file, "--trimline", geo);
    ASSERT_EQ(lines.size(), 1u);
    ASSERT_EQ(lines[0].size(), 2u);
    // 12 decimals of a degree are 0.1 um: the round trip through PROJ is exact to 1 mm.
    EXPECT_NEAR(lines[0][0].x, 500, 1e-3);
    EXPECT_NEAR(lines[0][0].y, 400, 1e-3);
    EXPECT_NEAR(lines[0][1].x, 700, 1e-3);
    EXPECT_NEAR(lines[0][1].y, 450, 1e-3);
    EXPECT_TRUE(std::isnan(lines[0][0].z)); // 2D: the terrain gives the elevation
}
