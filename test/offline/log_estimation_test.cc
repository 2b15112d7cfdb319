// The estimators against the simulator's true external force.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "proxima/closed_loop/simulation.h"
#include "proxima/models/state_layout.h"
#include "proxima/offline/log_estimation.h"

namespace proxima {
namespace {

constexpr double kStepTime = 6.0;

SimulationOptions StepFlight(const Eigen::Vector3d& step) {
  SimulationOptions o;
  o.plant.proximity.ceiling_model = CeilingModel::kNone;
  o.plant.proximity.ground_effect = false;
  o.duration = 12.0;
  o.force_step = step;
  o.force_step_time = kStepTime;
  return o;
}

LogEstimationOptions EstimateOptions(EstimatorKind kind, EstimationMode mode, double rate) {
  LogEstimationOptions o;
  o.estimator = kind;
  o.mode = mode;
  o.mass = 1.4;
  o.rate = rate;
  o.estimator_options.compute_covariance = mode == EstimationMode::kFilter;
  return o;
}

LogEstimationResult Estimate(const FlightLog& log, EstimatorKind kind,
                             EstimationMode mode = EstimationMode::kFilter, double rate = 100.0) {
  return EstimateLog(log, EstimateOptions(kind, mode, rate));
}

struct StepResponse {
  double rise_time;  // after the step, to 90 % of it
  double bias;       // mean error from 3 s after the step
  double noise;      // standard deviation of the error there
};

StepResponse Response(const FlightLog& estimate, const char* axis, double step) {
  const auto& t = estimate.Column("t");
  const auto& f = estimate.Column(axis);
  const auto& truth = estimate.Column(std::string(axis) + "_true");
  StepResponse r{std::nan(""), 0.0, 0.0};
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= kStepTime && std::abs(f[k] - truth[k]) <= 0.1 * std::abs(step)) {
      r.rise_time = t[k] - kStepTime;
      break;
    }
  }
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < kStepTime + 3.0) continue;
    const double e = f[k] - truth[k];
    sum += e;
    sum2 += e * e;
    ++n;
  }
  r.bias = sum / n;
  r.noise = std::sqrt(std::max(0.0, sum2 / n - r.bias * r.bias));
  return r;
}

TEST(EstimatorSimulation, MheTracksAForceStepQuicklyAndWithoutBias) {
  const FlightLog log = Simulate(StepFlight({1.0, 0.0, -1.0})).log;
  const LogEstimationResult result = Estimate(log, EstimatorKind::kMhe);
  for (const auto& [axis, step] : {std::pair{"fx", 1.0}, std::pair{"fz", -1.0}}) {
    const StepResponse r = Response(result.estimate, axis, step);
    EXPECT_LT(r.rise_time, 0.3) << axis;
    EXPECT_LT(std::abs(r.bias), 0.05) << axis;
    EXPECT_LT(r.noise, 0.05) << axis;
  }
  EXPECT_EQ(result.summary.solver_failures, 0);
  EXPECT_EQ(result.summary.resets, 1);
}

// Every force model, in both estimators, tracks the step without bias (a
// Gauss-Markov force with a long time constant: a short one pulls a lasting
// force towards zero, checked below); the MHE and the EKF agree (the model
// is nearly linear at these tilts).
class EveryForceModel : public ::testing::TestWithParam<ForceModel> {};

TEST_P(EveryForceModel, TracksAForceStepInTheMheAndTheEkf) {
  const FlightLog log = Simulate(StepFlight({1.0, 0.0, -1.0})).log;
  double rms[2][3];
  for (EstimatorKind kind : {EstimatorKind::kMhe, EstimatorKind::kEkf}) {
    LogEstimationOptions o = EstimateOptions(kind, EstimationMode::kFilter, 100.0);
    o.estimator_options = WithForceModel(o.estimator_options, GetParam());
    o.estimator_options.force_time_constant = 30.0;
    const LogEstimationResult result = EstimateLog(log, o);
    for (const auto& [axis, step] : {std::pair{"fx", 1.0}, std::pair{"fz", -1.0}}) {
      const StepResponse r = Response(result.estimate, axis, step);
      EXPECT_LT(r.rise_time, 0.3) << axis << " " << EstimatorKindName(kind);
      EXPECT_LT(std::abs(r.bias), 0.05) << axis << " " << EstimatorKindName(kind);
    }
    EXPECT_EQ(result.summary.solver_failures, 0);
    for (int a = 0; a < 3; ++a) rms[kind == EstimatorKind::kEkf][a] = result.summary.rms_error[a];
  }
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(rms[0][a], rms[1][a], 0.1 * rms[1][a]) << a;
}

