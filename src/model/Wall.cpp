#include "model/Wall.hpp"

#include <algorithm>
#include <cmath>

#include "model/SlidingSurface.hpp"
#include "model/surface_sampling.hpp"

namespace frana::model {

bool in_solid(const BoxWall& w, const Vec3& p, real tol) {
    const Box& b = w.box;
    if (w.open_top && p.z() > b.hi.z() + tol) return false;
    return !b.contains(p, -tol);
}

bool in_solid(const PlaneWall& w, const Vec3& p, real tol) {
    const Vec3 d = p - w.point;
    if (d.dot(w.normal) >= -tol) return false;
    Vec3 t1, t2;
    tangent_frame(w.normal, t1, t2);
    const real a = d.dot(t1), b = d.dot(t2);
    return a >= w.lo[0] - tol && a <= w.hi[0] + tol && b >= w.lo[1] - tol && b <= w.hi[1] + tol;
}

bool push_out(const BoxWall& w, Vec3& p, Vec3& v, real inset) {
    if (!in_solid(w, p, 0)) return false;
    // Back inside the box, axis by axis; the velocity may only point inwards afterwards.
    for (int a = 0; a < 3; ++a) {
        if (p[a] < w.box.lo[a]) {
            p[a] = w.box.lo[a] + inset;
            v[a] = std::max(v[a], 0.0);
        } else if (p[a] > w.box.hi[a] && !(a == 2 && w.open_top)) {
            p[a] = w.box.hi[a] - inset;
            v[a] = std::min(v[a], 0.0);
        }
    }
    return true;
}

bool push_out(const PlaneWall& w, Vec3& p, Vec3& v, real inset) {
    if (!in_solid(w, p, 0)) return false;
    p += (inset - (p - w.point).dot(w.normal)) * w.normal;
    v -= std::min(v.dot(w.normal), 0.0) * w.normal;
    return true;
}

bool in_solid(const MeshWall& w, const Vec3& p, real tol) {
    return w.surface->in_solid(p, tol);
}

bool push_out(const MeshWall& w, Vec3& p, Vec3& v, real inset) {
    if (!w.surface->in_solid(p, 0)) return false;
    // Near a concave edge or corner the first step may land behind another face: repeat.
    for (int pass = 0; pass < 4; ++pass) {
        const SurfacePoint s = w.surface->nearest(p);
        p = s.point + inset * s.normal;
        v -= std::min(v.dot(s.normal), 0.0) * s.normal;
        if (!w.surface->in_solid(p, 0)) break;
    }
    return true;
}

namespace {

int intervals(real length, real h) {
    return std::max(1, static_cast<int>(std::lround(length / h)));
}

index_t sample(const BoxWall& w, real h, index_t id, ParticleCloud& cloud) {
    const Vec3 size = w.box.hi - w.box.lo;
    const std::array<int, 3> n{intervals(size.x(), h), intervals(size.y(), h),
                               intervals(size.z(), h)};
    const Vec3 step(size.x() / n[0], size.y() / n[1], size.z() / n[2]);
    index_t added = 0;
    for (int k = 0; k <= n[2]; ++k)
        for (int j = 0; j <= n[1]; ++j)
            for (int i = 0; i <= n[0]; ++i) {
                // Inward normal: the sum of the inward normals of the faces the node is on.
                Vec3 normal = Vec3::Zero();
                if (i == 0) normal.x() += 1;
                if (i == n[0]) normal.x() -= 1;
                if (j == 0) normal.y() += 1;
                if (j == n[1]) normal.y() -= 1;
                if (k == 0) normal.z() += 1;
                const bool on_top = k == n[2];
                if (on_top && !w.open_top) normal.z() -= 1;
                const bool on_side = i == 0 || i == n[0] || j == 0 || j == n[1];
                if (!on_side && k != 0 && !(on_top && !w.open_top)) continue;
                if (normal.squaredNorm() == 0) normal = Vec3::UnitZ(); // top rim of an open box
                NodeInit node;
                node.position = w.box.lo + Vec3(i * step.x(), j * step.y(), k * step.z());
                node.flags = NodeFlag::wall;
                node.normal = normal.normalized();
                node.boundary = id;
                cloud.add(node);
                ++added;
            }
    return added;
}

index_t sample(const PlaneWall& w, real h, index_t id, ParticleCloud& cloud) {
    return plane_lattice(w, h, [&](const Vec3& position, real) {
        NodeInit node;
        node.position = position;
        node.flags = NodeFlag::wall;
        node.normal = w.normal;
        node.boundary = id;
        cloud.add(node);
    });
}

index_t sample(const MeshWall& w, real h, index_t id, ParticleCloud& cloud) {
    const std::vector<SurfaceSample> samples = sample_surface(*w.surface, h);
    for (const SurfaceSample& s : samples) {
        NodeInit node;
        node.position = s.position;
        node.flags = NodeFlag::wall;
        node.normal = s.normal;
        node.boundary = id;
        cloud.add(node);
    }
    return static_cast<index_t>(samples.size());
}

} // namespace

bool in_solid(const Wall& wall, const Vec3& p, real tol) {
    return std::visit([&](const auto& g) { return in_solid(g, p, tol); }, wall.geometry);
}

bool push_out(const Wall& wall, Vec3& p, Vec3& v, real inset) {
    return std::visit([&](const auto& g) { return push_out(g, p, v, inset); }, wall.geometry);
}

index_t sample_wall(const Wall& wall, real h, index_t wall_id, ParticleCloud& cloud) {
    return std::visit([&](const auto& g) { return sample(g, h, wall_id, cloud); }, wall.geometry);
}

Solids::Solids() = default;
Solids::Solids(std::vector<Wall> walls, real tolerance)
    : walls_(std::move(walls)), tolerance_(tolerance) {}
Solids::Solids(std::vector<Wall> walls, std::vector<SlidingSurface> surfaces, real tolerance)
    : walls_(std::move(walls)), surfaces_(std::move(surfaces)), tolerance_(tolerance) {}
Solids::Solids(const Solids&) = default;
Solids::Solids(Solids&&) noexcept = default;
Solids& Solids::operator=(const Solids&) = default;
Solids& Solids::operator=(Solids&&) noexcept = default;
Solids::~Solids() = default;

unsigned Solids::push_out(Vec3& p, Vec3& v, real wall_inset, real surface_inset) const {
    unsigned moved = 0;
    for (const Wall& w : walls_)
        if (model::push_out(w, p, v, wall_inset)) moved |= pushed_out_of_wall;
    for (const SlidingSurface& s : surfaces_)
        if (model::push_out(s, p, v, surface_inset)) moved |= pushed_out_of_surface;
    return moved;
}

bool Solids::contains(const Vec3& p) const {
    return std::any_of(walls_.begin(), walls_.end(),
                       [&](const Wall& w) { return in_solid(w, p, tolerance_); }) ||
           std::any_of(surfaces_.begin(), surfaces_.end(),
                       [&](const SlidingSurface& s) { return below(s, p, tolerance_); });
}

} // namespace frana::model
