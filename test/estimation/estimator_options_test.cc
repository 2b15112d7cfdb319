#include "proxima/estimation/estimator_options.h"

#include <gtest/gtest.h>

#include "proxima/estimation/moving_horizon_estimator.h"
#include "proxima/estimation/noise_levels.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

TEST(EstimatorOptions, PresetsAreValidAndMatchThePaper) {
  std::string error;
  for (const char* name : {"default", "paper", "paper-inverse"}) {
    EXPECT_TRUE(EstimatorPreset(name).IsValid(9, 10, &error)) << name << ": " << error;
  }
  const EstimatorOptions paper = PaperEstimatorOptions();
  EXPECT_EQ(paper.window, 40);
  EXPECT_DOUBLE_EQ(paper.dt, 0.01);
  EXPECT_DOUBLE_EQ(paper.measurement_weight[0], 25e-4);
  EXPECT_DOUBLE_EQ(paper.measurement_weight[6], 1e-6);
  EXPECT_DOUBLE_EQ(paper.process_weight[8], 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(paper.arrival_weight[8], 0.001);
  EXPECT_DOUBLE_EQ(paper.state_lower[8], -6.0);
  EXPECT_DOUBLE_EQ(paper.state_upper[8], 2.0);
  EXPECT_DOUBLE_EQ(PaperInverseEstimatorOptions().measurement_weight[0], 400.0);
  EXPECT_THROW(EstimatorPreset("tuned"), std::invalid_argument);
}

TEST(EstimatorOptions, BadOptionsNameTheRuleBroken) {
  std::string error;
  EstimatorOptions o = DefaultEstimatorOptions();
  o.process_weight.resize(3);
  EXPECT_FALSE(o.IsValid(9, 10, &error));
  EXPECT_NE(error.find("process_weight has 3 entries"), std::string::npos) << error;
  o = DefaultEstimatorOptions();
  o.state_lower[8] = 100.0;  // above the upper bound of 2 m g
  EXPECT_FALSE(o.IsValid(9, 10, &error));
  EXPECT_NE(error.find("lower < upper"), std::string::npos) << error;
  o = DefaultEstimatorOptions();
  o.window = 1;
  EXPECT_THROW(MovingHorizonEstimator(o, EstimatorParameters(1.4)), std::invalid_argument);
  EXPECT_THROW(MovingHorizonEstimator(DefaultEstimatorOptions(), Eigen::Vector2d(1, 2)),
               std::invalid_argument);
}

TEST(EstimatorOptions, DefaultPresetsScaleWithTheVehicle) {
  for (double mass : {0.5, 1.4, 3.0}) {
    for (const char* name : {"default", "fast"}) {
      const EstimatorOptions o = EstimatorPreset(name, mass);
      const double weight = mass * kGravity;
      for (int i = state::kFx; i <= state::kFz; ++i) {
        EXPECT_DOUBLE_EQ(o.state_lower[i], -kForceBoundInWeights * weight) << name;
        EXPECT_DOUBLE_EQ(o.state_upper[i], kForceBoundInWeights * weight) << name;
      }
      // Force and thrust noise in proportion to the weight; the rest fixed.
      const NoiseLevels levels = NoiseLevelsOf(o), reference = NoiseLevelsOf(EstimatorPreset(name));
      EXPECT_NEAR(levels[NoiseLevels::kForceProcessZ] / reference[NoiseLevels::kForceProcessZ],
                  mass / kReferenceMass, 1e-12);
      EXPECT_NEAR(levels[NoiseLevels::kThrust] / reference[NoiseLevels::kThrust],
                  mass / kReferenceMass, 1e-12);
      EXPECT_DOUBLE_EQ(levels[NoiseLevels::kPositionXy], reference[NoiseLevels::kPositionXy]);
    }
  }
  // The paper's newton bound stays in the paper presets.
  EXPECT_EQ(EstimatorPreset("paper", 3.0).state_upper[state::kFz], 2.0);
  EXPECT_THROW(DefaultEstimatorOptions(0.0), std::invalid_argument);
}

TEST(MovingHorizonEstimator, SkipsNonFiniteEntriesAndResetsOnTimeGoingBack) {
  MovingHorizonEstimator mhe(DefaultEstimatorOptions(), EstimatorParameters(1.4));
  MovingHorizonEstimator::Measurement y = MovingHorizonEstimator::Measurement::Zero();
  y[6] = 13.7;
  EXPECT_EQ(mhe.Update(0.0, y).status, EstimatorStatus::kReset);
  EXPECT_NE(mhe.Update(0.01, y).status, EstimatorStatus::kReset);
  const EstimatorSummary back = mhe.Update(0.005, y);
  EXPECT_EQ(back.status, EstimatorStatus::kReset);
  EXPECT_NE(back.message.str().find("time did not increase"), std::string::npos);
  // A NaN entry is left out and reported; a NaN time cannot be placed.
  y[0] = std::nan("");
  const EstimatorSummary skipped = mhe.Update(0.02, y);
  EXPECT_EQ(skipped.skipped_entries, 1u);
  EXPECT_NE(skipped.status, EstimatorStatus::kSolverFailure);
  EXPECT_TRUE(skipped.state.allFinite());
  EXPECT_THROW(mhe.Update(std::nan(""), y), std::invalid_argument);
}

}  // namespace
}  // namespace proxima
