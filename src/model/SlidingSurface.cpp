#include "model/SlidingSurface.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "core/PointGrid.hpp"
#include "model/surface_sampling.hpp"

namespace frana::model {

namespace {

[[noreturn]] void no_geometry(const SlidingSurface& s) {
    throw std::logic_error(s.name + ": the [gis] sliding surface has no geometry until the case "
                                    "is prepared (it must be replaced by its height field)");
}

// --- below / push_out --------------------------------------------------------------------------

bool below(const HeightFieldSurface& s, const Vec3& p, real tol) {
    return s.field->below(p, tol);
}

bool push_out(const HeightFieldSurface& s, Vec3& p, Vec3& v, real inset) {
    const HeightField& f = *s.field;
    if (!f.below(p, 0)) return false;
    // Along the normal from the point of the surface above p; in a narrow valley that may land
    // below the opposite slope, so repeat, and fall back to straight up if it still does.
    for (int pass = 0; pass < 4; ++pass) {
        const Vec3 n = f.normal(p.x(), p.y());
        p = Vec3(p.x(), p.y(), f.z(p.x(), p.y())) + inset * n;
        v -= std::min(v.dot(n), 0.0) * n;
        if (!f.below(p, 0)) return true;
    }
    const real zs = f.z(p.x(), p.y());
    if (std::isfinite(zs)) p.z() = zs + inset;
    return true;
}

// --- sampling ----------------------------------------------------------------------------------

/// The plane's lattice (Wall.cpp's plane sampling); each node gets its share of the lattice
/// cells around it: a whole cell inside, half a cell on an edge, a quarter at a corner.
index_t sample(const PlaneWall& w, real h, index_t id, ParticleCloud& cloud) {
    return plane_lattice(w, h, [&](const Vec3& position, real area) {
        NodeInit node;
        node.position = position;
        node.flags = NodeFlag::basal;
        node.normal = w.normal;
        node.boundary = id;
        node.area = area;
        cloud.add(node);
    });
}

/// One piece of a triangle's subdivision: its centroid and its exact share of the area.
struct SubPoint {
    Vec3 point;
    real area;
};

/// Splits triangle (a, b, c) by longest-edge bisection until no edge is longer than `size`.
/// A bisection halves the area exactly, so the pieces' areas are the triangle's area times
/// powers of two, which sum to it exactly; and it keeps the pieces well shaped even when the
/// triangle is a needle (the number of pieces goes with the area, not the longest edge squared).
template <typename Emit>
void subdivide(const Vec3& a, const Vec3& b, const Vec3& c, real area, real size, Emit&& emit) {
    struct Piece {
        Vec3 a, b, c;
        real area;
    };
    std::vector<Piece> stack{{a, b, c, area}};
    const real size2 = size * size;
    while (!stack.empty()) {
        const Piece t = stack.back();
        stack.pop_back();
        const real ab = (t.b - t.a).squaredNorm(), bc = (t.c - t.b).squaredNorm(),
                   ca = (t.a - t.c).squaredNorm();
        if (std::max({ab, bc, ca}) <= size2) {
            emit(SubPoint{(t.a + t.b + t.c) / 3, t.area});
            continue;
        }
        const real half = 0.5 * t.area;
        if (ab >= bc && ab >= ca) {
            const Vec3 m = 0.5 * (t.a + t.b);
            stack.push_back({t.a, m, t.c, half});
            stack.push_back({m, t.b, t.c, half});
        } else if (bc >= ca) {
            const Vec3 m = 0.5 * (t.b + t.c);
            stack.push_back({t.b, m, t.a, half});
            stack.push_back({m, t.c, t.a, half});
        } else {
            const Vec3 m = 0.5 * (t.c + t.a);
            stack.push_back({t.c, m, t.b, half});
            stack.push_back({m, t.a, t.b, half});
        }
    }
}

/// The nodes of sample_surface(). Tributary areas by a numerical Voronoi tessellation of the
/// surface: every triangle is cut into pieces of about h/8, and each piece's exact area goes to
/// the node nearest to its centroid (in space, which on a surface that does not fold back within
/// a spacing is the nearest along it), so the areas sum to the surface area. A node's normal is
/// the area-weighted mean of the face normals over its cell: the normal of the triangulation
/// around it, averaged over the region the node stands for, also on a crease or at the rim where
/// a single face or pseudo-normal would stand for only one side.
index_t sample(const MeshWall& w, real h, index_t id, ParticleCloud& cloud) {
    const TriangleSurface& s = *w.surface;
    const std::vector<SurfaceSample> nodes = sample_surface(s, h);
    if (nodes.empty()) return 0;
    // Nodes lie within about h of every surface point (sample_surface's fillers close the gaps
    // wider than 3h/4): a cell of 2h finds the nearest one, and the scan below is a fallback.
    const real reach = 2 * h;
    PointGrid grid(reach);
    for (std::size_t k = 0; k < nodes.size(); ++k)
        grid.insert(nodes[k].position, static_cast<index_t>(k));
    std::vector<real> area(nodes.size(), 0.0);
    std::vector<Vec3> normal(nodes.size(), Vec3::Zero());
    const auto nearest = [&](const Vec3& p) {
        index_t k = grid.nearest_within(p, reach);
        if (k != invalid_index) return static_cast<std::size_t>(k);
        std::size_t best = 0;
        for (std::size_t j = 1; j < nodes.size(); ++j)
            if ((nodes[j].position - p).squaredNorm() < (nodes[best].position - p).squaredNorm())
                best = j;
        return best;
    };
    const std::vector<Vec3>& x = s.vertices();
    for (index_t t = 0; t < s.size(); ++t) {
        const Tri& tri = s.triangles()[static_cast<std::size_t>(t)];
        const Vec3 &a = x[static_cast<std::size_t>(tri[0])],
                   &b = x[static_cast<std::size_t>(tri[1])],
                   &c = x[static_cast<std::size_t>(tri[2])];
        const real tri_area = 0.5 * (b - a).cross(c - a).norm();
        const Vec3& n = s.face_normal(t);
        subdivide(a, b, c, tri_area, h / 8, [&](const SubPoint& q) {
            const std::size_t k = nearest(q.point);
            area[k] += q.area;
            normal[k] += q.area * n;
        });
    }
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        NodeInit node;
        node.position = nodes[k].position;
        node.flags = NodeFlag::basal;
        const real norm = normal[k].norm();
        // A node whose cell is empty (two nodes at one point) keeps the pseudo-normal there.
        node.normal = norm > 0 ? Vec3(normal[k] / norm) : nodes[k].normal;
        node.boundary = id;
        node.area = area[k];
        cloud.add(node);
    }
    return static_cast<index_t>(nodes.size());
}

/// A node at every grid node with a value; each grid triangle (cells split along their
/// (i, j)-(i+1, j+1) diagonal, as HeightField::node_normal does) gives a third of its area to
/// each of its corners, so the areas sum to the area of the triangulated field.
index_t sample(const SlidingSurface& surface, const HeightFieldSurface& s, real h, index_t id,
               ParticleCloud& cloud) {
    const HeightField& f = *s.field;
    if (std::abs(f.spacing() / h - 1) > 0.5)
        throw std::invalid_argument(fmt::format(
            "{}: the height field's spacing {} m is too far from the node spacing h = {} m "
            "(expected a spacing in [0.5 h, 1.5 h]; resample the field at h)",
            surface.name, f.spacing(), h));
    const index_t nx = f.nx(), ny = f.ny();
    std::vector<real> area(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0.0);
    const auto at = [&](index_t i, index_t j) {
        return static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nx;
    };
    const auto share = [&](std::array<std::array<index_t, 2>, 3> c) {
        const Vec3 a = f.node_position(c[0][0], c[0][1]), b = f.node_position(c[1][0], c[1][1]),
                   d = f.node_position(c[2][0], c[2][1]);
        if (!a.allFinite() || !b.allFinite() || !d.allFinite()) return;
        const real third = 0.5 * (b - a).cross(d - a).norm() / 3;
        for (const auto& ij : c) area[at(ij[0], ij[1])] += third;
    };
    for (index_t j = 0; j + 1 < ny; ++j)
        for (index_t i = 0; i + 1 < nx; ++i) {
            share({{{i, j}, {i + 1, j}, {i + 1, j + 1}}});
            share({{{i, j}, {i + 1, j + 1}, {i, j + 1}}});
        }
    index_t added = 0;
    for (index_t j = 0; j < ny; ++j)
        for (index_t i = 0; i < nx; ++i) {
            const Vec3 p = f.node_position(i, j);
            const Vec3 n = f.node_normal(i, j);
            // A node with a value but no complete triangle around it bounds nothing.
            if (!p.allFinite() || !n.allFinite()) continue;
            NodeInit node;
            node.position = p;
            node.flags = NodeFlag::basal;
            node.normal = n;
            node.boundary = id;
            node.area = area[at(i, j)];
            cloud.add(node);
            ++added;
        }
    return added;
}

} // namespace

