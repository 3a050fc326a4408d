#include "sim/Envelope.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>

#include "core/Stopwatch.hpp"
#include "core/log.hpp"
#include "core/parallel.hpp"
#include "frana/version.hpp"

namespace frana::sim {

namespace {

constexpr real nan = std::numeric_limits<real>::quiet_NaN();
constexpr real inf = std::numeric_limits<real>::infinity();

/// A grid node must be this close to a basal node, in units of the grid spacing.
constexpr real grid_tolerance = 1e-6;

/// floor((v - x0) / cell) clamped to [0, n - 1], in the same arithmetic for rows and tets so
/// that a row inside a tet's box is in one of the cells the box overlaps.
index_t cell_of(real v, real x0, real cell, index_t n) {
    const real c = std::floor((v - x0) / cell);
    if (!(c > 0)) return 0; // NaN included
    if (c >= static_cast<real>(n - 1)) return n - 1;
    return static_cast<index_t>(c);
}

/// What the line test needs of a tet's faces, computed once per tet and step.
struct TetFaces {
    /// The vertices of the face opposite vertex f, in the order of their node indices: the
    /// tets on both sides of a face then compute the same plane, bit for bit, and their pieces
    /// of a line meet exactly.
    std::array<std::array<index_t, 3>, 4> vertex;
    std::array<Vec3, 4> normal;
    std::array<real, 4> inside; ///< the tet is where normal . (p - vertex 0) has this sign
    std::array<bool, 4> vertical;
};

void sort3(std::array<index_t, 3>& v) {
    if (v[0] > v[1]) std::swap(v[0], v[1]);
    if (v[1] > v[2]) std::swap(v[1], v[2]);
    if (v[0] > v[1]) std::swap(v[0], v[1]);
}

void prepare(std::span<const Vec3> x, const Tet& tet, TetFaces& t) {
    for (std::size_t f = 0; f < 4; ++f) {
        std::array<index_t, 3>& v = t.vertex[f];
        std::size_t n = 0;
        for (std::size_t k = 0; k < 4; ++k)
            if (k != f) v[n++] = tet[k];
        sort3(v);
        const Vec3 &a = x[v[0]], &b = x[v[1]], &c = x[v[2]];
        t.normal[f] = (b - a).cross(c - a);
        t.inside[f] = t.normal[f].dot(x[tet[f]] - a);
        // Vertical: no z-component, or two vertices one above the other (their normal's z is
        // then zero in exact arithmetic, but a fused multiply-add may leave a rounding error).
        const auto above = [](const Vec3& p, const Vec3& q) {
            return p.x() == q.x() && p.y() == q.y();
        };
        t.vertical[f] = t.normal[f].z() == 0 || above(a, b) || above(a, c) || above(b, c);
    }
}

bool chord(std::span<const Vec3> x, const TetFaces& t, real qx, real qy, real& lo, real& hi) {
    lo = -inf;
    hi = inf;
    for (std::size_t f = 0; f < 4; ++f) {
        const std::array<index_t, 3>& v = t.vertex[f];
        const Vec3& normal = t.normal[f];
        // The plane through the face vertex nearest the line (the first in index order on a
        // tie: still a choice of the face alone): a line through a vertex, as a lattice node
        // straight above the basal node, then gives g = 0 exactly there.
        const Vec3* r = &x[v[0]];
        real nearest = std::abs(qx - r->x()) + std::abs(qy - r->y());
        for (std::size_t k = 1; k < 3; ++k) {
            const Vec3& c = x[v[k]];
            const real d = std::abs(qx - c.x()) + std::abs(qy - c.y());
            if (d < nearest) {
                nearest = d;
                r = &c;
            }
        }
        const real g = normal.x() * (qx - r->x()) + normal.y() * (qy - r->y());
        if (t.vertical[f]) {
            // The line is on one side of a vertical face for every z. On the face itself, the
            // side of the line moved to (qx + d, qy + d^2), d -> 0+.
            const real s = g != 0 ? g : normal.x() != 0 ? normal.x() : normal.y();
            if (!(s * t.inside[f] > 0)) return false;
            continue;
        }
        // normal . (p - r) = normal.z (z - zf) on the line.
        const real zf = r->z() - g / normal.z();
        if (t.inside[f] * normal.z() > 0)
            lo = std::max(lo, zf);
        else
            hi = std::min(hi, zf);
    }
    return lo < hi;
}

/// False only if (qx, qy) is clearly outside the shadow of the tet with vertices p (xy):
/// outside each of the four triangles of three of them, whose union is the shadow. Near an edge
/// it answers true and leaves the decision to the exact clipping.
bool may_cover(const std::array<std::array<real, 2>, 4>& p, real qx, real qy) {
    std::array<std::array<real, 2>, 4> d{};
    for (std::size_t i = 0; i < 4; ++i) d[i] = {p[i][0] - qx, p[i][1] - qy};
    // orient(a, b, q) of each pair, with q at the origin.
    const auto o = [&](std::size_t i, std::size_t j) {
        return d[i][0] * d[j][1] - d[i][1] * d[j][0];
    };
    constexpr std::array<std::array<std::size_t, 3>, 4> triangles{
        {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}};
    for (const auto& t : triangles) {
        const real a = o(t[0], t[1]), b = o(t[1], t[2]), c = o(t[2], t[0]);
        const real tol = 1e-9 * (std::abs(a) + std::abs(b) + std::abs(c));
        if ((a >= -tol && b >= -tol && c >= -tol) || (a <= tol && b <= tol && c <= tol))
            return true;
    }
    return false;
}

} // namespace

bool vertical_chord(std::span<const Vec3> x, const Tet& tet, real qx, real qy, real& lo, real& hi) {
    TetFaces t;
    prepare(x, tet, t);
    return chord(x, t, qx, qy, lo, hi);
}

Envelope::Envelope(const model::ParticleCloud& cloud, const model::MaterialTable& materials,
                   EnvelopeOptions options) {
    if (!(options.spacing > 0))
        throw std::invalid_argument(
            fmt::format("envelope: spacing {} m is not positive", options.spacing));
    const real h = options.spacing;
    k_ = materials.size();
    io::EnvelopeData& d = data_;
    d.case_name = std::move(options.case_name);
    d.frana_version = version_string;
    d.crs_wkt = std::move(options.crs_wkt);
    d.origin = options.origin;
    d.spacing = h;
    d.arrival_threshold = 0.1 * h;
    for (const model::Material& m : materials) {
        d.materials.push_back(m.name);
        d.water.push_back(m.water ? 1 : 0);
        water_.push_back(m.water ? 1 : 0);
        has_water_ = has_water_ || m.water;
    }
    given_still_water_ = options.still_water_level.has_value();
    d.still_water_level =
        has_water_ && options.still_water_level ? *options.still_water_level : nan;
    epsilon_ = 1e-9 * h;

    for (index_t i = 0; i < cloud.size(); ++i) {
        if (!cloud.has(i, model::NodeFlag::basal)) continue;
        node_.push_back(i);
        d.position.push_back(cloud.position()[i]);
        d.normal.push_back(cloud.normal()[i]);
        d.area.push_back(cloud.area()[i]);
        d.surface.push_back(static_cast<std::int32_t>(cloud.boundary()[i]));
    }
    const auto n = static_cast<std::size_t>(rows());
    const auto nk = n * static_cast<std::size_t>(k_);
    d.initial_water_elevation.assign(n, nan);
    d.max_flow_height.assign(nk, 0);
    d.flow_height.assign(nk, 0);
    d.max_surface_elevation.assign(n, nan);
    d.max_speed.assign(n, 0);
    d.arrival_time.assign(nk, nan);
    d.wetted.assign(n, 0);

    if (options.grid != nullptr && n > 0) place_on_grid(*options.grid);
    bin_rows();
}

void Envelope::place_on_grid(const model::HeightField& f) {
    io::EnvelopeData& d = data_;
    const auto n = static_cast<std::size_t>(rows());
    io::EnvelopeGrid g{f.nx(), f.ny(), f.x0(), f.y0(), f.spacing(), {}};
    bool on_grid = true;
    for (std::size_t b = 0; b < n && on_grid; ++b) {
        const real s = (d.position[b].x() - g.x0) / g.spacing;
        const real t = (d.position[b].y() - g.y0) / g.spacing;
        const auto i = static_cast<std::int64_t>(std::llround(s));
        const auto j = static_cast<std::int64_t>(std::llround(t));
        on_grid = std::abs(s - static_cast<real>(i)) <= grid_tolerance &&
                  std::abs(t - static_cast<real>(j)) <= grid_tolerance && i >= 0 && i < g.nx &&
                  j >= 0 && j < g.ny;
        g.ij.push_back({i, j});
    }
    if (on_grid)
        d.grid = std::move(g);
    else
        log::warn("envelope: basal node {} at ({:.6g}, {:.6g}) is not on a node of the "
                  "{} x {} grid; envelope.h5 has no /grid",
                  g.ij.size() - 1, d.position[g.ij.size() - 1].x(), d.position[g.ij.size() - 1].y(),
                  g.nx, g.ny);
}

// The rows in cells of about h over their plan extent (larger if that would make many
// more cells than rows: a sparse surface over a wide area).
void Envelope::bin_rows() {
    const io::EnvelopeData& d = data_;
    const auto n = static_cast<std::size_t>(rows());
    if (n == 0) return;
    const real h = d.spacing;
    real x0 = inf, y0 = inf, x1 = -inf, y1 = -inf;
    for (const Vec3& p : d.position) {
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
    }
    real cell = h;
    const real max_cells = 4.0 * static_cast<real>(n) + 4096;
    const auto cells_of = [&](real c) {
        return (std::floor((x1 - x0) / c) + 1) * (std::floor((y1 - y0) / c) + 1);
    };
    while (cells_of(cell) > max_cells) cell *= 1.5;
    grid_x0_ = x0;
    grid_y0_ = y0;
    grid_cell_ = cell;
    grid_nx_ = static_cast<index_t>(std::floor((x1 - x0) / cell)) + 1;
    grid_ny_ = static_cast<index_t>(std::floor((y1 - y0) / cell)) + 1;
    const auto cells = static_cast<std::size_t>(grid_nx_) * static_cast<std::size_t>(grid_ny_);
    std::vector<index_t> cell_of_row(n);
    cell_start_.assign(cells + 1, 0);
    for (std::size_t b = 0; b < n; ++b) {
        cell_of_row[b] = cell_of(d.position[b].x(), x0, cell, grid_nx_) +
                         grid_nx_ * cell_of(d.position[b].y(), y0, cell, grid_ny_);
        ++cell_start_[static_cast<std::size_t>(cell_of_row[b]) + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_rows_.resize(n);
    std::vector<index_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t b = 0; b < n; ++b)
        cell_rows_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_row[b])]++)] =
            static_cast<index_t>(b);
}

