// The noise tuner on data drawn from its own model (an oracle: maximum
// likelihood must find the levels within its claimed uncertainty), its
// statuses, and the MHE it tunes. The NoiseTuningOracle cases fit minutes
// of data; ./test.sh runs them in the normal build only (50 times slower
// under the sanitizers; the other cases and the CLI's tuning cover the same
// code there).
#include "proxima/estimation/noise_tuning.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "proxima/estimation/moving_horizon_estimator.h"
#include "proxima/models/constants.h"
#include "proxima/models/integrators.h"
#include "proxima/models/translational_model.h"

namespace proxima {
namespace {

using L = NoiseLevels;
constexpr double kMass = 1.2;

struct Data {
  std::vector<double> t;
  std::vector<TuningMeasurement> y;
};

NoiseLevels TrueLevels() {
  NoiseLevels l;
  l[L::kPositionXy] = 1e-3;
  l[L::kPositionZ] = 3e-3;
  l[L::kVelocityXy] = 1e-2;
  l[L::kVelocityZ] = 2e-2;
  l[L::kThrust] = 0.15;
  l[L::kAttitude] = 0.01;
  l[L::kPositionProcess] = 1e-4;
  l[L::kVelocityProcessXy] = 1e-3;
  l[L::kVelocityProcessZ] = 2e-3;
  l[L::kForceProcessXy] = 0.05;
  l[L::kForceProcessZ] = 0.02;
  return l;
}

// How the drawn force evolves (besides its random walk of the levels).
struct ForceDynamics {
  ForceModel model = ForceModel::kRandomWalk;
  double time_constant = 1.0;  // Gauss-Markov [s]
};

// The state [p, v, F] (and dF) stepped by the force model's own discrete
// map from the true inputs, with the estimators' process noise per interval
// (levels by state: the force rate's from the last three); measured inputs
// and states carry white noise.
template <class Model>
Data DrawWith(const Model& model, const NoiseLevels& l, double duration, double dt, unsigned seed) {
  constexpr int nx = Model::kNumStates;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const DiscreteDynamics<Model> dynamics(IntegratorKind::kGaussLegendre4,
                                         IntegratorOptions::WithSteps(2), model);
  const auto parameters = MakeModelParameters(kMass);
  EstimatorOptions levels =
      WithNoiseLevels(WithForceModel(DefaultEstimatorOptions(kMass),
                                     nx == 12 ? ForceModel::kForceRate : ForceModel::kRandomWalk),
                      l);
  const Eigen::VectorXd process_sigma = levels.process_weight.cwiseInverse().cwiseSqrt();
  Eigen::Matrix<double, nx, 1> x = Eigen::Matrix<double, nx, 1>::Zero(), next;
  x.template segment<3>(state::kForce) << 0.3, -0.2, 0.5;
  Data d;
  const int steps = static_cast<int>(duration / dt);
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    // Varied thrust and attitude, so that their noise is told apart from
    // the velocity's.
    const double u[4] = {kMass * kGravity * (1.0 + 0.25 * std::sin(0.7 * t)),
                         0.3 * std::sin(0.9 * t), 0.3 * std::sin(0.5 * t + 1.0),
                         0.5 * std::sin(0.2 * t)};
    TuningMeasurement y;
    y.tail<3>().setConstant(std::nan(""));  // no accelerometer
    for (int i = 0; i < 3; ++i) {
      y[i] = x[i] + l[i == 2 ? L::kPositionZ : L::kPositionXy] * n(rng);
      y[3 + i] = x[3 + i] + l[i == 2 ? L::kVelocityZ : L::kVelocityXy] * n(rng);
    }
    y[6] = u[0] + l[L::kThrust] * n(rng);
    for (int i = 1; i < 4; ++i) y[6 + i] = u[i] + l[L::kAttitude] * n(rng);
    d.t.push_back(t);
    d.y.push_back(y);
    EXPECT_TRUE(dynamics.Step(x.data(), u, parameters.data(), dt, next.data()));
    for (int i = 0; i < nx; ++i) x[i] = next[i] + process_sigma[i] * n(rng);
  }
  return d;
}

Data Draw(const NoiseLevels& l, double duration, double dt, unsigned seed,
          ForceDynamics force = {}) {
  if (force.model == ForceModel::kForceRate) {
    return DrawWith(ForceRateModel(), l, duration, dt, seed);
  }
  if (force.model == ForceModel::kGaussMarkov) {
    return DrawWith(GaussMarkovForceModel{force.time_constant}, l, duration, dt, seed);
  }
  return DrawWith(TranslationalModel(), l, duration, dt, seed);
}

NoiseTuningOptions Options() {
  NoiseTuningOptions o;
  o.mass = kMass;
  return o;
}

TEST(NoiseTuningOracle, FindsTheLevelsOfItsOwnModelWithinItsUncertainty) {
  const NoiseLevels truth = TrueLevels();
  const Data d = Draw(truth, 120.0, 0.01, 7);
  const NoiseTuningResult r =
      TuneNoiseLevels(d.t, d.y, NoiseLevelsOf(DefaultEstimatorOptions(kMass)), Options());
  ASSERT_TRUE(r.usable());
  int identified = 0;
  for (int i = 0; i < L::kCount; ++i) {
    EXPECT_EQ(r.on_bound[i], 0) << L::Name(i);
    if (!(r.log_sigma[i] < std::log(1.5))) continue;
    ++identified;
    const double error = std::log(r.levels[i] / truth[i]);
    EXPECT_LT(std::abs(error), 4.0 * r.log_sigma[i]) << L::Name(i) << " " << r.levels[i];
    EXPECT_LT(std::abs(error), std::log(1.5)) << L::Name(i);
  }
  EXPECT_GE(identified, 9);
  // Used all 12 000 samples (below max_samples) but the first 0.5 s.
  EXPECT_EQ(r.samples_used, 12000 - 50);
  EXPECT_EQ(r.segments, 1);
  // Innovations of the right model are white with unit variance.
  for (const InnovationCheck& c : r.innovations) {
    EXPECT_NEAR(c.nis, 1.0, 0.1);
    EXPECT_LT(std::abs(c.autocorrelation), 0.1);
  }
  // Thrust and attitude noise reach the velocity as the velocity's own
  // process noise does, told apart only by the slow change of the tilt and
  // the thrust: they may stay poorly identified; nothing else may.
  EXPECT_NE(r.status, NoiseTuningStatus::kInconsistent);
  EXPECT_NE(r.status, NoiseTuningStatus::kFailed);
  for (const std::string& m : r.messages) {
    EXPECT_TRUE(m.find("thrust") == 0 || m.find("attitude") == 0 || m.find("velocity_process") == 0)
        << m;
  }

  // The data's own force model wins the comparison by BIC.
  EXPECT_EQ(r.force_model, ForceModel::kRandomWalk);
  ASSERT_EQ(r.fits.size(), 3u);
  for (const ForceModelFit& fit : r.fits) EXPECT_TRUE(fit.fitted);

  // The maximum: started at the truth, it ends where it ended from the
  // preset, within a likelihood unit (a chi-square with 11 degrees of
  // freedom spreads by tens).
  NoiseTuningOptions random_walk = Options();
  random_walk.force_models = {ForceModel::kRandomWalk};
  const NoiseTuningResult from_truth = TuneNoiseLevels(d.t, d.y, truth, random_walk);
  EXPECT_LE(from_truth.initial_log_likelihood, from_truth.log_likelihood + 1e-6);
  EXPECT_NEAR(from_truth.log_likelihood, r.fits[0].log_likelihood, 1.0);
}

TEST(NoiseTuningOracle, ChoosesTheForceRateForASmoothForce) {
  NoiseLevels truth = TrueLevels();
  truth[L::kForceProcessXy] = truth[L::kForceProcessZ] = 2e-3;  // little jump,
  truth[L::kForceRateProcessXy] = 0.3;                          // much drift
  truth[L::kForceRateProcessZ] = 0.2;
  const Data d = Draw(truth, 120.0, 0.01, 11, {ForceModel::kForceRate});
  const NoiseTuningResult r =
      TuneNoiseLevels(d.t, d.y, NoiseLevelsOf(DefaultEstimatorOptions(kMass)), Options());
  ASSERT_TRUE(r.usable());
  EXPECT_EQ(r.force_model, ForceModel::kForceRate);
  for (int i : {L::kForceRateProcessXy, L::kForceRateProcessZ}) {
    EXPECT_NEAR(std::log(r.levels[i] / truth[i]), 0.0, std::log(1.5)) << L::Name(i);
  }
  // The tuned options carry the model's 12 states.
  const EstimatorOptions o = TunedEstimatorOptions(DefaultEstimatorOptions(kMass), r);
  EXPECT_EQ(o.model.force_model, ForceModel::kForceRate);
  EXPECT_EQ(o.process_weight.size(), 12);
}

TEST(NoiseTuningOracle, ChoosesGaussMarkovAndFindsItsTimeConstant) {
  NoiseLevels truth = TrueLevels();
  truth[L::kForceProcessXy] = 0.08;
  truth[L::kForceProcessZ] = 0.06;
  const double tau = 0.4;
  const Data d = Draw(truth, 120.0, 0.01, 12, {ForceModel::kGaussMarkov, tau});
  const NoiseTuningResult r =
      TuneNoiseLevels(d.t, d.y, NoiseLevelsOf(DefaultEstimatorOptions(kMass)), Options());
  ASSERT_TRUE(r.usable());
  EXPECT_EQ(r.force_model, ForceModel::kGaussMarkov);
  const double error = std::log(r.force_time_constant / tau);
  EXPECT_LT(std::abs(error), 4.0 * r.time_constant_log_sigma) << r.force_time_constant;
  EXPECT_LT(std::abs(error), std::log(1.5)) << r.force_time_constant;
  EXPECT_DOUBLE_EQ(TunedEstimatorOptions(DefaultEstimatorOptions(kMass), r).force_time_constant,
                   r.force_time_constant);
}

TEST(NoiseTuningOracle, LongLogsAreSampledInChunksSpreadOverTheLog) {
  const Data d = Draw(TrueLevels(), 300.0, 0.01, 3);
  NoiseTuningOptions o = Options();
  o.max_samples = 8000;
  o.chunk_duration = 20.0;
  const NoiseTuningResult r = TuneNoiseLevels(d.t, d.y, TrueLevels(), o);
  ASSERT_TRUE(r.usable());
  // Four chunks of 2000 samples, each from a diffuse start.
  EXPECT_EQ(r.samples_used, 4 * (2000 - 50));
  EXPECT_NEAR(r.levels[L::kVelocityXy] / TrueLevels()[L::kVelocityXy], 1.0, 0.1);
}

TEST(NoiseTuning, TooFewSamplesFailWithAReason) {
  const Data d = Draw(TrueLevels(), 2.0, 0.01, 1);
  const NoiseTuningResult r = TuneNoiseLevels(d.t, d.y, TrueLevels(), Options());
  EXPECT_EQ(r.status, NoiseTuningStatus::kFailed);
  ASSERT_FALSE(r.messages.empty());
  EXPECT_NE(r.messages[0].find("only 150 samples"), std::string::npos) << r.messages[0];
  EXPECT_THROW(TunedEstimatorOptions(DefaultEstimatorOptions(), r), std::invalid_argument);
}

TEST(NoiseTuning, GapsSplitTheLogIntoSegments) {
  Data d = Draw(TrueLevels(), 30.0, 0.01, 2);
  for (size_t k = 1000; k < d.t.size(); ++k) d.t[k] += 1.0;  // a 1 s gap
  const NoiseTuningResult r = TuneNoiseLevels(d.t, d.y, TrueLevels(), Options());
  EXPECT_EQ(r.segments, 2);
  EXPECT_EQ(r.samples_used, 3000 - 2 * 50);
}

TEST(NoiseTuningOracle, ALevelBelowItsFloorIsANoteAndTheFloorIsKept) {
  NoiseLevels truth = TrueLevels();
  truth[L::kVelocityXy] = 1e-6;         // far below the floor of 2e-4 m/s, and
  truth[L::kVelocityProcessXy] = 5e-5;  // nothing else blurs the velocity
  truth[L::kAttitude] = 1e-4;
  truth[L::kThrust] = 0.01;
  const Data d = Draw(truth, 60.0, 0.01, 5);
  const NoiseTuningResult r = TuneNoiseLevels(d.t, d.y, TrueLevels(), Options());
  ASSERT_TRUE(r.usable());
  EXPECT_EQ(r.on_bound[L::kVelocityXy], -1);
  EXPECT_NEAR(r.levels[L::kVelocityXy] / DefaultNoiseTuningBounds(kMass).lower[L::kVelocityXy], 1.0,
              1e-9);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("velocity_xy on its floor"), std::string::npos) << r.notes[0];
}