TEST(EstimatorSimulation, AShortGaussMarkovTimeConstantPullsALastingForceToZero) {
  const FlightLog log = Simulate(StepFlight({1.0, 0.0, 0.0})).log;
  LogEstimationOptions o = EstimateOptions(EstimatorKind::kMhe, EstimationMode::kFilter, 100.0);
  o.estimator_options = WithForceModel(o.estimator_options, ForceModel::kGaussMarkov);
  o.estimator_options.force_time_constant = 1.0;
  const StepResponse r = Response(EstimateLog(log, o).estimate, "fx", 1.0);
  EXPECT_LT(r.bias, -0.05);
  EXPECT_GT(r.bias, -0.2);
}

INSTANTIATE_TEST_SUITE_P(Models, EveryForceModel,
                         ::testing::Values(ForceModel::kRandomWalk, ForceModel::kForceRate,
                                           ForceModel::kGaussMarkov),
                         [](const auto& model) {
                           std::string name = ForceModelName(model.param);
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

TEST(EstimatorSimulation, TracksAtOtherLogRates) {
  for (double log_rate : {50.0, 250.0}) {
    SimulationOptions o = StepFlight({0.0, 0.0, 1.5});
    o.controller_rate = log_rate;
    const FlightLog log = Simulate(o).log;
    for (double rate : {100.0, 0.0}) {  // decimated, and every sample
      const StepResponse r = Response(
          Estimate(log, EstimatorKind::kMhe, EstimationMode::kFilter, rate).estimate, "fz", 1.5);
      EXPECT_LT(r.rise_time, 0.3) << log_rate << " Hz log, rate " << rate;
      EXPECT_LT(std::abs(r.bias), 0.05) << log_rate << " Hz log, rate " << rate;
    }
  }
}

TEST(EstimatorSimulation, SmoothingBeatsFiltering) {
  const FlightLog log = Simulate(StepFlight({1.0, 0.0, -1.0})).log;
  const auto filtered = Estimate(log, EstimatorKind::kMhe).summary;
  const auto smoothed = Estimate(log, EstimatorKind::kMhe, EstimationMode::kSmooth).summary;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LT(smoothed.rms_error[axis], 0.8 * filtered.rms_error[axis]) << axis;
  }
  EXPECT_EQ(Estimate(log, EstimatorKind::kMhe, EstimationMode::kSmooth).estimate.num_rows(),
            Estimate(log, EstimatorKind::kMhe).estimate.num_rows());
}

// Under the ceiling with the PID (which bounces at 6 cm and sticks at 1 cm):
// small RMS error against f*_true, and the MHE at least as accurate as the
// EKF (the two coincide on a linear problem; the tolerance is for ties).
class UnderCeiling : public ::testing::TestWithParam<double> {};

TEST_P(UnderCeiling, MheIsAccurateAndNoWorseThanTheEkf) {
  SimulationOptions o;
  o.approach.target_distance = GetParam();
  const FlightLog log = Simulate(o).log;
  const auto mhe = Estimate(log, EstimatorKind::kMhe).summary;
  const auto ekf = Estimate(log, EstimatorKind::kEkf).summary;
  const double bar[3] = {0.04, 0.04, GetParam() > 0.03 ? 0.08 : 0.12};
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LT(mhe.rms_error[axis], bar[axis]) << axis;
    EXPECT_LE(mhe.rms_error[axis], ekf.rms_error[axis] * (1.0 + 1e-3)) << axis;
  }
}

