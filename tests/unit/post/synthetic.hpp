#pragma once
// A synthetic [gis] envelope with closed-form lines, for the postprocessor's tests:
//
// - a 100 x 100 node grid, h = 10 m, on a plane z = s x (s = 0.2) rising eastwards;
// - a lake at still water level L = 100 m: initially wet where z < L, shoreline x = 500 m;
// - a wave whose highest water surface is the paraboloid P = L + a - k r^2 (a = 50 m,
//   k = a / R^2, R = 300 m, r from (500, 500)) where above L, else L: the node is wetted where
//   max(L, P) > z. P = s x is a circle in plan: centre (500 - s / (2k), 500), radius^2 =
//   (L + a - 500 s) / k + s^2 / (4 k^2), i.e. centre (320, 500), radius 349.857 m. The run-up
//   line is its arc east of the shoreline;
// - a rock deposit t = D (1 - r^2 / R0^2) (D = 20 m, R0 = 200 m, r from (700, 250)): its outline
//   at threshold T is the circle of radius R0 sqrt(1 - T / D) (173.205 m at T = 5 m).
#include <cmath>
#include <limits>
#include <string>

#include <ogr_spatialref.h>

#include "io/envelope_h5.hpp"

namespace frana::test::synthetic {

inline constexpr double h = 10, slope = 0.2, level = 100, wave = 50, wave_radius = 300;
inline constexpr double wave_x = 500, wave_y = 500;
inline constexpr double deposit_depth = 20, deposit_radius = 200, deposit_x = 700, deposit_y = 250;
inline constexpr int n = 100;
inline constexpr double origin_x = 600000, origin_y = 5100000;

inline double k() {
    return wave / (wave_radius * wave_radius);
}
inline double runup_centre_x() {
    return wave_x - slope / (2 * k());
}
inline double runup_radius() {
    return std::sqrt((level + wave - slope * wave_x) / k() + slope * slope / (4 * k() * k()));
}
inline double deposit_outline_radius(double threshold) {
    return deposit_radius * std::sqrt(1 - threshold / deposit_depth);
}

inline std::string utm33_wkt() {
    OGRSpatialReference srs;
    srs.importFromEPSG(32633);
    char* wkt = nullptr;
    srs.exportToWkt(&wkt);
    std::string s = wkt;
    CPLFree(wkt);
    return s;
}

inline io::EnvelopeData envelope() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    io::EnvelopeData d;
    d.case_name = "synthetic";
    d.frana_version = "test";
    d.crs_wkt = utm33_wkt();
    d.origin = {origin_x, origin_y, 0};
    d.time = 60;
    d.spacing = h;
    d.still_water_level = level;
    d.arrival_threshold = 0.1;
    d.materials = {"rock", "water"};
    d.water = {0, 1};
    io::EnvelopeGrid g;
    g.nx = n;
    g.ny = n;
    g.spacing = h;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double x = i * h, y = j * h, z = slope * x;
            g.ij.push_back({i, j});
            d.position.emplace_back(x, y, z);
            d.normal.emplace_back(-slope, 0, 1);
            d.normal.back().normalize();
            d.area.push_back(h * h);
            d.surface.push_back(0);
            d.initial_water_elevation.push_back(z < level ? level : nan);
            const double r2w = (x - wave_x) * (x - wave_x) + (y - wave_y) * (y - wave_y);
            const double surface = std::max(level, level + wave - k() * r2w);
            const bool wet = surface > z;
            d.wetted.push_back(wet ? 1 : 0);
            d.max_surface_elevation.push_back(wet ? surface : nan);
            const double r2d =
                (x - deposit_x) * (x - deposit_x) + (y - deposit_y) * (y - deposit_y);
            const double t =
                std::max(0.0, deposit_depth * (1 - r2d / (deposit_radius * deposit_radius)));
            const double water = wet ? surface - z : 0;
            d.max_flow_height.insert(d.max_flow_height.end(), {1.5 * t, water});
            d.flow_height.insert(d.flow_height.end(), {t, z < level ? level - z : 0});
            d.max_speed.push_back(t > 0 ? 0.5 * t : (wet ? 3.0 : 0.0));
            d.arrival_time.insert(d.arrival_time.end(), {t > 0 ? std::sqrt(r2d) / 10 : nan,
                                                         wet ? std::sqrt(r2w) / 20 : nan});
        }
    d.grid = g;
    return d;
}

} // namespace frana::test::synthetic