bool below(const SlidingSurface& surface, const Vec3& p, real tol) {
    return std::visit(
        [&](const auto& g) -> bool {
            using G = std::decay_t<decltype(g)>;
            if constexpr (std::is_same_v<G, GisSurface>)
                no_geometry(surface);
            else if constexpr (std::is_same_v<G, HeightFieldSurface>)
                return below(g, p, tol);
            else
                return in_solid(g, p, tol);
        },
        surface.geometry);
}

bool push_out(const SlidingSurface& surface, Vec3& p, Vec3& v, real inset) {
    return std::visit(
        [&](const auto& g) -> bool {
            using G = std::decay_t<decltype(g)>;
            if constexpr (std::is_same_v<G, GisSurface>)
                no_geometry(surface);
            else
                return push_out(g, p, v, inset);
        },
        surface.geometry);
}

index_t sample_sliding_surface(const SlidingSurface& surface, real h, index_t surface_id,
                               ParticleCloud& cloud) {
    return std::visit(
        [&](const auto& g) -> index_t {
            using G = std::decay_t<decltype(g)>;
            if constexpr (std::is_same_v<G, GisSurface>)
                no_geometry(surface);
            else if constexpr (std::is_same_v<G, HeightFieldSurface>)
                return sample(surface, g, h, surface_id, cloud);
            else
                return sample(g, h, surface_id, cloud);
        },
        surface.geometry);
}

} // namespace frana::model