INSTANTIATE_TEST_SUITE_P(Distances, UnderCeiling, ::testing::Values(0.06, 0.01));

TEST(EstimatorSimulation, RobustLossRejectsMotionCaptureGlitches) {
  SimulationOptions o = StepFlight({1.0, 0.0, -1.0});
  o.mocap.outlier_probability = 0.02;
  const FlightLog log = Simulate(o).log;
  const auto mhe = Estimate(log, EstimatorKind::kMhe).summary;
  const auto ekf = Estimate(log, EstimatorKind::kEkf).summary;
  EXPECT_LT(mhe.rms_error[1], 0.8 * ekf.rms_error[1]);
  EXPECT_LT(mhe.rms_error[0], ekf.rms_error[0]);
  EXPECT_LT(mhe.rms_error[2], ekf.rms_error[2]);
}

TEST(EstimatorSimulation, BoundsHoldAndAreReported) {
  // -8 N down is beyond the paper's bound of -6 N on Fz, and well inside
  // the default's -2 m g.
  const FlightLog log = Simulate(StepFlight({0.0, 0.0, -8.0})).log;
  for (EstimatorKind kind : {EstimatorKind::kMhe, EstimatorKind::kEkf}) {
    const LogEstimationResult free = Estimate(log, kind);
    EXPECT_EQ(free.summary.on_bound, 0) << static_cast<int>(kind);
    const StepResponse step = Response(free.estimate, "fz", -8.0);
    EXPECT_LT(std::abs(step.bias), 0.05) << static_cast<int>(kind);
    EXPECT_LT(step.rise_time, 0.3) << static_cast<int>(kind);
    LogEstimationOptions paper_bounds = EstimateOptions(kind, EstimationMode::kFilter, 100.0);
    paper_bounds.estimator_options.state_lower[state::kFz] = -6.0;
    paper_bounds.estimator_options.state_upper[state::kFz] = 2.0;
    const LogEstimationResult r = EstimateLog(log, paper_bounds);
    const auto& fz = r.estimate.Column("fz");
    const auto& t = r.estimate.Column("t");
    const auto& on_bound = r.estimate.Column("on_bound");
    int late = 0, late_on_bound = 0;
    for (size_t k = 0; k < fz.size(); ++k) {
      EXPECT_GE(fz[k], -6.0 - 1e-9);
      EXPECT_LE(fz[k], 2.0 + 1e-9);
      if (t[k] > kStepTime + 1.0) {
        ++late;
        late_on_bound += on_bound[k] > 0.5;
      }
    }
    EXPECT_GT(late_on_bound, 0.9 * late) << static_cast<int>(kind);
    EXPECT_GT(r.summary.on_bound, 0);
  }
}

TEST(EstimatorSimulation, GapsResetAndShortDropoutsDoNot) {
  const FlightLog full = Simulate(StepFlight({1.0, 0.0, 0.0})).log;
  // Drop 0.1 s (kept, intervals carry their dt) and 0.5 s (a reset).
  FlightLog gappy;
  for (const auto& name : full.column_names()) gappy.AddColumn(name);
  const auto& t = full.Column("t");
  for (size_t r = 0; r < full.num_rows(); ++r) {
    if ((t[r] > 4.0 && t[r] < 4.1) || (t[r] > 9.0 && t[r] < 9.5)) continue;
    std::vector<double> row;
    for (const auto& name : full.column_names()) row.push_back(full.Column(name)[r]);
    gappy.AppendRow(row);
  }
  const LogEstimationResult r = Estimate(gappy, EstimatorKind::kMhe);
  EXPECT_EQ(r.summary.resets, 2);  // the first sample and the long gap
  EXPECT_EQ(r.summary.solver_failures, 0);
  const auto& fx = r.estimate.Column("fx");
  EXPECT_NEAR(fx.back(), 1.0, 0.1);
}

TEST(LogEstimation, MissingMassIsAClearError) {
  const FlightLog log = Simulate(StepFlight({0.0, 0.0, 0.0})).log;
  LogEstimationOptions o;
  try {
    EstimateLog(log, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos);
  }
}

}  // namespace
}  // namespace proxima
