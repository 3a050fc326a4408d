#include "postprocess/fields.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

namespace frana::post {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string file_stem(const std::string& name) {
    std::string s = name;
    for (char& c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) c = '_';
    return s.empty() ? std::string("material") : s;
}

} // namespace

NodeRaster node_raster(const io::EnvelopeData& env) {
    NodeRaster nr;
    const std::size_t n = env.position.size();
    if (env.grid) {
        const io::EnvelopeGrid& g = *env.grid;
        nr.case_grid = true;
        nr.grid = {static_cast<index_t>(g.nx), static_cast<index_t>(g.ny), g.x0, g.y0, g.spacing};
        nr.node.assign(nr.grid.size(), -1);
        for (std::size_t b = 0; b < n; ++b)
            nr.node[nr.grid.index(static_cast<index_t>(g.ij[b][0]),
                                  static_cast<index_t>(g.ij[b][1]))] = static_cast<index_t>(b);
        return nr;
    }
    const double h = env.spacing;
    if (!(h > 0)) throw std::invalid_argument("the envelope has no positive spacing h");
    if (n == 0) return nr;
    double xmin = env.position[0].x(), xmax = xmin, ymin = env.position[0].y(), ymax = ymin;
    for (const Vec3& p : env.position) {
        xmin = std::min(xmin, p.x());
        xmax = std::max(xmax, p.x());
        ymin = std::min(ymin, p.y());
        ymax = std::max(ymax, p.y());
    }
    // Grid nodes at multiples of h, covering the nodes' extent.
    const double x0 = std::floor(xmin / h + 1e-9) * h, y0 = std::floor(ymin / h + 1e-9) * h;
    const auto count = [h](double lo, double hi) {
        return static_cast<index_t>(std::ceil((hi - lo) / h - 1e-9)) + 1;
    };
    nr.grid = {count(x0, xmax), count(y0, ymax), x0, y0, h};
    // Nearest basal node in plan within h of each grid node, searched in buckets of h x h
    // (the nodes of the 3 x 3 buckets around a grid node hold every candidate within h).
    const Grid& g = nr.grid;
    std::vector<std::vector<index_t>> bucket(g.size());
    const auto cell = [&](double v, double lo, index_t cells) {
        return std::clamp<index_t>(static_cast<index_t>(std::lround((v - lo) / h)), 0, cells - 1);
    };
    for (std::size_t b = 0; b < n; ++b)
        bucket[g.index(cell(env.position[b].x(), g.x0, g.nx),
                       cell(env.position[b].y(), g.y0, g.ny))]
            .push_back(static_cast<index_t>(b));
    nr.node.assign(g.size(), -1);
    for (index_t j = 0; j < g.ny; ++j)
        for (index_t i = 0; i < g.nx; ++i) {
            double best = h * (1 + 1e-12);
            index_t found = -1;
            for (index_t dj = -1; dj <= 1; ++dj)
                for (index_t di = -1; di <= 1; ++di) {
                    if (i + di < 0 || j + dj < 0 || i + di >= g.nx || j + dj >= g.ny) continue;
                    for (const index_t b : bucket[g.index(i + di, j + dj)]) {
                        const Vec3& p = env.position[static_cast<std::size_t>(b)];
                        const double d = std::hypot(p.x() - g.x(i), p.y() - g.y(j));
                        if (d < best || (d == best && b < found)) {
                            best = d;
                            found = b;
                        }
                    }
                }
            nr.node[g.index(i, j)] = found;
        }
    return nr;
}

Raster gather(const NodeRaster& nr, const std::vector<double>& values) {
    Raster r{nr.grid, std::vector<double>(nr.grid.size(), nan)};
    for (std::size_t c = 0; c < r.v.size(); ++c)
        if (nr.node[c] >= 0) r.v[c] = values[static_cast<std::size_t>(nr.node[c])];
    return r;
}

std::vector<double> column(const std::vector<double>& table, index_t k, index_t m) {
    const std::size_t n = k > 0 ? table.size() / static_cast<std::size_t>(k) : 0;
    std::vector<double> out(n);
    for (std::size_t b = 0; b < n; ++b) out[b] = table[b * static_cast<std::size_t>(k) + m];
    return out;
}

Raster surface_elevation(const io::EnvelopeData& env, const NodeRaster& nr) {
    std::vector<double> z(env.position.size());
    for (std::size_t b = 0; b < z.size(); ++b) z[b] = env.position[b].z();
    return gather(nr, z);
}

Raster deposit_thickness(const io::EnvelopeData& env, const NodeRaster& nr) {
    const index_t k = env.material_count();
    std::vector<double> t(env.position.size(), 0.0);
    for (std::size_t b = 0; b < t.size(); ++b)
        for (index_t m = 0; m < k; ++m)
            if (env.water[static_cast<std::size_t>(m)] == 0) {
                const double v = env.flow_height[b * static_cast<std::size_t>(k) + m];
                if (std::isfinite(v)) t[b] += v;
            }
    return gather(nr, t);
}

Raster max_wave_height(const io::EnvelopeData& env, const NodeRaster& nr) {
    std::vector<double> w(env.position.size(), nan);
    if (std::isfinite(env.still_water_level))
        for (std::size_t b = 0; b < w.size(); ++b)
            if (env.wetted[b] != 0 && std::isfinite(env.max_surface_elevation[b]))
                w[b] = env.max_surface_elevation[b] - env.still_water_level;
    return gather(nr, w);
}

