#include "artisan/mesh/edge_length_stats.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures/shapes.h"

namespace artisan {
namespace {

TEST(EdgeLengthStats, PlaneGridExactValues) {
    const int n = 10;
    const double size = 1.0, h = size / n, d = std::sqrt(2.0) * h;
    EdgeLengthStats s = edge_length_stats(fixtures::plane(size, n));
    const double straight = 2.0 * n * (n + 1), diagonal = double(n) * n;
    ASSERT_EQ(s.count, std::size_t(straight + diagonal));
    const double mean = (straight * h + diagonal * d) / (straight + diagonal);
    EXPECT_NEAR(s.mean_m, mean, 1e-12);
    const double var = (straight * (h - mean) * (h - mean) +
                        diagonal * (d - mean) * (d - mean)) /
                       (straight + diagonal);
    EXPECT_NEAR(s.stddev_m, std::sqrt(var), 1e-12);
    EXPECT_NEAR(s.min_m, h, 1e-12);
    EXPECT_NEAR(s.max_m, d, 1e-12);
    EXPECT_NEAR(s.median_m, h,
                1e-12);  // 220 straight edges outnumber 100 diagonals
    EXPECT_NEAR(s.relative_stddev(), std::sqrt(var) / mean, 1e-12);
}

TEST(EdgeLengthStats, EmptyMesh) {
    EdgeLengthStats s = edge_length_stats(Mesh());
    EXPECT_EQ(s.count, 0u);
    EXPECT_EQ(s.relative_stddev(), 0.0);
}

}  // namespace
}  // namespace artisan