void Envelope::find_pieces(const model::ParticleCloud& cloud, const mesh::TetMesh& mesh) {
    const auto x = cloud.position();
    const auto v = cloud.velocity();
    const auto material = cloud.material();
    const auto flags = cloud.flags();
    const auto& rows = data_.position;
    const real xr = grid_x0_ + grid_cell_ * static_cast<real>(grid_nx_);
    const real yr = grid_y0_ + grid_cell_ * static_cast<real>(grid_ny_);
    // Each kept tet tests the rows under its xy bounding box; the pieces found go to
    // per-thread lists, then by row.
    tbb::enumerable_thread_specific<std::vector<Piece>> found;
    tbb::parallel_for(
        tbb::blocked_range<index_t>(0, mesh.kept_count(), 2048),
        [&](const tbb::blocked_range<index_t>& range) {
            std::vector<Piece>& out = found.local();
            TetFaces faces;
            for (index_t k = range.begin(); k != range.end(); ++k) {
                const Tet& t = mesh.kept_tet(k);
                std::array<std::array<real, 2>, 4> shadow{};
                real x0 = inf, x1 = -inf, y0 = inf, y1 = -inf;
                for (std::size_t c = 0; c < 4; ++c) {
                    const Vec3& p = x[t[c]];
                    shadow[c] = {p.x(), p.y()};
                    x0 = std::min(x0, p.x());
                    x1 = std::max(x1, p.x());
                    y0 = std::min(y0, p.y());
                    y1 = std::max(y1, p.y());
                }
                if (x1 < grid_x0_ || y1 < grid_y0_ || x0 > xr || y0 > yr || !(x0 <= x1 && y0 <= y1))
                    continue;
                const index_t i0 = cell_of(x0, grid_x0_, grid_cell_, grid_nx_);
                const index_t i1 = cell_of(x1, grid_x0_, grid_cell_, grid_nx_);
                const index_t j0 = cell_of(y0, grid_y0_, grid_cell_, grid_ny_);
                const index_t j1 = cell_of(y1, grid_y0_, grid_cell_, grid_ny_);
                bool prepared = false, described = false;
                std::array<index_t, 4> materials{};
                real speed2 = 0;
                for (index_t j = j0; j <= j1; ++j)
                    for (index_t i = i0; i <= i1; ++i) {
                        const auto c = static_cast<std::size_t>(i + grid_nx_ * j);
                        for (index_t e = cell_start_[c]; e < cell_start_[c + 1]; ++e) {
                            const index_t b = cell_rows_[static_cast<std::size_t>(e)];
                            const Vec3& p = rows[static_cast<std::size_t>(b)];
                            if (p.x() < x0 || p.x() > x1 || p.y() < y0 || p.y() > y1 ||
                                !may_cover(shadow, p.x(), p.y()))
                                continue;
                            if (!prepared) {
                                prepare(x, t, faces);
                                prepared = true;
                            }
                            real lo = 0, hi = 0;
                            if (!chord(x, faces, p.x(), p.y(), lo, hi)) continue;
                            if (!(hi > p.z() + epsilon_)) continue;
                            if (!described) {
                                for (std::size_t q = 0; q < 4; ++q) {
                                    const index_t n = t[q];
                                    const bool moving = !model::is_fixed(flags[n]);
                                    materials[q] = moving ? material[n] : invalid_index;
                                    if (moving) speed2 = std::max(speed2, v[n].squaredNorm());
                                }
                                described = true;
                            }
                            out.push_back({b, k, std::max(lo, p.z()), hi, materials, speed2});
                        }
                    }
            }
        });

    std::vector<std::vector<Piece>> lists;
    for (auto& list : found) lists.push_back(std::move(list));
    group_by_row(lists);
}

