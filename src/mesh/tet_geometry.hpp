#pragma once
// Geometry of one tetrahedron: pure functions of its four vertices.
#include <cmath>
#include <limits>

#include "core/types.hpp"

namespace frana::mesh {

/// Signed volume, positive when (a, b, c, d) is positively oriented.
[[nodiscard]] inline real signed_volume(const Vec3& a, const Vec3& b, const Vec3& c,
                                        const Vec3& d) {
    return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

/// Rate of change of the signed volume when the vertices move with velocities va..vd: the
/// derivative of signed_volume, V times the divergence of the linear velocity field.
[[nodiscard]] inline real volume_rate(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                                      const Vec3& va, const Vec3& vb, const Vec3& vc,
                                      const Vec3& vd) {
    const Vec3 u = b - a, v = c - a, w = d - a;
    return ((vb - va).dot(v.cross(w)) + u.dot((vc - va).cross(w)) + u.dot(v.cross(vd - va))) /
           6.0;
}

/// Radius of the circumscribed sphere; +infinity for a flat tet.
[[nodiscard]] inline real circumradius(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 u = b - a, v = c - a, w = d - a;
    const real det = 2.0 * u.dot(v.cross(w));
    if (det == 0) return std::numeric_limits<real>::infinity();
    const Vec3 centre = (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) +
                         w.squaredNorm() * u.cross(v)) /
                        det;
    return centre.norm();
}

/// Squared lengths of the six edges, in the order 01 02 03 12 13 23.
[[nodiscard]] inline std::array<real, 6> squared_edges(const Vec3& a, const Vec3& b, const Vec3& c,
                                                       const Vec3& d) {
    return {(b - a).squaredNorm(), (c - a).squaredNorm(), (d - a).squaredNorm(),
            (c - b).squaredNorm(), (d - b).squaredNorm(), (d - c).squaredNorm()};
}

/// Mean-ratio shape quality: 12 (3|V|)^(2/3) / sum of squared edges. 1 for the regular tet,
/// tending to 0 as it flattens; negative (same magnitude) when the tet is inverted.
[[nodiscard]] inline real mean_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const real v = signed_volume(a, b, c, d);
    const auto e = squared_edges(a, b, c, d);
    const real sum = e[0] + e[1] + e[2] + e[3] + e[4] + e[5];
    if (sum == 0) return 0;
    const real q = 12.0 * std::cbrt(9.0 * v * v) / sum;
    return v < 0 ? -q : q;
}

/// The vertices (local 0..3) of the face opposite vertex i, ordered so that its normal points
/// out of a positively oriented tet.
inline constexpr std::array<std::array<int, 3>, 4> outward_face = {
    {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

/// Local vertex pairs of the six edges, in the order of squared_edges().
inline constexpr std::array<std::array<int, 2>, 6> tet_edges = {
    {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

} // namespace frana::mesh
