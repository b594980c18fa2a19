// Mirrors artisan/scene/choose_subsample.h.
#include "artisan/scene/choose_subsample.h"

#include <gtest/gtest.h>

#include "artisan/core/error.h"

namespace artisan {
namespace {

TEST(ChooseSubsample, AQuietScanStaysAtFullResolution) {
    // A 256 x 256 laser scan at 6 mm with 1 mm noise (ratio 0.17) and models
    // of 7-27 mm: the models would allow 2, the noise asks for none.
    const SubsampleChoice c =
        choose_subsample(0.006, {0.0072, 0.0112, 0.0125, 0.0137, 0.027}, 0.17);
    EXPECT_EQ(c.subsample, 1);
    EXPECT_EQ(c.for_noise, 1);
    EXPECT_EQ(c.for_models, 2);
    EXPECT_DOUBLE_EQ(c.median_model_resolution_m, 0.0125);
}

TEST(ChooseSubsample, ANoisyScanIsSubsampledUntilItsNoiseIsSmallAgainstTheSpacing) {
    // A depth image at 3.1 mm with noise of 2.9 spacings: 2.9 / 1.37 = 2.1,
    // so every third row and column (0.97 spacings); the models allow 4.
    const std::vector<double> models{0.0072, 0.0112, 0.0125, 0.0137, 0.027};
    SubsampleChoice c = choose_subsample(0.0031, models, 2.9);
    EXPECT_EQ(c.for_noise, 3);
    EXPECT_EQ(c.for_models, 4);
    EXPECT_EQ(c.subsample, 3);
    // An exact multiple of the bar counts: 2.74 / 1.37 = 2; just below the
    // bar, none.
    EXPECT_EQ(choose_subsample(0.0031, models, 2.74).subsample, 2);
    EXPECT_EQ(choose_subsample(0.0031, models, 1.36).subsample, 1);
    // Noisier still: the models bound it.
    EXPECT_EQ(choose_subsample(0.0031, models, 5.0).subsample, 4);
    // Another bar.
    EXPECT_EQ(choose_subsample(0.0031, models, 1.9, {.max_noise_ratio = 0.5}).subsample, 4);
    EXPECT_EQ(choose_subsample(0.0031, models, 1.9, {.max_noise_ratio = 0.66}).subsample, 3);
    // No noise bound: the coarsest the models allow.
    EXPECT_EQ(choose_subsample(0.0031, models, 0.1, {.max_noise_ratio = 0}).subsample, 4);
}

TEST(ChooseSubsample, NeverCoarserThanTheModelsMedianResolution) {
    // Even count: the mean of the middle two (10 mm at 3.3 mm: 3).
    EXPECT_EQ(choose_subsample(0.0033, {0.008, 0.012}, 9.0).subsample, 3);
    // An exact multiple counts.
    EXPECT_EQ(choose_subsample(0.005, {0.01}, 9.0).subsample, 2);
    // A scene coarser than the models is never sub-sampled.
    EXPECT_EQ(choose_subsample(0.02, {0.005}, 9.0).subsample, 1);
}

TEST(ChooseSubsample, RefusesWhatIsNotAResolutionOrARatio) {
    EXPECT_THROW(choose_subsample(0.0, {0.01}, 0.1), InputError);
    EXPECT_THROW(choose_subsample(0.005, {}, 0.1), InputError);
    EXPECT_THROW(choose_subsample(0.005, {0.01, -1.0}, 0.1), InputError);
    EXPECT_THROW(choose_subsample(0.005, {0.01}, -0.1), InputError);
    EXPECT_THROW(choose_subsample(0.005, {0.01}, 0.1, {.max_noise_ratio = -1}), InputError);
}

}  // namespace
}  // namespace artisan
