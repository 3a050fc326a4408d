#include "model/HeightField.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace frana::model {

namespace {
constexpr real nan = std::numeric_limits<real>::quiet_NaN();
}

HeightField::HeightField(real x0, real y0, real spacing, index_t nx, index_t ny,
                         std::vector<real> z)
    : x0_(x0), y0_(y0), h_(spacing), nx_(nx), ny_(ny), z_(std::move(z)) {
    if (!(spacing > 0) || nx < 2 || ny < 2 ||
        z_.size() != static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny))
        throw std::invalid_argument("HeightField: needs spacing > 0, at least 2 x 2 nodes and "
                                    "nx * ny values");
}

bool HeightField::covers(real x, real y) const {
    const real u = (x - x0_) / h_, v = (y - y0_) / h_;
    return u >= 0 && v >= 0 && u <= nx_ - 1 && v <= ny_ - 1;
}

HeightField::Cell HeightField::locate(real x, real y) const {
    const real u = (x - x0_) / h_, v = (y - y0_) / h_;
    const auto i = std::clamp(static_cast<index_t>(std::floor(u)), index_t{0}, nx_ - 2);
    const auto j = std::clamp(static_cast<index_t>(std::floor(v)), index_t{0}, ny_ - 2);
    return {i, j, u - i, v - j};
}

real HeightField::z(real x, real y) const {
    if (!covers(x, y)) return nan;
    const Cell c = locate(x, y);
    const real z00 = node(c.i, c.j), z10 = node(c.i + 1, c.j);
    const real z01 = node(c.i, c.j + 1), z11 = node(c.i + 1, c.j + 1);
    return (1 - c.t) * ((1 - c.s) * z00 + c.s * z10) + c.t * ((1 - c.s) * z01 + c.s * z11);
}

Vec3 HeightField::normal(real x, real y) const {
    if (!covers(x, y)) return Vec3::Constant(nan);
    const Cell c = locate(x, y);
    const real z00 = node(c.i, c.j), z10 = node(c.i + 1, c.j);
    const real z01 = node(c.i, c.j + 1), z11 = node(c.i + 1, c.j + 1);
    const real dzdx = ((1 - c.t) * (z10 - z00) + c.t * (z11 - z01)) / h_;
    const real dzdy = ((1 - c.s) * (z01 - z00) + c.s * (z11 - z10)) / h_;
    return Vec3(-dzdx, -dzdy, 1).normalized();
}

bool HeightField::below(const Vec3& p, real tol) const {
    const real zs = z(p.x(), p.y());
    return std::isfinite(zs) && p.z() < zs - tol;
}

Vec3 HeightField::node_normal(index_t i, index_t j) const {
    // The six triangles around an interior node of a grid split along the (i,j)-(i+1,j+1)
    // diagonals, as pairs of neighbour offsets in counter-clockwise order.
    static constexpr int ring[6][2][2] = {{{1, 0}, {1, 1}},    {{1, 1}, {0, 1}},
                                          {{0, 1}, {-1, 0}},   {{-1, 0}, {-1, -1}},
                                          {{-1, -1}, {0, -1}}, {{0, -1}, {1, 0}}};
    const Vec3 p = node_position(i, j);
    Vec3 sum = Vec3::Zero();
    for (const auto& tri : ring) {
        const index_t ia = i + tri[0][0], ja = j + tri[0][1];
        const index_t ib = i + tri[1][0], jb = j + tri[1][1];
        if (std::min({ia, ib}) < 0 || std::max({ia, ib}) >= nx_ || std::min({ja, jb}) < 0 ||
            std::max({ja, jb}) >= ny_)
            continue;
        const Vec3 a = node_position(ia, ja), b = node_position(ib, jb);
        if (!a.allFinite() || !b.allFinite() || !p.allFinite()) continue;
        sum += 0.5 * (a - p).cross(b - p);
    }
    const real norm = sum.norm();
    return norm > 0 ? Vec3(sum / norm) : Vec3::Constant(nan);
}

} // namespace frana::model
