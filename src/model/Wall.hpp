#pragma once
// Rigid walls: the inner faces of a box (a tank, a flume), finite planes and triangulated
// surfaces (obstacles, dams). A wall is sampled as fixed wall nodes at the node spacing; its
// solid region is what no particle or kept tet may enter.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <variant>
#include <vector>

#include "core/types.hpp"
#include "model/ParticleCloud.hpp"
#include "model/TriangleSurface.hpp"
#include "model/shapes.hpp"

namespace frana::model {

/// The inside of `box` is fluid; the solid is everything beyond its faces. With `open_top`
/// the top face is absent and the region above the box is free.
struct BoxWall {
    Box box;
    bool open_top = true;
};

/// A plane through `point` with unit `normal` pointing to the fluid side. The solid is the
/// half-space behind it, over the rectangle `extent` = [[a_lo, b_lo], [a_hi, b_hi]] of in-plane
/// coordinates along tangent_frame(normal) measured from `point`.
struct PlaneWall {
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::UnitZ();
    std::array<real, 2> lo{-1, -1};
    std::array<real, 2> hi{1, 1};
};

/// A triangulated surface read from `file`. The solid is the inside of its closed components
/// and the region behind its open ones, within their footprint (TriangleSurface.hpp). The
/// surface is shared, not copied, between the copies of a wall.
struct MeshWall {
    std::shared_ptr<const TriangleSurface> surface;
    std::filesystem::path file; ///< where the surface was read from, for messages
};

struct Wall {
    std::variant<BoxWall, PlaneWall, MeshWall> geometry;
    bool slip = false; ///< free slip (v.n = 0, no tangential traction) instead of no-slip
    Vec3 velocity = Vec3::Zero(); ///< prescribed velocity of a moving wall
};

/// True for a node of a free-slip wall of `walls` (a wall node's boundary id indexes them):
/// an Eulerian node whose velocity is solved for, tangential to the wall.
[[nodiscard]] inline bool on_slip_wall(const ParticleCloud& cloud, const std::vector<Wall>& walls,
                                       index_t node) {
    if (!cloud.has(node, NodeFlag::wall)) return false;
    const index_t w = cloud.boundary()[node];
    return w >= 0 && w < static_cast<index_t>(walls.size()) &&
           walls[static_cast<std::size_t>(w)].slip;
}

/// True if p lies in the wall's solid, farther than `tol` beyond its surface.
[[nodiscard]] bool in_solid(const Wall& wall, const Vec3& p, real tol);
// The same per geometry (sliding surfaces share the plane's and the mesh's).
[[nodiscard]] bool in_solid(const BoxWall& wall, const Vec3& p, real tol);
[[nodiscard]] bool in_solid(const PlaneWall& wall, const Vec3& p, real tol);
[[nodiscard]] bool in_solid(const MeshWall& wall, const Vec3& p, real tol);

/// If p lies in the wall's solid, moves it back to `inset` in front of the wall's surface and
/// cancels the velocity component that points into the wall (a particle never ends inside a
/// wall). A positive inset keeps it off the wall nodes, which a particle must not coincide
/// with. A mesh wall puts p at `inset` from the nearest surface point along the pseudo-normal
/// there. Returns true if p was moved.
bool push_out(const Wall& wall, Vec3& p, Vec3& v, real inset);
bool push_out(const BoxWall& wall, Vec3& p, Vec3& v, real inset);
bool push_out(const PlaneWall& wall, Vec3& p, Vec3& v, real inset);
bool push_out(const MeshWall& wall, Vec3& p, Vec3& v, real inset);

/// The node lattice of a finite plane at spacing close to h: each side of its extent divided
/// into round(L/h) equal intervals (at least one). Calls f(position, area) for every node, row
/// by row, with its share of the lattice cells (a whole cell inside, half on an edge, a quarter
/// at a corner), and returns the number of nodes. Walls and sliding surfaces share it.
template <typename F>
index_t plane_lattice(const PlaneWall& w, real h, F&& f) {
    const auto intervals = [h](real length) {
        return std::max(1, static_cast<int>(std::lround(length / h)));
    };
    Vec3 t1, t2;
    tangent_frame(w.normal, t1, t2);
    const int na = intervals(w.hi[0] - w.lo[0]), nb = intervals(w.hi[1] - w.lo[1]);
    const real da = (w.hi[0] - w.lo[0]) / na, db = (w.hi[1] - w.lo[1]) / nb;
    for (int j = 0; j <= nb; ++j)
        for (int i = 0; i <= na; ++i)
            f(Vec3(w.point + (w.lo[0] + i * da) * t1 + (w.lo[1] + j * db) * t2),
              da * db * (i == 0 || i == na ? 0.5 : 1.0) * (j == 0 || j == nb ? 0.5 : 1.0));
    return static_cast<index_t>((na + 1) * (nb + 1));
}

/// Appends the wall's nodes at spacing close to h (each side of a box or plane divided into
/// round(L/h) equal intervals, at least one; a mesh as surface_sampling.hpp says), flagged
/// `wall`, with unit normals pointing to the fluid and boundary id `wall_id`. Returns the number
/// of nodes added.
index_t sample_wall(const Wall& wall, real h, index_t wall_id, ParticleCloud& cloud);

struct SlidingSurface; // model/SlidingSurface.hpp, which includes this header

/// Bits of Solids::push_out()'s result: what p was moved out of.
inline constexpr unsigned pushed_out_of_wall = 1, pushed_out_of_surface = 2;

/// Every solid a kept tet or a particle must stay out of: the walls' solids and the regions
/// below the sliding surfaces. SlidingSurface is only declared here (its header includes this
/// one), so the special members are defined in Wall.cpp, where it is complete. The surfaces
/// must have a geometry: a GisSurface is replaced by its height field before it gets here.
class Solids {
public:
    Solids();
    Solids(std::vector<Wall> walls, real tolerance);
    Solids(std::vector<Wall> walls, std::vector<SlidingSurface> surfaces, real tolerance);
    Solids(const Solids&);
    Solids(Solids&&) noexcept;
    Solids& operator=(const Solids&);
    Solids& operator=(Solids&&) noexcept;
    ~Solids();

    /// True if p lies in a wall's solid or below a sliding surface, by more than tolerance().
    [[nodiscard]] bool contains(const Vec3& p) const;
    /// push_out() against every wall, then every sliding surface; returns the bits
    /// pushed_out_of_wall and pushed_out_of_surface of what p was moved out of (0: not moved).
    unsigned push_out(Vec3& p, Vec3& v, real inset) const { return push_out(p, v, inset, inset); }
    /// The same with one inset in front of the walls and another above the sliding surfaces.
    unsigned push_out(Vec3& p, Vec3& v, real wall_inset, real surface_inset) const;
    [[nodiscard]] const std::vector<Wall>& walls() const { return walls_; }
    [[nodiscard]] const std::vector<SlidingSurface>& surfaces() const { return surfaces_; }
    [[nodiscard]] real tolerance() const { return tolerance_; }

private:
    std::vector<Wall> walls_;
    std::vector<SlidingSurface> surfaces_;
    real tolerance_ = 0;
};

} // namespace frana::model
