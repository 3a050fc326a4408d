#pragma once
// The node grid of a GIS case: nx x ny nodes at spacing h in the working CRS, node (i, j) at
// (x0 + i h, y0 + j h), j counted northwards. Rasters are resampled to it so that node (i, j)
// sits at the centre of their pixel; its arrays are indexed i + j nx.
#include <cstddef>
#include <string>

#include "core/types.hpp"

namespace frana::gis {

struct NodeGrid {
    std::string crs_wkt;   ///< the working CRS
    double x0 = 0, y0 = 0; ///< node (0, 0) in the working CRS, m (the local origin)
    double h = 1;
    index_t nx = 0, ny = 0;

    [[nodiscard]] std::size_t size() const {
        return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    }
    [[nodiscard]] std::size_t at(index_t i, index_t j) const {
        return static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nx;
    }
    [[nodiscard]] double x(index_t i) const { return x0 + i * h; }
    [[nodiscard]] double y(index_t j) const { return y0 + j * h; }
    [[nodiscard]] double x_max() const { return x(nx - 1); }
    [[nodiscard]] double y_max() const { return y(ny - 1); }
};

} // namespace frana::gis