std::vector<Field> envelope_fields(const io::EnvelopeData& env, const NodeRaster& nr) {
    std::vector<Field> out;
    const index_t k = env.material_count();
    for (index_t m = 0; m < k; ++m) {
        const std::string& name = env.materials[static_cast<std::size_t>(m)];
        out.push_back({"max_flow_height_" + file_stem(name), "max flow height, " + name, "m", name,
                       gather(nr, column(env.max_flow_height, k, m)), false});
    }
    const bool water = std::any_of(env.water.begin(), env.water.end(), [](auto w) { return w; });
    if (water) {
        out.push_back({"max_surface_elevation", "max water-surface elevation", "m", "",
                       gather(nr, env.max_surface_elevation), true});
        out.push_back({"max_wave_height", "max wave height above still water", "m", "",
                       max_wave_height(env, nr), false});
    }
    out.push_back({"max_speed", "max speed", "m/s", "", gather(nr, env.max_speed), false});
    for (index_t m = 0; m < k; ++m) {
        const std::string& name = env.materials[static_cast<std::size_t>(m)];
        out.push_back({"arrival_time_" + file_stem(name), "first arrival time, " + name, "s", name,
                       gather(nr, column(env.arrival_time, k, m)), false});
    }
    out.push_back({"deposit_thickness", "final deposit thickness", "m", "",
                   deposit_thickness(env, nr), false});
    return out;
}

Raster wet_depth(const NodeRaster& nr, const std::vector<double>& surface, const Raster& ground) {
    const Grid& g = nr.grid;
    Raster wet{g, std::vector<double>(g.size(), nan)};
    const auto water_at = [&](index_t i, index_t j) {
        const index_t b = nr.node[g.index(i, j)];
        return b >= 0 ? surface[static_cast<std::size_t>(b)] : nan;
    };
    for (index_t j = 0; j < g.ny; ++j)
        for (index_t i = 0; i < g.nx; ++i) {
            const double z = ground.at(i, j);
            if (nr.node[g.index(i, j)] < 0 || !std::isfinite(z)) continue;
            const double w = water_at(i, j);
            if (std::isfinite(w)) {
                wet.at(i, j) = std::max(w - z, 0.0);
                continue;
            }
            // The water surface extended over the dry node: the least-squares plane through
            // the surface over the wetted nodes within 2 h (in x and y), or their mean where
            // they do not span a plane.
            Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
            Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
            double sum = 0;
            int count = 0;
            for (index_t dj = -2; dj <= 2; ++dj)
                for (index_t di = -2; di <= 2; ++di) {
                    const index_t a = i + di, c = j + dj;
                    if (a < 0 || c < 0 || a >= g.nx || c >= g.ny) continue;
                    const double v = water_at(a, c);
                    if (!std::isfinite(v)) continue;
                    const Eigen::Vector3d row(1, di, dj);
                    m += row * row.transpose();
                    rhs += row * v;
                    sum += v;
                    ++count;
                }
            double extended = count > 0 ? sum / count : nan;
            if (count >= 3) {
                const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
                if (lu.rank() == 3) extended = lu.solve(rhs)(0);
            }
            // A dry node: at least a millionth of h below the extended water surface.
            wet.at(i, j) = count > 0 ? std::min(extended - z, -1e-6 * g.h) : -g.h;
        }
    return wet;
}

RunupLines runup_lines(const io::EnvelopeData& env, const NodeRaster& nr, const Raster& ground) {
    const std::size_t n = env.position.size();
    std::vector<double> final_surface(n, nan);
    for (std::size_t b = 0; b < n; ++b)
        if (env.wetted[b] != 0)
            final_surface[b] = std::isfinite(env.max_surface_elevation[b])
                                   ? env.max_surface_elevation[b]
                                   : env.position[b].z();
    RunupLines out;
    if (nr.grid.size() == 0) return out;
    const Lines edge = contour_lines(wet_depth(nr, final_surface, ground), 0.0);
    out.shoreline = contour_lines(wet_depth(nr, env.initial_water_elevation, ground), 0.0);
    out.runup = lines_away_from(edge, out.shoreline, nr.grid.h);
    // The elevation of each vertex: the ground there (bilinear; at the edge of the data, the
    // mean of the cell's nodes that have a value).
    const Grid& g = nr.grid;
    for (Lines* lines : {&out.runup, &out.shoreline})
        for (Line& l : *lines)
            for (Point& p : l) {
                p.z = sample(ground, p.x, p.y);
                if (std::isfinite(p.z)) continue;
                const auto i = std::clamp<index_t>(
                    static_cast<index_t>(std::floor((p.x - g.x0) / g.h)), 0, g.nx - 1);
                const auto j = std::clamp<index_t>(
                    static_cast<index_t>(std::floor((p.y - g.y0) / g.h)), 0, g.ny - 1);
                double sum = 0;
                int count = 0;
                for (index_t dj = 0; dj <= 1; ++dj)
                    for (index_t di = 0; di <= 1; ++di)
                        if (i + di < g.nx && j + dj < g.ny &&
                            std::isfinite(ground.at(i + di, j + dj))) {
                            sum += ground.at(i + di, j + dj);
                            ++count;
                        }
                p.z = count > 0 ? sum / count : nan;
            }
    return out;
}

} // namespace frana::post
