#include "model/seeding.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <variant>

#include <fmt/format.h>

#include "core/PointGrid.hpp"
#include "core/error.hpp"

namespace frana::model {

namespace {

int intervals(real length, real h) {
    return std::max(1, static_cast<int>(std::lround(length / h)));
}

/// A box of sides `size` along the unit axes `e` of some frame, from the corner `origin`: nodes
/// 0..n on each axis at spacing L/n, n = round(L/h) (at least one), so the lattice spans the box
/// exactly. The jittered lattice moves every node by up to jitter*h per axis, except along the
/// axes whose faces it lies on, so the block keeps its outline and volume.
void fill_box_lattice(const Vec3& origin, const std::array<Vec3, 3>& e, const Vec3& size,
                      const Block& block, real h, BlockPoints& out) {
    const std::array<int, 3> n{intervals(size.x(), h), intervals(size.y(), h),
                               intervals(size.z(), h)};
    const Vec3 step(size.x() / n[0], size.y() / n[1], size.z() / n[2]);
    const real cell_volume = step.prod();
    std::mt19937_64 rng(block.seed);
    std::uniform_real_distribution<real> unit(-1.0, 1.0);
    const bool jitter = block.lattice == Lattice::jittered && block.jitter > 0;
    for (int k = 0; k <= n[2]; ++k)
        for (int j = 0; j <= n[1]; ++j)
            for (int i = 0; i <= n[0]; ++i) {
                const std::array<int, 3> ijk{i, j, k};
                Vec3 p =
                    origin + (i * step.x()) * e[0] + (j * step.y()) * e[1] + (k * step.z()) * e[2];
                real v = cell_volume;
                for (int a = 0; a < 3; ++a) {
                    const bool on_face = ijk[a] == 0 || ijk[a] == n[a];
                    if (on_face) v *= 0.5;
                    if (jitter && !on_face) p += (block.jitter * step[a] * unit(rng)) * e[a];
                }
                out.position.push_back(p);
                out.volume.push_back(v);
            }
}

void fill_box(const Box& b, const Block& block, real h, BlockPoints& out) {
    fill_box_lattice(b.lo, {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()}, b.hi - b.lo, block, h,
                     out);
}

/// A layer: the box lattice in the layer's own frame (a, b along the plane, c up its normal).
/// A layer thinner than h still has its bottom and top faces; the bottom one lies on the
/// plane, where a sliding surface's nodes stand in for it at seeding.
void fill_layer(const Layer& l, const Block& block, real h, BlockPoints& out) {
    Vec3 t1, t2;
    tangent_frame(l.normal, t1, t2);
    fill_box_lattice(l.at(l.lo[0], l.lo[1], 0), {t1, t2, l.normal},
                     Vec3(l.hi[0] - l.lo[0], l.hi[1] - l.lo[1], l.thickness), block, h, out);
}

/// Points of a lattice at spacing h in the frame (origin, e1, e2, e3) that `inside` accepts.
template <typename Inside>
void fill_lattice(const Vec3& origin, const Vec3& e1, const Vec3& e2, const Vec3& e3,
                  const Vec3& half_extent, real h, Inside&& inside, BlockPoints& out) {
    const std::array<int, 3> n{static_cast<int>(std::ceil(half_extent.x() / h)),
                               static_cast<int>(std::ceil(half_extent.y() / h)),
                               static_cast<int>(std::ceil(half_extent.z() / h))};
    for (int k = -n[2]; k <= n[2]; ++k)
        for (int j = -n[1]; j <= n[1]; ++j)
            for (int i = -n[0]; i <= n[0]; ++i) {
                const Vec3 p = origin + h * (i * e1 + j * e2 + k * e3);
                if (inside(p)) {
                    out.position.push_back(p);
                    out.volume.push_back(h * h * h);
                }
            }
}

/// A sphere: a surface layer of nearly uniform points (golden-angle spiral) at spacing ~h, and
/// a cubic lattice inside that stays at least h/2 below the surface.
void fill_sphere(const Sphere& s, real h, BlockPoints& out) {
    const real area_per_point = std::sqrt(3.0) / 2.0 * h * h; // triangular packing
    const int m = std::max(4, static_cast<int>(std::lround(4 * std::numbers::pi * s.radius *
                                                           s.radius / area_per_point)));
    const real golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < m; ++i) {
        const real z = 1.0 - 2.0 * (i + 0.5) / m;
        const real r = std::sqrt(1.0 - z * z);
        const real t = golden * i;
        out.position.push_back(s.centre + s.radius * Vec3(r * std::cos(t), r * std::sin(t), z));
        out.volume.push_back(area_per_point * h / 2);
    }
    const real inner = s.radius - seeding_clearance * h;
    fill_lattice(
        s.centre, Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3::Constant(s.radius), h,
        [&](const Vec3& p) { return (p - s.centre).norm() < inner; }, out);
}

/// A cylinder: rings on the side at spacing ~h, concentric rings on both caps, and a lattice
/// aligned with the axis inside, at least h/2 from the surface.
void fill_cylinder(const Cylinder& c, real h, BlockPoints& out) {
    Vec3 t1, t2;
    tangent_frame(c.axis, t1, t2);
    const auto ring = [&](const Vec3& centre, real radius, real volume) {
        if (radius <= 0) {
            out.position.push_back(centre);
            out.volume.push_back(volume);
            return;
        }
        const int m = std::max(3, static_cast<int>(std::lround(2 * std::numbers::pi * radius / h)));
        for (int i = 0; i < m; ++i) {
            const real t = 2 * std::numbers::pi * i / m;
            out.position.push_back(centre + radius * (std::cos(t) * t1 + std::sin(t) * t2));
            out.volume.push_back(volume);
        }
    };
    const int nz = intervals(c.height, h), nr = intervals(c.radius, h);
    const real v = h * h * h / 2;
    for (int k = 0; k <= nz; ++k) ring(c.base + (c.height * k / nz) * c.axis, c.radius, v);
    for (int r = 0; r < nr; ++r) {
        ring(c.base, c.radius * r / nr, v);
        ring(c.base + c.height * c.axis, c.radius * r / nr, v);
    }
    const Vec3 mid = c.base + 0.5 * c.height * c.axis;
    const real gap = seeding_clearance * h;
    fill_lattice(
        mid, t1, t2, c.axis, Vec3(c.radius, c.radius, c.height / 2), h,
        [&](const Vec3& p) {
            const Vec3 d = p - c.base;
            const real s = d.dot(c.axis);
            return s > gap && s < c.height - gap && (d - s * c.axis).norm() < c.radius - gap;
        },
        out);
}

} // namespace