// By row, and within a row in tet order: the sums over a row's pieces then do not depend on how
// the tets were shared among the threads.
void Envelope::group_by_row(const std::vector<std::vector<Piece>>& found) {
    const auto n = static_cast<std::size_t>(rows());
    piece_start_.assign(n + 1, 0);
    std::size_t total = 0;
    for (const auto& list : found) {
        total += list.size();
        for (const Piece& piece : list) ++piece_start_[static_cast<std::size_t>(piece.row) + 1];
    }
    for (std::size_t b = 0; b < n; ++b) piece_start_[b + 1] += piece_start_[b];
    pieces_.resize(total);
    std::vector<index_t> fill(piece_start_.begin(), piece_start_.end() - 1);
    for (const auto& list : found)
        for (const Piece& piece : list)
            pieces_[static_cast<std::size_t>(fill[static_cast<std::size_t>(piece.row)]++)] = piece;
    parallel_for(
        static_cast<index_t>(n),
        [&](index_t b) {
            const auto first = pieces_.begin() + piece_start_[static_cast<std::size_t>(b)];
            const auto last = pieces_.begin() + piece_start_[static_cast<std::size_t>(b) + 1];
            std::sort(first, last, [](const Piece& p, const Piece& q) { return p.kept < q.kept; });
        },
        1024);
}

