#include "gis/flood_fill.hpp"

#include <cmath>

namespace frana::gis {

Basin flood_below(const NodeGrid& grid, std::span<const real> ground, real level,
                  std::span<const std::size_t> seeds) {
    Basin b;
    b.wet.assign(grid.size(), 0);
    const auto below = [&](std::size_t n) { return std::isfinite(ground[n]) && ground[n] < level; };
    std::vector<std::size_t> stack;
    for (std::size_t s : seeds)
        if (s < grid.size() && below(s) && b.wet[s] == 0) {
            b.wet[s] = 1;
            stack.push_back(s);
        }
    while (!stack.empty()) {
        const std::size_t n = stack.back();
        stack.pop_back();
        ++b.nodes;
        const auto i = static_cast<index_t>(n % static_cast<std::size_t>(grid.nx));
        const auto j = static_cast<index_t>(n / static_cast<std::size_t>(grid.nx));
        const index_t ni[4] = {i - 1, i + 1, i, i};
        const index_t nj[4] = {j, j, j - 1, j + 1};
        for (int k = 0; k < 4; ++k) {
            if (ni[k] < 0 || nj[k] < 0 || ni[k] >= grid.nx || nj[k] >= grid.ny) {
                b.reaches_edge = true;
                continue;
            }
            const std::size_t m = grid.at(ni[k], nj[k]);
            if (!std::isfinite(ground[m])) b.reaches_edge = true;
            if (b.wet[m] != 0 || !below(m)) continue;
            b.wet[m] = 1;
            stack.push_back(m);
        }
    }
    return b;
}

} // namespace frana::gis
