#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/tolerances.hpp"
#include "model/HeightField.hpp"

namespace fm = frana::model;
using frana::real;
using frana::Vec3;

namespace {
/// nx x ny nodes at spacing h from (x0, y0) with z = f(x, y) at the nodes.
template <typename F>
fm::HeightField sampled(F f, real x0, real y0, real h, int nx, int ny) {
    std::vector<real> z;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) z.push_back(f(x0 + i * h, y0 + j * h));
    return {x0, y0, h, nx, ny, z};
}
} // namespace

TEST(HeightField, BilinearFunctionsAreReproducedExactly) {
    const auto f = [](real x, real y) { return 3 + 0.5 * x - 0.25 * y + 0.125 * x * y; };
    const auto hf = sampled(f, -2, 1, 0.5, 9, 7);
    for (real x : {-2.0, -1.3, 0.1, 1.99, 2.0})
        for (real y : {1.0, 1.7, 2.35, 4.0}) EXPECT_NEAR(hf.z(x, y), f(x, y), 1e-12);
    EXPECT_TRUE(std::isnan(hf.z(-2.01, 2)));
    EXPECT_TRUE(std::isnan(hf.z(0, 4.01)));
}

TEST(HeightField, NormalOfAPlaneIsItsUnitNormal) {
    // z = 10 - 0.3 x + 0.2 y: upward normal (0.3, -0.2, 1) / |.|.
    const auto hf = sampled([](real x, real y) { return 10 - 0.3 * x + 0.2 * y; }, 0, 0, 2, 6, 5);
    const Vec3 n = Vec3(0.3, -0.2, 1).normalized();
    EXPECT_LT((hf.normal(3.3, 4.1) - n).norm(), frana::test::geometry_eps);
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 6; ++i)
            EXPECT_LT((hf.node_normal(i, j) - n).norm(), frana::test::geometry_eps)
                << i << "," << j;
}

TEST(HeightField, NodeNormalOfARidgeIsVertical) {
    // A symmetric ridge along y: the area-weighted normal at its crest is +z, off it tilted.
    const auto hf = sampled([](real x, real) { return -std::abs(x); }, -2, 0, 1, 5, 4);
    EXPECT_LT((hf.node_normal(2, 1) - Vec3::UnitZ()).norm(), frana::test::geometry_eps);
    EXPECT_GT(hf.node_normal(3, 1).x(), 0.5); // the east flank faces east
}

TEST(HeightField, BelowIsStrictAndUndefinedOutside) {
    const auto hf = sampled([](real, real) { return 5.0; }, 0, 0, 1, 3, 3);
    EXPECT_TRUE(hf.below(Vec3(1, 1, 4.9)));
    EXPECT_FALSE(hf.below(Vec3(1, 1, 5.0)));
    EXPECT_FALSE(hf.below(Vec3(1, 1, 4.9), 0.2));
    EXPECT_FALSE(hf.below(Vec3(3.5, 1, -100)));
}

TEST(HeightField, NanNodesMakeQueriesNearThemUndefined) {
    std::vector<real> z(9, 1.0);
    z[4] = NAN; // the centre node
    const fm::HeightField hf(0, 0, 1, 3, 3, z);
    EXPECT_TRUE(std::isnan(hf.z(0.5, 0.5)));
    EXPECT_FALSE(hf.below(Vec3(0.5, 0.5, -10)));
    EXPECT_TRUE(std::isnan(hf.node_normal(0, 0).x())); // both of its triangles touch the NaN
    EXPECT_LT((hf.node_normal(2, 0) - Vec3::UnitZ()).norm(), 1e-12); // one triangle without it
}
