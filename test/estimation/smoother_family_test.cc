// Smooth mode against the filter, with the noise model tuned to each log
// for each force model (as `proxima estimate --mode smooth --force-model M`
// runs): on the estimator family (estimation_family.h) and on an aggressive
// figure-8 at 100 and 400 Hz (aggressive_flight.h), the smoothed force must
// be at least as close to the truth as the causal estimate, every window
// must converge, and no sample may sit on a bound (the truth is far inside).
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "aggressive_flight.h"
#include "estimation_family.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/log_tuning.h"

namespace proxima {
namespace {

using testing::EstimationFamily;
using testing::FamilyFlight;

// A contact with the ceiling is an impulse between two log rows, which the
// rows' sampled f*_true does not show: every estimator sees it, and the
// smoother spreads it before and after where the filter only reacts after.
// Rows within this of a contact's onset are left out of the comparison [s].
constexpr double kImpactMargin = 0.5;

// Vector RMS error from 1 s on, away from the impacts (or, with `near`,
// only within kImpactMargin of them; NaN where no row is).
double RmseAwayFromImpacts(const FlightLog& estimate, const std::vector<double>& impacts,
                           bool near = false) {
  const auto& t = estimate.Column("t");
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    bool near_impact = false;
    for (double impact : impacts) near_impact |= std::abs(t[k] - impact) < kImpactMargin;
    if (t[k] < 1.0 || near_impact != near) continue;
    for (const char* axis : {"x", "y", "z"}) {
      const std::string f = std::string("f") + axis;
      const double e = estimate.Column(f)[k] - estimate.Column(f + "_true")[k];
      sum += e * e;
    }
    ++n;
  }
  return std::sqrt(sum / n);
}

// Filter and smoother on the log, tuned for each force model.
void ExpectSmoothingNeverLoses(const std::string& name, const FlightLog& log, double mass,
                               const std::vector<double>& impacts = {}) {
  for (ForceModel model :
       {ForceModel::kRandomWalk, ForceModel::kForceRate, ForceModel::kGaussMarkov}) {
    const std::string what = name + " " + ForceModelName(model);
    LogTuningOptions tuning;
    tuning.base = DefaultEstimatorOptions(mass);
    tuning.mass = mass;
    tuning.tuning.force_models = {model};
    const LogTuningResult tuned = TuneEstimator(log, tuning);
    ASSERT_TRUE(tuned.tuning.usable()) << what;
    LogEstimationOptions o;
    o.estimator_options = tuned.options;
    o.mass = mass;
    const FlightLog filtered = EstimateLog(log, o).estimate;
    const double filter_rmse = RmseAwayFromImpacts(filtered, impacts);
    o.mode = EstimationMode::kSmooth;
    const LogEstimationResult smoothed = EstimateLog(log, o);
    const double smooth_rmse = RmseAwayFromImpacts(smoothed.estimate, impacts);
    const LogEstimationSummary& s = smoothed.summary;
    std::printf("%-24s %-13s filter %.4f N  smooth %.4f N (%.3f), %d windows, %d not converged\n",
                name.c_str(), ForceModelName(model).c_str(), filter_rmse, smooth_rmse,
                smooth_rmse / filter_rmse, s.windows, s.iteration_limits + s.solver_failures);
    if (!impacts.empty()) {  // what the comparison leaves out, for the record
      std::printf("%-24s %-13s near the impacts: filter %.4f N  smooth %.4f N\n", name.c_str(),
                  ForceModelName(model).c_str(), RmseAwayFromImpacts(filtered, impacts, true),
                  RmseAwayFromImpacts(smoothed.estimate, impacts, true));
    }
    EXPECT_LE(smooth_rmse, filter_rmse) << what;
    EXPECT_GT(s.windows, 0) << what;
    EXPECT_EQ(s.iteration_limits + s.solver_failures, 0) << what;
    EXPECT_EQ(s.on_bound, 0) << what;
  }
}

class SmootherFamily : public ::testing::TestWithParam<FamilyFlight> {};

TEST_P(SmootherFamily, SmoothingNeverLosesToFilteringForAnyForceModel) {
  const FamilyFlight& f = GetParam();
  const FlightLog log = Simulate(testing::FlightOptions(f)).log;
  std::vector<double> impacts;
  const auto& t = log.Column("t");
  const auto& contact = log.Column("contact");
  for (size_t k = 1; k < t.size(); ++k) {
    if (contact[k] > 0.5 && contact[k - 1] < 0.5) impacts.push_back(t[k]);
  }
  ExpectSmoothingNeverLoses(f.name, log, f.mass, impacts);
}

INSTANTIATE_TEST_SUITE_P(Flights, SmootherFamily, ::testing::ValuesIn(EstimationFamily()),
                         [](const auto& flight) { return flight.param.name; });

// Tilted up to 78 deg. Windows started from the model's prediction over
// half a window of unsolved samples (before they started from the EKF)
// ended here at the iteration limit and on the force bounds with the
// force-rate model at 100 Hz: 3.4 N of error against the filter's 1.06 N.
TEST(SmootherAggressiveFlight, SmoothingNeverLosesToFilteringAt100And400Hz) {
  // 20 s at 100 Hz (the failure came after 12 s, at the highest speeds), 12 s at 400 Hz.
  for (const auto& [rate, duration] : {std::pair(100.0, 20.0), std::pair(400.0, 12.0)}) {
    ExpectSmoothingNeverLoses("aggressive_figure8_" + std::to_string(static_cast<int>(rate)),
                              testing::AggressiveFigureEight(rate, duration),
                              testing::kAggressiveFlightMass);
  }
}

}  // namespace
}  // namespace proxima
