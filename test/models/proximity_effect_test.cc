#include "proxima/models/proximity_effect.h"

#include <cmath>

#include <gtest/gtest.h>

namespace proxima {
namespace {

constexpr double kRadius = 0.12;

TEST(CeilingThrustFactor, MomentumModelAtThePapersDistances) {
  const ProximityEffectOptions options;  // momentum, alpha = 1
  // docs/design.md: 1.009, 1.015, 1.030, 1.085 at s = 1.83, 1.42, 1.00, 0.58.
  const double s[] = {1.83, 1.42, 1.00, 0.58};
  const double expected[] = {1.009, 1.015, 1.030, 1.085};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(CeilingThrustFactor(s[i] * kRadius, kRadius, options), expected[i], 6e-4)
        << "s = " << s[i];
  }
}

TEST(CeilingThrustFactor, AlphaScalesAndClampHolds) {
  ProximityEffectOptions options;
  options.alpha = 1.6;
  const double strong = CeilingThrustFactor(0.07, kRadius, options);
  options.alpha = 0.43;
  const double weak = CeilingThrustFactor(0.07, kRadius, options);
  EXPECT_GT(strong, weak);
  EXPECT_GT(weak, 1.0);
  options.alpha = 1.0;
  EXPECT_DOUBLE_EQ(CeilingThrustFactor(0.0, kRadius, options),
                   CeilingThrustFactor(0.2 * kRadius, kRadius, options));
  EXPECT_DOUBLE_EQ(CeilingThrustFactor(-1.0, kRadius, options),
                   CeilingThrustFactor(0.2 * kRadius, kRadius, options));
}

TEST(CeilingThrustFactor, StressModelIsStrongerAndClampedBeforeItsPole) {
  ProximityEffectOptions momentum, stress;
  stress.ceiling_model = CeilingModel::kInvertedCheesemanBennett;
  for (double s : {1.83, 1.42, 1.00, 0.58}) {
    EXPECT_GT(CeilingThrustFactor(s * kRadius, kRadius, stress),
              CeilingThrustFactor(s * kRadius, kRadius, momentum));
  }
  const double at_clamp = 1.0 / (1.0 - std::pow(1.0 / (4.0 * 0.3), 2));
  EXPECT_DOUBLE_EQ(CeilingThrustFactor(0.0, kRadius, stress), at_clamp);
  ProximityEffectOptions none;
  none.ceiling_model = CeilingModel::kNone;
  EXPECT_EQ(CeilingThrustFactor(0.01, kRadius, none), 1.0);
}

TEST(GroundThrustFactor, CheesemanBennettWithClamp) {
  const ProximityEffectOptions options;
  EXPECT_NEAR(GroundThrustFactor(kRadius, kRadius, options), 1.0 / (1.0 - 1.0 / 16.0), 1e-12);
  EXPECT_DOUBLE_EQ(GroundThrustFactor(0.0, kRadius, options),
                   GroundThrustFactor(0.5 * kRadius, kRadius, options));
  EXPECT_NEAR(GroundThrustFactor(10.0, kRadius, options), 1.0, 1e-5);
  ProximityEffectOptions off;
  off.ground_effect = false;
  EXPECT_EQ(GroundThrustFactor(0.1, kRadius, off), 1.0);
}

TEST(ProximityEffectOptions, ParsesNamesAndValidates) {
  EXPECT_EQ(ParseCeilingModel("stress"), CeilingModel::kInvertedCheesemanBennett);
  EXPECT_EQ(CeilingModelName(ParseCeilingModel("momentum")), "momentum");
  EXPECT_THROW(ParseCeilingModel("vortex"), std::invalid_argument);
  ProximityEffectOptions bad;
  bad.min_stress_ratio = 0.25;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("pole"), std::string::npos);
}

}  // namespace
}  // namespace proxima
