// The ceiling experiment: a reduced sweep reproduces the paper's outcomes;
// the plan, the variants and the statistics over seeds.
#include "proxima/closed_loop/ceiling_experiment.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace proxima {
namespace {

const ExperimentAggregate& Find(const CeilingExperimentResult& result, ControllerKind controller,
                                double distance, const std::string& variant = "baseline") {
  for (const ExperimentAggregate& a : result.aggregates) {
    if (a.variant == variant && a.controller == controller && a.distance == distance) return a;
  }
  ADD_FAILURE() << "no aggregate for " << ControllerKindName(controller) << " at " << distance;
  static const ExperimentAggregate none;
  return none;
}

TEST(CeilingExperiment, ReducedSweepReproducesThePapersOutcome) {
  CeilingExperimentOptions options;
  options.distances = {0.16, 0.01, 0.005};
  options.seeds = 1;
  options.base.force_switch_time = 1.0;
  int callbacks = 0;
  // The paper's three controllers and the proximity Force-NMPC at each
  // distance, and the free-air references.
  const CeilingExperimentResult result = RunCeilingExperiment(
      options, [&](const ExperimentRun& run, const SimulationResult& flight, int done, int total) {
        ++callbacks;
        EXPECT_EQ(total, 15);
        EXPECT_LE(done, total);
        EXPECT_GT(flight.log.num_rows(), 1000u) << run.key.Stem();
      });
  EXPECT_EQ(callbacks, 15);
  ASSERT_EQ(result.runs.size(), 15u);
  ASSERT_EQ(result.aggregates.size(), 12u);
  // Closer than the paper: the Force-NMPC touches at 5 mm, its proximity
  // variant holds there.
  EXPECT_GT(Find(result, ControllerKind::kForceNmpc, 0.005).mean_contact_time, 0.1);
  const ExperimentAggregate& closer =
      Find(result, ControllerKind::kForceNmpc, 0.005, ProximityVariant().name);
  EXPECT_EQ(closer.mean_contact_time, 0.0);
  EXPECT_LT(std::abs(closer.mean_distance_error), 0.001);

  // 1 cm: Force-NMPC holds without touching; PID and the nominal NMPC stick.
  const ExperimentAggregate& force = Find(result, ControllerKind::kForceNmpc, 0.01);
  EXPECT_EQ(force.stuck_runs, 0);
  EXPECT_EQ(force.mean_contact_time, 0.0);
  EXPECT_LT(force.mean_position_error, 0.004);
  EXPECT_EQ(Find(result, ControllerKind::kPid, 0.01).stuck_runs, 1);
  EXPECT_EQ(Find(result, ControllerKind::kNmpc, 0.01).stuck_runs, 1);
  // Near the ceiling the rotors need less power to hold than in free air.
  EXPECT_LT(force.mean_power_change, -0.05);
  EXPECT_LT(force.mean_power, Find(result, ControllerKind::kForceNmpc, 0.16).mean_power);
  // 16 cm: nobody sticks; the nominal NMPC keeps an offset the others do not.
  for (ControllerKind c : options.controllers) {
    EXPECT_EQ(Find(result, c, 0.16).stuck_runs, 0) << ControllerKindName(c);
  }
  EXPECT_GT(Find(result, ControllerKind::kNmpc, 0.16).mean_position_error,
            3.0 * Find(result, ControllerKind::kForceNmpc, 0.16).mean_position_error);
  EXPECT_GT(force.nmpc_time.count, 0);
  EXPECT_GT(force.mhe_time.median, 0.0);
}

TEST(CeilingExperiment, PlanCoversEverySettingOncePlusReferences) {
  CeilingExperimentOptions options;
  options.seeds = 2;
  options.variants.push_back(SensitivityVariants({"r-order"}, options.base).front());  // NMPC only
  const std::vector<ExperimentRunKey> plan = PlanCeilingExperiment(options);
  // baseline 6 x 3 x 2, proximity 6 x 1 x 2, r-order 6 x 2 x 2, references 6 x 2.
  EXPECT_EQ(plan.size(), 36u + 12u + 24u + 12u);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    for (std::size_t j = i + 1; j < plan.size(); ++j) {
      EXPECT_NE(plan[i].Stem(), plan[j].Stem());
    }
  }
  EXPECT_EQ(plan.front().Stem(), "baseline_pid_16cm_seed1");
  EXPECT_TRUE(plan.back().is_reference());
}