TEST(NoiseTuningOracle, ColouredNoiseIsReportedInconsistent) {
  Data d = Draw(TrueLevels(), 60.0, 0.01, 4);
  // A slowly wandering position error (a first-order filter of white
  // noise, as an onboard estimator's output): not the white noise assumed.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  double wander = 0.0;
  for (auto& y : d.y) {
    wander = 0.98 * wander + 0.002 * n(rng);
    y[0] += wander;
  }
  const NoiseTuningResult r = TuneNoiseLevels(d.t, d.y, TrueLevels(), Options());
  EXPECT_EQ(r.status, NoiseTuningStatus::kInconsistent);
  // x and y share their levels: the wander shows on one or the other.
  bool named = false;
  for (const std::string& m : r.messages) {
    named = named || m.find("position x") == 0 || m.find("position y") == 0;
  }
  EXPECT_TRUE(named);
}

TEST(NoiseTuning, BadInputIsRefused) {
  const Data d = Draw(TrueLevels(), 5.0, 0.01, 1);
  NoiseTuningOptions o = Options();
  o.mass = 0.0;
  EXPECT_THROW(TuneNoiseLevels(d.t, d.y, TrueLevels(), o), std::invalid_argument);
  Data bad = d;
  bad.y[10][3] = std::nan("");  // half a velocity
  EXPECT_THROW(TuneNoiseLevels(bad.t, bad.y, TrueLevels(), Options()), std::invalid_argument);
  bad.y[10].segment<3>(3).setConstant(std::nan(""));  // none: a row between fixes
  EXPECT_NO_THROW(TuneNoiseLevels(bad.t, bad.y, TrueLevels(), Options()));
  bad.y[10][6] = std::nan("");  // an input never is
  EXPECT_THROW(TuneNoiseLevels(bad.t, bad.y, TrueLevels(), Options()), std::invalid_argument);
  bad = d;
  bad.t.pop_back();
  EXPECT_THROW(TuneNoiseLevels(bad.t, bad.y, TrueLevels(), Options()), std::invalid_argument);
}

