#include <vector>

#include <gtest/gtest.h>

#include "gis/flood_fill.hpp"

namespace fg = frana::gis;
using frana::real;

namespace {
fg::NodeGrid grid(int nx, int ny) {
    return {"", 0, 0, 1, nx, ny};
}
} // namespace

TEST(FloodFill, BasinsTouchingAtACornerStayApart) {
    // 0 = low, 9 = high; two low squares that meet only diagonally at (1,1)-(2,2).
    const std::vector<real> z = {9, 9, 9, 9, 9, //
                                 9, 0, 9, 9, 9, //
                                 9, 9, 0, 0, 9, //
                                 9, 9, 0, 0, 9, //
                                 9, 9, 9, 9, 9};
    const auto g = grid(5, 5);
    const std::vector<std::size_t> seed = {g.at(1, 1)};
    const fg::Basin b = fg::flood_below(g, z, 5, seed);
    EXPECT_EQ(b.nodes, 1U);
    EXPECT_EQ(b.wet[g.at(2, 2)], 0);
    EXPECT_FALSE(b.reaches_edge);
    const std::vector<std::size_t> other = {g.at(3, 3)};
    EXPECT_EQ(fg::flood_below(g, z, 5, other).nodes, 4U);
}

TEST(FloodFill, WaterSpillsOverALowSaddleAndReportsTheEdge) {
    const std::vector<real> z = {9, 9, 9, 9, //
                                 9, 0, 3, 0, //
                                 9, 9, 9, 9};
    const auto g = grid(4, 3);
    const std::vector<std::size_t> seed = {g.at(1, 1)};
    EXPECT_EQ(fg::flood_below(g, z, 2, seed).nodes, 1U); // below the saddle at 3
    const fg::Basin b = fg::flood_below(g, z, 4, seed);
    EXPECT_EQ(b.nodes, 3U);
    EXPECT_TRUE(b.reaches_edge); // (3, 1) is on the east edge
}

TEST(FloodFill, ASeedAboveTheLevelFillsNothing) {
    const std::vector<real> z = {1, 1, 1, 1};
    const auto g = grid(2, 2);
    const std::vector<std::size_t> seed = {0};
    EXPECT_EQ(fg::flood_below(g, z, 1, seed).nodes, 0U); // strictly below the level only
}
