#include "artisan/core/units.h"

#include <gtest/gtest.h>

#include "artisan/core/error.h"

namespace artisan {
namespace {

TEST(Units, MetresPerUnit) {
    EXPECT_EQ(*metres_per_unit("m"), 1.0);
    EXPECT_EQ(*metres_per_unit("cm"), 0.01);
    EXPECT_EQ(*metres_per_unit("mm"), 0.001);
    EXPECT_EQ(*metres_per_unit("in"), 0.0254);
    EXPECT_EQ(*metres_per_unit("ft"), 0.3048);
    EXPECT_FALSE(metres_per_unit("furlong"));
    EXPECT_FALSE(metres_per_unit("MM"));
}

TEST(Errors, CatchableAsArtisanErrorAndStd) {
    try {
        throw FormatError("x.stl: empty");
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "x.stl: empty");
        EXPECT_EQ(e.exit_code(), 1);
    }
    EXPECT_THROW(throw InputError("bad"), std::invalid_argument);
    EXPECT_THROW(throw DatabaseError("bad"), std::runtime_error);
}

}  // namespace
}  // namespace artisan
