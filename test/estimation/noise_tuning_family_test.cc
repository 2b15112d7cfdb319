// The noise tuner on a family of simulated flights that spans vehicles,
// rates, sensors and force signals (estimation_family.h): it must recover
// the levels that made each flight, and the MHE it tunes must track the
// true force as well as the MHE given those levels, better than every
// fixed preset, and far better than a finite difference.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "estimation_family.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/log_tuning.h"

namespace proxima {
namespace {

using testing::EstimationFamily;
using testing::FamilyFlight;
using L = NoiseLevels;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

LogTuningResult Tune(const FlightLog& log, double mass) {
  LogTuningOptions o;
  o.base = DefaultEstimatorOptions(mass);
  o.mass = mass;
  o.rate = 0.0;  // every sample, as the estimates below
  return TuneEstimator(log, o);
}

double Rmse(const FlightLog& log, double mass, const EstimatorOptions& options,
            EstimatorKind kind = EstimatorKind::kMhe) {
  LogEstimationOptions o;
  o.estimator = kind;
  o.estimator_options = options;
  o.mass = mass;
  o.rate = 0.0;
  return testing::ForceRmse(EstimateLog(log, o).estimate);
}

class TunerFamily : public ::testing::TestWithParam<FamilyFlight> {};

// The measurement levels the simulator used, wherever the tuner says they
// are identified; and it must say so for most of them.
TEST_P(TunerFamily, RecoversTheNoiseLevelsItCallsIdentified) {
  const FamilyFlight& f = GetParam();
  const SimulationOptions flight = testing::FlightOptions(f);
  const FlightLog log = Simulate(flight).log;
  const LogTuningResult tuned = Tune(log, f.mass);
  ASSERT_TRUE(tuned.tuning.usable()) << tuned.tuning.messages.front();
  const NoiseLevels truth = testing::TrueNoiseLevels(f, flight, log);
  const double identified = std::log(1.5);
  int checked = 0;
  for (int level : {L::kPositionXy, L::kPositionZ, L::kVelocityXy, L::kVelocityZ}) {
    if (!(tuned.tuning.log_sigma[level] < identified)) continue;
    ++checked;
    const double ratio = tuned.tuning.levels[level] / truth[level];
    EXPECT_GT(ratio, 1.0 / 1.5) << f.name << " " << L::Name(level);
    EXPECT_LT(ratio, 1.5) << f.name << " " << L::Name(level);
  }
  EXPECT_GE(checked, 3) << f.name;
}

INSTANTIATE_TEST_SUITE_P(Flights, TunerFamily, ::testing::ValuesIn(EstimationFamily()),
                         [](const auto& flight) { return flight.param.name; });

// Medians over the family, as a user meets them: the auto-tuned MHE within
// 10 % of the MHE given the true levels, below every preset, at most 0.7
// times the naive 0.2 s finite difference, and no worse than the EKF with
// the same tuning.
TEST(TunerFamilyMedians, TunedMheMatchesTrueLevelsAndBeatsPresetsAndFiniteDifference) {
  const std::vector<std::string> presets = {"default", "fast", "paper", "paper-inverse"};
  std::vector<double> to_truth, to_finite_difference, to_ekf;
  std::vector<std::vector<double>> to_preset(presets.size());
  for (const FamilyFlight& f : EstimationFamily()) {
    const SimulationOptions flight = testing::FlightOptions(f);
    const FlightLog log = Simulate(flight).log;
    const LogTuningResult tuned = Tune(log, f.mass);
    ASSERT_TRUE(tuned.tuning.usable()) << f.name;
    const double auto_rmse = Rmse(log, f.mass, tuned.options);
    const EstimatorOptions true_levels =
        TunedEstimatorOptions(DefaultEstimatorOptions(f.mass), [&] {
          NoiseTuningResult r = tuned.tuning;
          r.levels = testing::TrueNoiseLevels(f, flight, log);
          return r;
        }());
    const double truth_rmse = Rmse(log, f.mass, true_levels);
    const double fd_rmse = testing::FiniteDifferenceRmse(log, f.mass);
    const double ekf_rmse = Rmse(log, f.mass, tuned.options, EstimatorKind::kEkf);
    to_ekf.push_back(auto_rmse / ekf_rmse);
    to_truth.push_back(auto_rmse / truth_rmse);
    to_finite_difference.push_back(auto_rmse / fd_rmse);
    std::printf("%-18s auto %.4f N  true levels %.4f  finite difference %.4f  tuned EKF %.4f",
                f.name.c_str(), auto_rmse, truth_rmse, fd_rmse, ekf_rmse);
    for (size_t p = 0; p < presets.size(); ++p) {
      const double preset_rmse = Rmse(log, f.mass, EstimatorPreset(presets[p], f.mass));
      to_preset[p].push_back(auto_rmse / preset_rmse);
      std::printf("  %s %.4f", presets[p].c_str(), preset_rmse);
    }
    std::printf("\n");
  }
  std::printf(
      "medians: auto / true levels %.3f, auto / finite difference %.3f, "
      "auto / tuned EKF %.3f",
      Median(to_truth), Median(to_finite_difference), Median(to_ekf));
  for (size_t p = 0; p < presets.size(); ++p) {
    std::printf(", auto / %s %.3f", presets[p].c_str(), Median(to_preset[p]));
  }
  std::printf("\n");
  EXPECT_LE(Median(to_truth), 1.10);
  // The MHE at least matches the Kalman filter of the same tuning.
  EXPECT_LE(Median(to_ekf), 1.02);
  EXPECT_LE(Median(to_finite_difference), 0.70);
  for (size_t p = 0; p < presets.size(); ++p) {
    EXPECT_LT(Median(to_preset[p]), 1.0) << presets[p];
  }
}

}  // namespace
}  // namespace proxima
