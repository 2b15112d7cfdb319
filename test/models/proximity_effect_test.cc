#include "proxima/models/proximity_effect.h"

#include <cmath>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "proxima/models/ceiling_thrust_gain.h"
#include "proxima/models/rotation.h"
#include "proxima/models/vehicle_parameters.h"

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

// The collective gain is the mean of the plant's per-rotor factors at the
// rotors' heights (X layout, tilted), for both forms.
TEST(CeilingThrustGain, IsTheMeanOfThePlantsRotorFactors) {
  for (CeilingModel form :
       {CeilingModel::kMomentumTheory, CeilingModel::kInvertedCheesemanBennett}) {
    CeilingKnowledge c;
    c.height = 2.0;
    c.proximity.ceiling_model = form;
    c.proximity.alpha = 1.4;
    const double z = 1.93, roll = 0.08, pitch = -0.12, yaw = 0.4;
    const Eigen::Matrix3d r = QuaternionFromEulerZyx(roll, pitch, yaw).toRotationMatrix();
    const RotorGeometry geometry = RotorGeometry::QuadX(c.arm_length);
    double mean = 0.0;
    for (const Eigen::Vector3d& rotor : geometry.positions) {
      const double rotor_z = z + r.row(2).dot(rotor);
      mean += 0.25 * CeilingThrustFactor(c.height - rotor_z, c.rotor_radius, c.proximity);
    }
    EXPECT_NEAR(CeilingThrustGain(c, z, roll, pitch), mean, 1e-14) << CeilingModelName(form);
    EXPECT_GT(mean, 1.0);
  }
  CeilingKnowledge bad;
  bad.rotor_radius = 0.0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
}

// The closed-form gradient is the template's Jets to rounding, for every
// form: far below, steep (4 cm), with some rotors inside the clamp (tilted
// 2 cm below) and all of them (above the ceiling: a zero gradient).
TEST(CeilingThrustGain, ClosedFormGradientIsTheJets) {
  using Jet = ceres::Jet<double, 3>;
  for (CeilingModel form : {CeilingModel::kNone, CeilingModel::kMomentumTheory,
                            CeilingModel::kInvertedCheesemanBennett}) {
    CeilingKnowledge c;
    c.height = 2.0;
    c.proximity.ceiling_model = form;
    c.proximity.alpha = 1.4;
    for (double below : {1.0, 0.04, 0.02, -0.05}) {
      SCOPED_TRACE(CeilingModelName(form) + " " + std::to_string(below));
      const double z = c.height - below, roll = 0.15, pitch = -0.2;
      const Jet jets = CeilingThrustGain(c, Jet(z, 0), Jet(roll, 1), Jet(pitch, 2));
      const CeilingGainWithGradient closed = CeilingThrustGainAndGradient(c, z, roll, pitch);
      EXPECT_NEAR(closed.gain, jets.a, 1e-15 * jets.a);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(closed.gradient[i], jets.v[i], 1e-13 * (1.0 + std::abs(jets.v[i]))) << i;
      }
      if (below < 0.0 || form == CeilingModel::kNone) {
        EXPECT_EQ(closed.gradient, Eigen::Vector3d::Zero());
      } else if (below < 0.05) {
        EXPECT_GT(closed.gradient[0], 1.0);  // the pull grows steeply as the gap closes
      }
    }
  }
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
