// The estimators' model description: the layout it gives every weight and
// bound vector agrees with the model functors, and WithModel moves options
// between models keeping what both have.
#include <gtest/gtest.h>

#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/force_estimator.h"
#include "proxima/estimation/noise_levels.h"
#include "proxima/models/model_outputs.h"
#include "proxima/models/state_layout.h"

namespace proxima {
namespace {

using Block = EstimatorModel::Block;

const EstimatorModel kModels[] = {{ForceModel::kRandomWalk, false},
                                  {ForceModel::kForceRate, false},
                                  {ForceModel::kGaussMarkov, false},
                                  {ForceModel::kRandomWalk, true}};

TEST(EstimatorModel, ItsLayoutIsTheModelFunctorsOne) {
  for (const EstimatorModel& model : kModels) {
    EstimatorOptions o = DefaultEstimatorOptions();
    o.model = model;
    VisitForceModel(o, [&](auto functor) {
      using Model = decltype(functor);
      constexpr int outputs = ModelOutputs<Model>::kSize;
      EXPECT_EQ(model.StateCount(), Model::kNumStates) << ForceModelName(model.force_model);
      EXPECT_EQ(model.MeasurementCount(), outputs + input::kSize);
      EXPECT_EQ(model.StateIndex(Block::kForce), state::kForce);
      EXPECT_EQ(model.MeasurementIndex(Block::kInputs), outputs);
      if constexpr (!ModelOutputs<Model>::kIdentity) {
        EXPECT_EQ(model.StateIndex(Block::kBias), AccelerometerModel::kBias);
        EXPECT_EQ(model.MeasurementIndex(Block::kSpecificForce),
                  AccelerometerModel::kSpecificForce);
      }
    });
  }
  const EstimatorModel rate{ForceModel::kForceRate, false};
  EXPECT_EQ(rate.StateIndex(Block::kForceRate), 9);
  EXPECT_EQ(EstimatorModel{}.StateIndex(Block::kForceRate), -1);
  EXPECT_EQ(EstimatorModel{}.MeasurementIndex(Block::kSpecificForce), -1);
}

TEST(EstimatorModel, TheAccelerometerTakesTheRandomWalkOnly) {
  EXPECT_TRUE((EstimatorModel{ForceModel::kRandomWalk, true}.Conflict().empty()));
  const std::string conflict = EstimatorModel{ForceModel::kForceRate, true}.Conflict();
  EXPECT_NE(conflict.find("force model force-rate is not available"), std::string::npos)
      << conflict;
  EstimatorOptions o = WithAccelerometer(DefaultEstimatorOptions());
  EXPECT_THROW(WithForceModel(o, ForceModel::kGaussMarkov), std::invalid_argument);
  o.model.force_model = ForceModel::kForceRate;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, (EstimatorModel{ForceModel::kForceRate, true}.Conflict()));
}

TEST(EstimatorModel, WithModelKeepsWhatBothModelsHaveAndFillsTheRest) {
  const EstimatorOptions plain = DefaultEstimatorOptions(1.5);
  const AccelerometerNoise noise{0.4, 2e-3, 0.3, 4.0};
  const EstimatorOptions imu = WithAccelerometer(plain, noise);
  std::string error;
  ASSERT_TRUE(imu.IsValid(&error)) << error;
  EXPECT_EQ(imu.measurement_weight.head(6), plain.measurement_weight.head(6));
  EXPECT_EQ(imu.measurement_weight.tail(4), plain.measurement_weight.tail(4));
  EXPECT_EQ(imu.process_weight.head(9), plain.process_weight);
  EXPECT_EQ(imu.state_upper.head(9), plain.state_upper);
  const AccelerometerNoise back = AccelerometerNoiseOf(imu);
  EXPECT_DOUBLE_EQ(back.specific_force, noise.specific_force);
  EXPECT_DOUBLE_EQ(back.bias_walk, noise.bias_walk);
  EXPECT_DOUBLE_EQ(back.initial_bias, noise.initial_bias);
  EXPECT_DOUBLE_EQ(back.bias_bound, noise.bias_bound);
  EXPECT_DOUBLE_EQ(imu.state_lower[AccelerometerModel::kBias], -noise.bias_bound);
  // New levels replace the options' own; without the accelerometer the
  // options are the plain ones again.
  EXPECT_DOUBLE_EQ(AccelerometerNoiseOf(WithAccelerometer(imu, {0.9})).specific_force, 0.9);
  const EstimatorOptions back_plain = WithoutAccelerometer(imu);
  EXPECT_EQ(back_plain.model, plain.model);
  EXPECT_EQ(back_plain.measurement_weight, plain.measurement_weight);
  EXPECT_EQ(back_plain.process_weight, plain.process_weight);
  EXPECT_EQ(back_plain.arrival_weight, plain.arrival_weight);
  EXPECT_EQ(back_plain.state_lower, plain.state_lower);

  // A force rate: its noise is the force's per kForceRateNoiseTime, its
  // initial uncertainty the force's per second, unbounded.
  const EstimatorOptions rate = WithForceModel(plain, ForceModel::kForceRate);
  ASSERT_TRUE(rate.IsValid(&error)) << error;
  EXPECT_DOUBLE_EQ(rate.process_weight[11],
                   plain.process_weight[8] * kForceRateNoiseTime * kForceRateNoiseTime);
  EXPECT_DOUBLE_EQ(rate.arrival_weight[11], plain.arrival_weight[8]);
  EXPECT_TRUE(std::isinf(rate.state_upper[11]));
  EXPECT_EQ(WithForceModel(rate, ForceModel::kGaussMarkov).process_weight, plain.process_weight);

  EstimatorOptions misfit = plain;
  misfit.process_weight.resize(5);
  try {
    WithForceModel(misfit, ForceModel::kForceRate);
    ADD_FAILURE() << "options that do not fit their model were moved";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "process_weight has 5 entries, the options' model needs 9");
  }
}

TEST(EstimatorModel, NoiseLevelsKeepTheAccelerometersWeights) {
  const EstimatorOptions imu = WithAccelerometer(DefaultEstimatorOptions(1.5), {0.4});
  NoiseLevels levels = NoiseLevelsOf(imu);
  EXPECT_EQ(levels[NoiseLevels::kPositionZ],
            NoiseLevelsOf(WithoutAccelerometer(imu))[NoiseLevels::kPositionZ]);
  levels[NoiseLevels::kVelocityZ] = 0.3;
  const EstimatorOptions tuned = WithNoiseLevels(imu, levels);
  EXPECT_DOUBLE_EQ(tuned.measurement_weight[5], 1.0 / (0.3 * 0.3));
  EXPECT_DOUBLE_EQ(AccelerometerNoiseOf(tuned).specific_force, 0.4);
  EXPECT_DOUBLE_EQ(AccelerometerNoiseOf(tuned).bias_walk, AccelerometerNoiseOf(imu).bias_walk);
}

}  // namespace
}  // namespace proxima
