#pragma once
// A terrain as a height field z(x, y) on a regular grid of nodes, in local coordinates: the
// sliding surface that the GIS pipeline builds (the DEM outside the releases, the rupture
// surface under them). Between nodes it is bilinear; its normal is that of the bilinear patch.
// Nodes without a value (outside the area of interest) are NaN, and so is every query that
// touches one.
#include <cstddef>
#include <vector>

#include "core/types.hpp"

namespace frana::model {

class HeightField {
public:
    HeightField() = default;
    /// nx x ny nodes at (x0 + i h, y0 + j h); z[i + j nx] is the elevation of node (i, j).
    HeightField(real x0, real y0, real spacing, index_t nx, index_t ny, std::vector<real> z);

    [[nodiscard]] index_t nx() const { return nx_; }
    [[nodiscard]] index_t ny() const { return ny_; }
    [[nodiscard]] real x0() const { return x0_; }
    [[nodiscard]] real y0() const { return y0_; }
    [[nodiscard]] real spacing() const { return h_; }
    [[nodiscard]] const std::vector<real>& values() const { return z_; }
    [[nodiscard]] real node(index_t i, index_t j) const {
        return z_[static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nx_];
    }
    [[nodiscard]] Vec3 node_position(index_t i, index_t j) const {
        return {x0_ + i * h_, y0_ + j * h_, node(i, j)};
    }

    /// True if (x, y) lies within the grid's extent.
    [[nodiscard]] bool covers(real x, real y) const;
    /// Bilinear elevation at (x, y); NaN outside the grid or next to a node without a value.
    [[nodiscard]] real z(real x, real y) const;
    /// Upward unit normal of the bilinear patch at (x, y) (NaN where z is NaN).
    [[nodiscard]] Vec3 normal(real x, real y) const;
    /// True if p lies below the surface by more than `tol` (false where z is undefined).
    [[nodiscard]] bool below(const Vec3& p, real tol = 0) const;

    /// Area-weighted upward normal at node (i, j): the sum of the area vectors of the grid
    /// triangles around it (each cell split along its (i, j)-(i+1, j+1) diagonal), normalised.
    /// Triangles with a corner without a value are left out; NaN if none remains.
    [[nodiscard]] Vec3 node_normal(index_t i, index_t j) const;

private:
    /// Cell (i, j) holding (x, y) and the local coordinates (s, t) in [0, 1]^2 inside it.
    struct Cell {
        index_t i, j;
        real s, t;
    };
    [[nodiscard]] Cell locate(real x, real y) const;

    real x0_ = 0, y0_ = 0, h_ = 1;
    index_t nx_ = 0, ny_ = 0;
    std::vector<real> z_;
};

} // namespace frana::model