TEST(CeilingExperiment, SensitivityStudiesNameWhatTheyChange) {
  SimulationOptions base;
  const std::vector<ExperimentVariant> all = SensitivityVariants({"all", "alpha"}, base);
  std::vector<std::string> names;
  for (const ExperimentVariant& v : all) names.push_back(v.name);
  EXPECT_EQ(names, (std::vector<std::string>{"alpha-0.43", "alpha-1.6", "stress", "r-symmetric",
                                             "hover-input"}));
  SimulationOptions changed = base;
  all[0].apply(&changed);
  EXPECT_EQ(changed.plant.proximity.alpha, 0.43);
  all[2].apply(&changed);
  EXPECT_EQ(changed.plant.proximity.ceiling_model, CeilingModel::kInvertedCheesemanBennett);
  EXPECT_FALSE(all[3].Flies(ControllerKind::kPid));
  EXPECT_TRUE(all[3].Flies(ControllerKind::kForceNmpc));
  EXPECT_TRUE(all[2].Flies(ControllerKind::kPid));
  EXPECT_FALSE(ProximityVariant().Flies(ControllerKind::kNmpc));
  // Relative to the base: a base on the hover input gets the equilibrium.
  base.nmpc.nominal_input = NominalInput::kHover;
  EXPECT_EQ(SensitivityVariants({"nominal-input"}, base).front().name, "equilibrium-input");
  EXPECT_THROW(SensitivityVariants({"gravity"}, base), std::invalid_argument);
}

TEST(CeilingExperiment, BadOptionsAreRejectedNamingTheRun) {
  CeilingExperimentOptions options;
  options.distances = {0.16, 0.7};  // beyond the 0.5 m start distance
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("70cm"), std::string::npos) << error;
  EXPECT_NE(error.find("start_distance"), std::string::npos) << error;
  EXPECT_THROW(RunCeilingExperiment(options), std::invalid_argument);
  options.distances = {0.16};
  options.seeds = 0;
  EXPECT_FALSE(options.IsValid(&error));
}

TEST(CeilingExperiment, StatisticsPoolTheSeeds) {
  // Two runs of equal length: pooled moments equal those of all samples.
  std::vector<ExperimentRun> runs(2);
  const double means[2] = {0.002, 0.004}, stds[2] = {0.001, 0.003};
  for (int i = 0; i < 2; ++i) {
    runs[i].key = {"baseline", ControllerKind::kPid, 0.06, i + 1};
    runs[i].summary.mean_position_error = means[i];
    runs[i].summary.std_position_error = stds[i];
    runs[i].summary.ended_stuck = i == 1;
    runs[i].summary.mean_hold_power = 100.0 + i;
    runs[i].power_change = -0.01 * (i + 1);
    runs[i].summary.nmpc_time = {1e-4 * (i + 1), 2e-4 * (i + 1), 3e-4 * (i + 1), 10};
  }
  runs.push_back(runs[0]);
  runs.back().key.variant = "reference";  // not aggregated
  const std::vector<ExperimentAggregate> a = AggregateExperimentRuns(runs);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].runs, 2);
  EXPECT_DOUBLE_EQ(a[0].mean_position_error, 0.003);
  // E[x^2] - E[x]^2 over both halves: (1e-6 + 9e-6) / 2 + (1e-6 + 1e-6) / 2.
  EXPECT_NEAR(a[0].std_position_error, std::sqrt(6e-6), 1e-12);
  EXPECT_EQ(a[0].stuck_runs, 1);
  EXPECT_DOUBLE_EQ(a[0].mean_power, 100.5);
  EXPECT_DOUBLE_EQ(a[0].mean_power_change, -0.015);
  EXPECT_DOUBLE_EQ(a[0].nmpc_time.p99, 4e-4);
  EXPECT_DOUBLE_EQ(a[0].nmpc_time.max, 6e-4);
  EXPECT_EQ(a[0].nmpc_time.count, 20);
}

}  // namespace
}  // namespace proxima