BlockPoints block_points(const Block& block, real h) {
    BlockPoints out;
    std::visit(
        [&](const auto& shape) {
            using S = std::decay_t<decltype(shape)>;
            if constexpr (std::is_same_v<S, Box>)
                fill_box(shape, block, h, out);
            else if constexpr (std::is_same_v<S, Sphere>)
                fill_sphere(shape, h, out);
            else if constexpr (std::is_same_v<S, Layer>)
                fill_layer(shape, block, h, out);
            else
                fill_cylinder(shape, h, out);
        },
        block.shape);
    return out;
}

Solids case_solids(const CaseSpec& spec) {
    std::vector<SlidingSurface> surfaces;
    for (const SlidingSurface& s : spec.basal)
        if (!std::holds_alternative<GisSurface>(s.geometry)) surfaces.push_back(s);
    // A centroid on a wall face is not inside the wall: allow a millionth of h.
    return {spec.walls, std::move(surfaces), 1e-6 * spec.numerics.spacing};
}

namespace {

struct WallArea {
    real operator()(const BoxWall& w) const {
        const Vec3 e = w.box.hi - w.box.lo;
        const real top = e.x() * e.y();
        return 2 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x()) - (w.open_top ? top : 0);
    }
    real operator()(const PlaneWall& w) const { return (w.hi[0] - w.lo[0]) * (w.hi[1] - w.lo[1]); }
    real operator()(const MeshWall& w) const { return w.surface->area(); }
    real operator()(const HeightFieldSurface& s) const {
        // Two triangles per grid cell; cells with a corner outside the field (NaN) add none.
        const HeightField& f = *s.field;
        const real d = f.spacing();
        real a = 0;
        for (index_t j = 0; j + 1 < f.ny(); ++j)
            for (index_t i = 0; i + 1 < f.nx(); ++i) {
                const Vec3 p00(0, 0, f.node(i, j)), p10(d, 0, f.node(i + 1, j)),
                    p01(0, d, f.node(i, j + 1)), p11(d, d, f.node(i + 1, j + 1));
                const real cell = 0.5 * ((p10 - p00).cross(p11 - p00).norm() +
                                         (p11 - p00).cross(p01 - p00).norm());
                if (std::isfinite(cell)) a += cell;
            }
        return a;
    }
    real operator()(const GisSurface&) const { return 0; }
};

} // namespace

NodeDemand node_demand(const CaseSpec& spec) {
    NodeDemand d;
    for (const Wall& w : spec.walls) d.area += std::visit(WallArea{}, w.geometry);
    for (const SlidingSurface& s : spec.basal) d.area += std::visit(WallArea{}, s.geometry);
    for (const Block& b : spec.blocks) d.volume += volume(b.shape);
    return d;
}

std::string spacing_key(const CaseSpec& spec) {
    for (const Resolution& r : spec.resolutions)
        if (r.name == spec.resolution && r.spacing)
            return fmt::format("resolution.{}.spacing", r.name);
    return spec.gis ? "gis.spacing" : "numerics.spacing";
}

