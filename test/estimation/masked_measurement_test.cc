// Multi-rate samples: an absent entry must count as unmeasured, exactly.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "proxima/estimation/ekf_observer.h"
#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/moving_horizon_estimator.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

constexpr double kMass = 1.4;

// A hover with noisy p, v (every 10th sample) and a specific force.
struct Sample {
  double t;
  Eigen::Matrix<double, 13, 1> y;  // [p, v, a, thrust, roll, pitch, yaw]
  bool has_position;
};

std::vector<Sample> Samples(int n) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Sample> samples;
  for (int k = 0; k < n; ++k) {
    const double t = 0.004 * k;
    Sample s{t, Eigen::Matrix<double, 13, 1>::Zero(), k % 10 == 0};
    s.y.head<3>() << 0.01 * noise(rng), 0.01 * noise(rng), 1.0 + 0.01 * noise(rng);
    s.y.segment<3>(3) << 0.03 * noise(rng), 0.03 * noise(rng), 0.03 * noise(rng);
    s.y.segment<3>(6) << 0.3 * noise(rng), 0.3 * noise(rng), kGravity + 0.3 * noise(rng);
    s.y.tail<4>() << kMass * kGravity + 0.5 * std::sin(t), 0.02 * std::sin(3 * t), 0.01, 0.2;
    samples.push_back(s);
  }
  return samples;
}

// y without the specific force, for the paper's model.
Eigen::Matrix<double, 10, 1> Plain(const Eigen::Matrix<double, 13, 1>& y) {
  Eigen::Matrix<double, 10, 1> plain;
  plain << y.head<6>(), y.tail<4>();
  return plain;
}

template <template <class> class Estimator>
void ExpectAccelerometerMaskedEverywhereIsThePaperModel() {
  const EstimatorOptions plain_options = DefaultEstimatorOptions(kMass);
  const EstimatorOptions options = WithAccelerometer(plain_options);
  Estimator<TranslationalModel> plain(plain_options, EstimatorParameters(kMass));
  Estimator<AccelerometerModel> masked(options, EstimatorParameters(kMass));
  using PlainMask = typename Estimator<TranslationalModel>::MeasurementMask;
  using Mask = typename Estimator<AccelerometerModel>::MeasurementMask;
  for (const Sample& s : Samples(400)) {
    PlainMask plain_mask = PlainMask::Constant(true);
    plain_mask.template head<6>().setConstant(s.has_position);
    Mask mask = Mask::Constant(true);
    mask.template head<6>().setConstant(s.has_position);
    mask.template segment<3>(6).setConstant(false);
    Eigen::Matrix<double, 13, 1> y = s.y;
    y.segment<3>(6).setConstant(std::nan(""));  // absent: never read
    if (!s.has_position) y.head<6>().setConstant(1e9);
    const EstimatorSummary a = plain.Update(s.t, Plain(y), plain_mask);
    const EstimatorSummary b = masked.Update(s.t, y, mask);
    ASSERT_EQ(a.status, b.status) << "t = " << s.t;
    for (int i = 0; i < 9; ++i) {
      ASSERT_NEAR(a.state[i], b.state[i], 1e-7 * (1.0 + std::abs(a.state[i])))
          << "state " << i << " at t = " << s.t;
    }
  }
}

TEST(MaskedMeasurement, AnAbsentAccelerometerIsThePaperModelInTheMhe) {
  ExpectAccelerometerMaskedEverywhereIsThePaperModel<BasicMovingHorizonEstimator>();
}

TEST(MaskedMeasurement, AnAbsentAccelerometerIsThePaperModelInTheEkf) {
  ExpectAccelerometerMaskedEverywhereIsThePaperModel<BasicEkfObserver>();
}

// Every channel present: the masked update is the full-rate update.
TEST(MaskedMeasurement, AFullMaskIsTheFullRateEstimator) {
  const EstimatorOptions options = WithAccelerometer(DefaultEstimatorOptions(kMass));
  BasicMovingHorizonEstimator<AccelerometerModel> full(options, EstimatorParameters(kMass));
  BasicMovingHorizonEstimator<AccelerometerModel> masked(options, EstimatorParameters(kMass));
  for (const Sample& s : Samples(200)) {
    const EstimatorSummary a = full.Update(s.t, s.y);
    const EstimatorSummary b = masked.Update(
        s.t, s.y, BasicMovingHorizonEstimator<AccelerometerModel>::MeasurementMask::Constant(true));
    for (int i = 0; i < 12; ++i) ASSERT_EQ(a.state[i], b.state[i]);
  }
}

// The accelerometer informs the force between position samples: with it the
// force's uncertainty is lower than without it.
TEST(MaskedMeasurement, TheAccelerometerSharpensTheForceBetweenPositionSamples) {
  const EstimatorOptions options = WithAccelerometer(DefaultEstimatorOptions(kMass));
  using Mhe = BasicMovingHorizonEstimator<AccelerometerModel>;
  EstimatorOptions with_covariance = options;
  with_covariance.compute_covariance = true;
  Mhe with(with_covariance, EstimatorParameters(kMass));
  Mhe without(with_covariance, EstimatorParameters(kMass));
  EstimatorSummary a, b;
  for (const Sample& s : Samples(400)) {
    Mhe::MeasurementMask mask = Mhe::MeasurementMask::Constant(true);
    mask.head<6>().setConstant(s.has_position);
    a = with.Update(s.t, s.y, mask);
    mask.segment<3>(6).setConstant(false);
    b = without.Update(s.t, s.y, mask);
  }
  for (int i = 6; i < 9; ++i) EXPECT_LT(a.covariance(i, i), 0.5 * b.covariance(i, i));
}

// An entry that overflows once weighted (1e308 m) is left out and reported;
// the estimate is the one with that entry absent.
template <template <class> class Estimator>
void ExpectAnOverflowingEntryIsLeftOut() {
  using Paper = Estimator<TranslationalModel>;
  const EstimatorOptions options = DefaultEstimatorOptions(kMass);
  Paper overflowing(options, EstimatorParameters(kMass));
  Paper masked(options, EstimatorParameters(kMass));
  int k = 0;
  for (const Sample& s : Samples(150)) {
    Eigen::Matrix<double, 10, 1> y = Plain(s.y);
    typename Paper::MeasurementMask mask = Paper::MeasurementMask::Constant(true);
    const bool bad = k++ == 100;
    if (bad) {
      y[2] = 1e308;
      mask[2] = false;
    }
    const EstimatorSummary a = overflowing.Update(s.t, y);
    const EstimatorSummary b = masked.Update(s.t, y, mask);
    EXPECT_EQ(a.skipped_entries, bad ? 1u << 2 : 0u);
    EXPECT_EQ(b.skipped_entries, 0u);
    ASSERT_NE(a.status, EstimatorStatus::kSolverFailure) << a.message;
    for (int i = 0; i < 9; ++i) ASSERT_EQ(a.state[i], b.state[i]) << i << " at " << s.t;
  }
}

TEST(MaskedMeasurement, AnOverflowingEntryIsLeftOutOfTheMhe) {
  ExpectAnOverflowingEntryIsLeftOut<BasicMovingHorizonEstimator>();
}

TEST(MaskedMeasurement, AnOverflowingEntryIsLeftOutOfTheEkf) {
  ExpectAnOverflowingEntryIsLeftOut<BasicEkfObserver>();
}

}  // namespace
}  // namespace proxima
