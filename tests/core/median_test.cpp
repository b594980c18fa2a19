// Mirrors artisan/core/median.h.
#include "artisan/core/median.h"

#include <gtest/gtest.h>

namespace artisan {
namespace {

TEST(Median, MiddleValueOrMeanOfTheMiddleTwo) {
    EXPECT_DOUBLE_EQ(median({0.027, 0.0072, 0.0125, 0.0112, 0.0137}), 0.0125);
    EXPECT_DOUBLE_EQ(median({0.012, 0.008}), 0.010);
    EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
    EXPECT_DOUBLE_EQ(median({5.0}), 5.0);
    EXPECT_DOUBLE_EQ(median({}), 0.0);
}

}  // namespace
}  // namespace artisan