ParticleCloud seed_particles(const CaseSpec& spec) {
    const real h = spec.numerics.spacing;
    check_memory_budget(node_demand(spec), h, spec.file.string(), spacing_key(spec));
    ParticleCloud cloud;
    const Solids solids = case_solids(spec);
    const real tol = solids.tolerance();
    const real clearance = seeding_clearance * h;
    const auto is_mesh = [](const Wall& w) { return std::holds_alternative<MeshWall>(w.geometry); };
    const auto has_geometry = [](const SlidingSurface& s) {
        return !std::holds_alternative<GisSurface>(s.geometry);
    };
    /// True if p is below one of the first `count` sliding surfaces.
    const auto below_surface = [&](const Vec3& p, std::size_t count) {
        for (std::size_t s = 0; s < count; ++s)
            if (has_geometry(spec.basal[s]) && below(spec.basal[s], p, tol)) return true;
        return false;
    };
    PointGrid grid(h);
    const auto take = [&](const ParticleCloud& nodes, index_t i) {
        NodeInit node;
        node.position = nodes.position()[i];
        node.flags = nodes.flags()[i];
        node.normal = nodes.normal()[i];
        node.boundary = nodes.boundary()[i];
        node.area = nodes.area()[i];
        grid.insert(node.position, cloud.add(node));
    };
    // Box and plane walls first, in the order of the file; where two meet (a lid on a side
    // wall), the later one leaves out the nodes of the common edge that the earlier one has.
    for (std::size_t w = 0; w < spec.walls.size(); ++w) {
        if (is_mesh(spec.walls[w])) continue;
        ParticleCloud nodes;
        sample_wall(spec.walls[w], h, static_cast<index_t>(w), nodes);
        for (index_t i = 0; i < nodes.size(); ++i)
            if (!grid.any_within(nodes.position()[i], clearance)) take(nodes, i);
    }
    // Sliding surfaces next, each giving way to the walls and to the surfaces before it: no node
    // inside a wall, below an earlier surface, or within the clearance of a node already placed
    // (a ramp meeting a floor has one row of nodes along their common edge).
    for (std::size_t s = 0; s < spec.basal.size(); ++s) {
        if (!has_geometry(spec.basal[s])) continue;
        ParticleCloud nodes;
        try {
            sample_sliding_surface(spec.basal[s], h, static_cast<index_t>(s), nodes);
        } catch (const std::invalid_argument& e) { // a height field far from the spacing
            throw InputError(fmt::format("{}: {}", spec.file.string(), e.what()));
        }
        for (index_t i = 0; i < nodes.size(); ++i) {
            const Vec3& p = nodes.position()[i];
            const bool in_wall = std::any_of(spec.walls.begin(), spec.walls.end(),
                                             [&](const Wall& w) { return in_solid(w, p, tol); });
            if (in_wall || below_surface(p, s) || grid.any_within(p, clearance)) continue;
            take(nodes, i);
        }
    }
    // Mesh walls come last and give way to the others: no node inside another wall's solid,
    // below a sliding surface or within the clearance of a node already placed (an obstacle
    // standing on a tank's floor).
    for (std::size_t w = 0; w < spec.walls.size(); ++w) {
        if (!is_mesh(spec.walls[w])) continue;
        ParticleCloud nodes;
        sample_wall(spec.walls[w], h, static_cast<index_t>(w), nodes);
        for (index_t i = 0; i < nodes.size(); ++i) {
            const Vec3& p = nodes.position()[i];
            bool inside_other = false;
            for (std::size_t o = 0; o < spec.walls.size() && !inside_other; ++o)
                inside_other = o != w && in_solid(spec.walls[o], p, tol);
            if (inside_other || below_surface(p, spec.basal.size()) ||
                grid.any_within(p, clearance))
                continue;
            take(nodes, i);
        }
    }

    for (std::size_t b = 0; b < spec.blocks.size(); ++b) {
        const Block& block = spec.blocks[b];
        const BlockPoints pts = block_points(block, h);
        index_t added = 0;
        for (std::size_t k = 0; k < pts.position.size(); ++k) {
            const Vec3& p = pts.position[k];
            if (!p.allFinite()) continue;
            if (solids.contains(p) || grid.any_within(p, clearance)) continue;
            const bool in_earlier = std::any_of(
                spec.blocks.begin(), spec.blocks.begin() + static_cast<std::ptrdiff_t>(b),
                [&](const Block& e) { return contains(e.shape, p, -clearance); });
            if (in_earlier) continue;
            NodeInit node;
            node.position = p;
            node.velocity = block.velocity;
            node.material = block.material;
            node.volume = pts.volume[k];
            grid.insert(p, cloud.add(node));
            ++added;
        }
        if (added == 0)
            throw_input_error(
                spec.file.string(), fmt::format("block[{}]", b + 1),
                "has no particle left after clipping by walls, sliding surfaces and "
                "earlier blocks",
                "a block that overlaps the fluid region above the walls and surfaces");
    }
    return cloud;
}

} // namespace frana::model