bool Envelope::rows_match(const model::ParticleCloud& cloud) const {
    for (std::size_t b = 0; b < node_.size(); ++b) {
        const index_t i = node_[b];
        if (i < 0 || i >= cloud.size() || !cloud.has(i, model::NodeFlag::basal) ||
            cloud.position()[i] != data_.position[b])
            return false;
    }
    return true;
}

void Envelope::remap(std::span<const index_t> old_to_new) {
    for (std::size_t b = 0; b < node_.size(); ++b) {
        const index_t i = node_[b];
        const index_t j = i >= 0 && static_cast<std::size_t>(i) < old_to_new.size()
                              ? old_to_new[static_cast<std::size_t>(i)]
                              : invalid_index;
        if (j == invalid_index)
            throw std::logic_error(
                fmt::format("envelope: basal node {} (row {}) was removed", i, b));
        node_[b] = j;
    }
}

void Envelope::reindex(const model::ParticleCloud& cloud) {
    std::vector<index_t> found;
    found.reserve(node_.size());
    for (index_t i = 0; i < cloud.size(); ++i)
        if (cloud.has(i, model::NodeFlag::basal)) found.push_back(i);
    if (found.size() != node_.size())
        throw std::logic_error(fmt::format(
            "envelope: the cloud has {} basal nodes, the envelope {}", found.size(), node_.size()));
    for (std::size_t b = 0; b < found.size(); ++b)
        if (cloud.position()[found[b]] != data_.position[b])
            throw std::logic_error(
                fmt::format("envelope: basal node {} of the cloud is not at the position of row {}",
                            found[b], b));
    node_ = std::move(found);
}