TEST(NoiseLevels, RoundTripThroughTheWeights) {
  const EstimatorOptions o = WithNoiseLevels(DefaultEstimatorOptions(), TrueLevels());
  const NoiseLevels back = NoiseLevelsOf(o);
  for (int i = 0; i < L::kForceRateProcessXy; ++i) {
    EXPECT_NEAR(back[i] / TrueLevels()[i], 1.0, 1e-12) << L::Name(i);
  }
  EXPECT_EQ(back[L::kForceRateProcessXy], 0.0);  // the random walk has no force rate
  // With a force rate, its levels are the process weights' last three.
  NoiseLevels rate = TrueLevels();
  rate[L::kForceRateProcessXy] = 2.0;
  rate[L::kForceRateProcessZ] = 3.0;
  const EstimatorOptions r =
      WithNoiseLevels(WithForceModel(DefaultEstimatorOptions(), ForceModel::kForceRate), rate);
  ASSERT_EQ(r.process_weight.size(), 12);
  EXPECT_DOUBLE_EQ(r.process_weight[9], 0.25);
  EXPECT_DOUBLE_EQ(r.process_weight[11], 1.0 / 9.0);
  EXPECT_DOUBLE_EQ(NoiseLevelsOf(r)[L::kForceRateProcessZ], 3.0);
  // Asking again for the model it has keeps its own rate weights.
  EXPECT_EQ(WithForceModel(r, ForceModel::kForceRate).process_weight, r.process_weight);
  EXPECT_EQ(WithForceModel(r, ForceModel::kRandomWalk).process_weight.size(), 9);
  EXPECT_DOUBLE_EQ(o.measurement_weight[2], 1.0 / (3e-3 * 3e-3));  // z position
  EXPECT_DOUBLE_EQ(o.process_weight[8], 1.0 / (0.02 * 0.02));      // z force
}

// Levels on every floor at once still give a well-posed MHE: it runs a
// flight without a solver failure and tracks the force.
TEST(NoiseTuning, TheMheStaysWellPosedWithEveryLevelOnItsFloor) {
  const Data d = Draw(TrueLevels(), 10.0, 0.01, 6);
  NoiseTuningResult floors;
  floors.status = NoiseTuningStatus::kOk;
  floors.levels = DefaultNoiseTuningBounds(kMass).lower;
  const EstimatorOptions o = TunedEstimatorOptions(DefaultEstimatorOptions(kMass), floors);
  MovingHorizonEstimator mhe(o, EstimatorParameters(kMass));
  int failures = 0;
  for (size_t k = 0; k < d.t.size(); ++k) {
    const EstimatorSummary s = mhe.Update(d.t[k], d.y[k].head<10>());
    failures += s.status == EstimatorStatus::kSolverFailure;
    ASSERT_TRUE(s.state.allFinite());
  }
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace proxima
