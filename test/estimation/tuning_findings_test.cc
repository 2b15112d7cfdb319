// The tuner's verdicts: which force model it keeps, and what its
// innovation check counts against a model.
#include <gtest/gtest.h>

#include "tuning_findings.h"

namespace proxima::internal {
namespace {

using L = NoiseLevels;

ForceModelFit Fit(ForceModel model, double bic, std::vector<int> on_ceiling = {},
                  bool consistent = false) {
  ForceModelFit f;
  f.model = model;
  f.fitted = true;
  f.bic = bic;
  f.levels_on_ceiling = std::move(on_ceiling);
  f.consistent = consistent;
  return f;
}

TEST(ForceModelChoice, TheLowestBicWins) {
  const NoiseTuningBounds bounds = DefaultNoiseTuningBounds(1.5);
  const ForceModelChoice c =
      ChooseForceModel({Fit(ForceModel::kRandomWalk, -100.0), Fit(ForceModel::kForceRate, -120.0),
                        Fit(ForceModel::kGaussMarkov, -110.0)},
                       bounds);
  EXPECT_EQ(c.index, 1);
  EXPECT_TRUE(c.notes.empty());
  EXPECT_TRUE(c.failure.empty());
}

TEST(ForceModelChoice, AModelWithALevelOnItsCeilingIsPassedOverForTheNextByBic) {
  const NoiseTuningBounds bounds = DefaultNoiseTuningBounds(1.5);
  ForceModelFit failed = Fit(ForceModel::kGaussMarkov, -500.0);
  failed.fitted = false;  // its optimisation failed: never chosen
  const ForceModelChoice c =
      ChooseForceModel({Fit(ForceModel::kRandomWalk, -130.0, {L::kVelocityZ, L::kPositionZ}),
                        Fit(ForceModel::kForceRate, -120.0), failed},
                       bounds);
  EXPECT_EQ(c.index, 1);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_EQ(c.notes[0],
            "random-walk (BIC -130.0) passed over: it does not fit this log, random-walk puts "
            "velocity_z (2 m/s), position_z (1 m) on the ceiling");
}

TEST(ForceModelChoice, WhiteInnovationsBeatALowerBicFromCorrelatedOnes) {
  const NoiseTuningBounds bounds = DefaultNoiseTuningBounds(1.5);
  const ForceModelChoice c = ChooseForceModel({Fit(ForceModel::kRandomWalk, -100.0, {}, true),
                                               Fit(ForceModel::kForceRate, -120.0, {}, false),
                                               Fit(ForceModel::kGaussMarkov, -90.0, {}, true)},
                                              bounds);
  EXPECT_EQ(c.index, 0);  // the lowest BIC of the consistent fits
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_EQ(c.notes[0],
            "force-rate (BIC -120.0) passed over: its innovations are not white, random-walk's "
            "are (BIC -100.0)");
  // A consistent fit with a level on its ceiling is still passed over.
  const ForceModelChoice d =
      ChooseForceModel({Fit(ForceModel::kRandomWalk, -100.0, {L::kVelocityZ}, true),
                        Fit(ForceModel::kForceRate, -90.0, {}, false)},
                       bounds);
  EXPECT_EQ(d.index, 1);
}

TEST(ForceModelChoice, NoneFitsWhenEveryModelHasALevelOnItsCeiling) {
  const NoiseTuningBounds bounds = DefaultNoiseTuningBounds(1.5);
  const ForceModelChoice c =
      ChooseForceModel({Fit(ForceModel::kRandomWalk, -130.0, {L::kVelocityZ}),
                        Fit(ForceModel::kForceRate, -120.0, {L::kForceRateProcessZ})},
                       bounds);
  EXPECT_EQ(c.index, -1);
  EXPECT_NE(c.failure.find("no force model fits this log: random-walk puts velocity_z (2 m/s) on "
                           "the ceiling; force-rate puts force_rate_process_z"),
            std::string::npos)
      << c.failure;
}

std::array<InnovationCheck, 6> White() {
  std::array<InnovationCheck, 6> checks;
  for (InnovationCheck& c : checks) c = {1.0, 0.05};
  return checks;
}

TEST(InnovationVerdict, WhiteUnitInnovationsAreConsistent) {
  const InnovationVerdict v = JudgeInnovations(White(), LevelBounds{});
  EXPECT_TRUE(v.consistent());
  EXPECT_TRUE(v.messages.empty());
}

TEST(InnovationVerdict, ACorrelatedOrMisscaledChannelIsInconsistent) {
  std::array<InnovationCheck, 6> checks = White();
  checks[5].autocorrelation = 0.9;  // velocity z
  checks[2].nis = 3.0;              // position z
  const InnovationVerdict v = JudgeInnovations(checks, LevelBounds{});
  EXPECT_FALSE(v.consistent());
  ASSERT_EQ(v.messages.size(), 2u);
  EXPECT_EQ(v.messages[0].rfind("position z innovations have a normalised variance of 3.00", 0),
            0u);
  EXPECT_EQ(v.messages[1].rfind("velocity z innovations are correlated (lag-1 +0.90)", 0), 0u);
}

TEST(InnovationVerdict, AChannelBelowItsLevelsFloorIsANoteNotAMisfit) {
  // A PX4 log's position from its own filter: smoother than the floor.
  std::array<InnovationCheck, 6> checks = White();
  checks[0] = checks[1] = {0.01, 1.0};
  LevelBounds bounds{};
  bounds[L::kPositionXy] = -1;
  const InnovationVerdict v = JudgeInnovations(checks, bounds);
  EXPECT_TRUE(v.consistent());
  EXPECT_EQ(v.notes.size(), 2u);
  // Not on its floor, the same channel is a misfit.
  EXPECT_FALSE(JudgeInnovations(checks, LevelBounds{}).consistent());
  // On its floor but with more than the floor's noise: a misfit too.
  checks[0].nis = 3.0;
  EXPECT_FALSE(JudgeInnovations(checks, bounds).consistent());
}

}  // namespace
}  // namespace proxima::internal
