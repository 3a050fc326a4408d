// `frana prepare` on the GIS issue's benchmark: a 4 km x 3 km DEM (5 m pixels) at h = 10 m with
// one 30e6 m3 paraboloid release on the slope and a lake in a bowl at its toe; prints the time
// of each phase (target: under 10 s in all on 2 cores).
// Usage: frana_bench_prepare [threads = 2] [work folder = /tmp/frana_bench_prepare]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/Stopwatch.hpp"
#include "core/parallel.hpp"
#include "gis/crs.hpp"
#include "gis/prepare.hpp"
#include "gis/raster.hpp"
#include "io/atomic_file.hpp"
#include "io/case_toml.hpp"
#include "io/gis_h5.hpp"
#include "io/state_h5.hpp"
#include "io/vtk_output.hpp"
#include "mesh/Mesher.hpp"

namespace {
using namespace frana;

constexpr double west = 500000, south = 4800000; // UTM 32N
constexpr double pixel = 5;
constexpr double release_volume = 30e6;
constexpr double release_radius = 500;
// Paraboloid of volume pi R^2 D / 2.
const double release_depth = 2 * release_volume / (M_PI * release_radius * release_radius);

double terrain(double x, double y) {
    const double slope = 400 + 0.3 * std::max(0.0, x - 1500);
    const double r2 = ((x - 750) * (x - 750) + (y - 1500) * (y - 1500)) / (600.0 * 600.0);
    return slope - 40 * std::max(0.0, 1 - r2);
}
double release(double x, double y) {
    const double r2 =
        ((x - 2500) * (x - 2500) + (y - 1500) * (y - 1500)) / (release_radius * release_radius);
    return release_depth * std::max(0.0, 1 - r2);
}

void write_inputs(const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    gis::NodeGrid g{gis::crs_to_wkt("EPSG:32632"),
                    west + 0.5 * pixel,
                    south + 0.5 * pixel,
                    pixel,
                    static_cast<index_t>(4000 / pixel),
                    static_cast<index_t>(3000 / pixel)};
    std::vector<real> dem(g.size()), rupture(g.size());
    for (index_t j = 0; j < g.ny; ++j)
        for (index_t i = 0; i < g.nx; ++i) {
            const double x = g.x(i) - west, y = g.y(j) - south;
            dem[g.at(i, j)] = terrain(x, y);
            rupture[g.at(i, j)] = terrain(x, y) - release(x, y);
        }
    gis::write_geotiff(dir / "dem.tif", g, dem);
    gis::write_geotiff(dir / "rupture.tif", g, rupture);
    std::ofstream(dir / "case.toml")
        << "[case]\nname = \"bench_prepare\"\n"
           "[[material]]\nname = \"rock\"\nmodel = \"frictional\"\ndensity = 2500\n"
           "viscosity = 1\nfriction_angle = 30\n"
           "[[material]]\nname = \"water\"\nmodel = \"newtonian\"\ndensity = 1000\n"
           "viscosity = 1e-3\n"
           "[gis]\ndem = \"dem.tif\"\ncrs = \"EPSG:32632\"\nspacing = 10\n"
           "[[gis.release]]\nname = \"slide\"\nmaterial = \"rock\"\nrupture = \"rupture.tif\"\n"
           "[[gis.reservoir]]\nname = \"lake\"\nmaterial = \"water\"\nlevel = 390\n"
           "seed = [500750, 4801500]\n";
}

} // namespace

int main(int argc, char** argv) {
    const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
    const std::filesystem::path dir = argc > 2 ? argv[2] : "/tmp/frana_bench_prepare";
    write_inputs(dir);
    const ThreadLimit limit(threads);

    Stopwatch total;
    const model::CaseSpec spec = io::load_case(dir / "case.toml");
    gis::PreparedCase p = gis::prepare_case(spec);
    Stopwatch clock;
    mesh::Mesher mesher(mesh::mesher_params(spec.numerics, limit.threads()));
    mesher.remesh(p.cloud, model::Solids());
    p.timings.push_back({"tessellation", clock.seconds()});
    clock.restart();
    const std::string releases = gis::outlines_geojson(p, spec, true);
    const std::string reservoirs = gis::outlines_geojson(p, spec, false);
    p.timings.push_back({"outlines", clock.seconds()});
    clock.restart();
    const std::filesystem::path out = dir / "out";
    io::write_vtu(out / "initial.vtu", p.cloud, mesher.mesh(), 0.0, {p.origin, p.crs_wkt});
    io::StateHeader header;
    header.case_name = spec.info.name;
    header.crs_wkt = p.crs_wkt;
    header.origin = p.origin;
    header.material_names = {"rock", "water"};
    io::write_atomically(out / "case.h5", [&](const std::filesystem::path& tmp) {
        io::write_state(tmp, header, p.cloud);
        io::append_gis_data(tmp, p.data);
    });
    io::write_text_atomically(out / "releases.geojson", releases);
    io::write_text_atomically(out / "reservoirs.geojson", reservoirs);
    p.timings.push_back({"write outputs", clock.seconds()});
    const double seconds = total.seconds();

    std::printf(
        "bench_prepare: DEM 4 km x 3 km at %g m pixels, h = %g m, grid %d x %d, %d threads\n",
        pixel, p.grid.h, p.grid.nx, p.grid.ny, limit.threads());
    std::printf("  nodes %d: basal %d, particles %d; %zu tessellated, %zu kept tets\n",
                p.cloud.size(), p.basal_nodes, p.cloud.count_moving(),
                static_cast<std::size_t>(mesher.mesh().tessellated_nodes),
                static_cast<std::size_t>(mesher.mesh().kept_count()));
    for (const auto& b : p.data.bodies)
        std::printf("  %-9s %-6s raster %.4g m3, particles %.4g m3 (%+.2f%%)\n", b.kind.c_str(),
                    b.name.c_str(), b.volume_raster, b.volume_particles,
                    100 * (b.volume_particles / b.volume_raster - 1));
    for (const auto& t : p.timings) std::printf("  %-22s %7.3f s\n", t.name.c_str(), t.seconds);
    std::printf("  %-22s %7.3f s (target < 10 s)\n", "total", seconds);
    return 0;
}