void Envelope::update(real time, const model::ParticleCloud& cloud, const mesh::TetMesh& mesh) {
    const Stopwatch clock;
    if (!rows_match(cloud)) reindex(cloud);
    io::EnvelopeData& d = data_;
    d.time = time;
    const bool first = !started_;
    started_ = true;
    if (empty()) return;
    find_pieces(cloud, mesh);

    const auto k = static_cast<std::size_t>(k_);
    const real threshold = d.arrival_threshold;
    parallel_for(
        rows(),
        [&](index_t row) {
            const auto b = static_cast<std::size_t>(row);
            real* height = d.flow_height.data() + b * k;
            std::fill(height, height + k, 0.0);
            real surface = -inf, speed2 = 0, water = 0;
            for (index_t e = piece_start_[b]; e < piece_start_[b + 1]; ++e) {
                const Piece& piece = pieces_[static_cast<std::size_t>(e)];
                int moving = 0, wet = 0;
                for (index_t m : piece.material)
                    if (m != invalid_index) {
                        ++moving;
                        if (m >= 0 && m < k_ && water_[static_cast<std::size_t>(m)] != 0) ++wet;
                    }
                if (moving == 0) continue;
                speed2 = std::max(speed2, piece.speed2);
                const real share = (piece.hi - piece.lo) / moving;
                for (index_t m : piece.material)
                    if (m >= 0 && m < k_) height[m] += share;
                if (wet > 0) {
                    surface = std::max(surface, piece.hi);
                    water += share * wet;
                }
            }
            for (std::size_t m = 0; m < k; ++m) {
                real& top = d.max_flow_height[b * k + m];
                top = std::max(top, height[m]);
                real& arrival = d.arrival_time[b * k + m];
                if (std::isnan(arrival) && height[m] > threshold) arrival = time;
            }
            if (surface > -inf) {
                real& top = d.max_surface_elevation[b];
                top = std::isnan(top) ? surface : std::max(top, surface);
            }
            if (water > 0) d.wetted[b] = 1;
            d.max_speed[b] = std::max(d.max_speed[b], std::sqrt(speed2));
            if (first) d.initial_water_elevation[b] = surface > -inf ? surface : nan;
        },
        256);

    if (first && !given_still_water_ && has_water_) {
        real level = nan;
        for (real z : d.initial_water_elevation)
            if (!std::isnan(z)) level = std::isnan(level) ? z : std::max(level, z);
        d.still_water_level = level;
    }
    ++timings_.updates;
    timings_.seconds += clock.seconds();
}

EnvelopeState Envelope::state() const {
    const io::EnvelopeData& d = data_;
    return {started_,          d.time,        d.still_water_level,     d.initial_water_elevation,
            d.max_flow_height, d.flow_height, d.max_surface_elevation, d.max_speed,
            d.arrival_time,    d.wetted};
}

void Envelope::restore(const EnvelopeState& s) {
    const auto n = static_cast<std::size_t>(rows());
    const std::size_t nk = n * static_cast<std::size_t>(k_);
    const auto check = [&](const char* name, std::size_t size, std::size_t expected) {
        if (size != expected)
            throw std::invalid_argument(
                fmt::format("envelope state: {} has {} values, expected {} ({} basal nodes, {} "
                            "materials)",
                            name, size, expected, n, k_));
    };
    check("initial_water_elevation", s.initial_water_elevation.size(), n);
    check("max_flow_height", s.max_flow_height.size(), nk);
    check("flow_height", s.flow_height.size(), nk);
    check("max_surface_elevation", s.max_surface_elevation.size(), n);
    check("max_speed", s.max_speed.size(), n);
    check("arrival_time", s.arrival_time.size(), nk);
    check("wetted", s.wetted.size(), n);
    io::EnvelopeData& d = data_;
    started_ = s.started;
    d.time = s.time;
    d.still_water_level = s.still_water_level;
    d.initial_water_elevation = s.initial_water_elevation;
    d.max_flow_height = s.max_flow_height;
    d.flow_height = s.flow_height;
    d.max_surface_elevation = s.max_surface_elevation;
    d.max_speed = s.max_speed;
    d.arrival_time = s.arrival_time;
    d.wetted = s.wetted;
}

} // namespace frana::sim
