// The NMPC's interval under a known ceiling: its Jacobians against finite
// differences, and how far holding the gain over an interval departs from
// integrating the continuous proximity model.
#include "proxima/control/ceiling_prediction.h"

#include <cmath>
#include <string>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "finite_difference.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

CeilingKnowledge CeilingAt(double height, CeilingModel form) {
  CeilingKnowledge ceiling;
  ceiling.height = height;
  ceiling.proximity.ceiling_model = form;
  ceiling.proximity.alpha = 1.3;
  return ceiling;
}

// [mass, drag horizontal, drag vertical, F]: a drag, so that every
// Jacobian block is exercised.
Eigen::Matrix<double, ForceParameterizedModel::kNumParameters, 1> Parameters() {
  Eigen::Matrix<double, ForceParameterizedModel::kNumParameters, 1> p;
  p << 1.4, 0.3, 0.1, 0.2, -0.1, 0.8;
  return p;
}

// The Jacobians against forward-mode Jets pushed through the whole map
// (the delivered input, then GL4's Jet path: exact, and independent of the
// chain rule under test), 4 cm below the ceiling where the pull is steep,
// and against central differences 12 cm below, where their truncation is
// small; a tilted state moving up, through every form.
TEST(CeilingIntervalDynamics, JacobiansAreExact) {
  const DiscreteDynamics<ForceParameterizedModel> free_air;
  const GaussLegendre4<ForceParameterizedModel> gl4;
  const auto p = Parameters();
  for (CeilingModel form :
       {CeilingModel::kMomentumTheory, CeilingModel::kInvertedCheesemanBennett}) {
    for (double below : {0.04, 0.12}) {
      SCOPED_TRACE(std::string(CeilingModelName(form)) + " " + std::to_string(below));
      const CeilingKnowledge ceiling = CeilingAt(1.0 + below, form);
      const CeilingIntervalDynamics dynamics(free_air, ceiling);
      Eigen::Matrix<double, 10, 1> z;
      z << 0.1, -0.2, 1.0, 0.05, -0.03, 0.2, 13.0, 0.08, -0.12, 0.4;
      Vector6 next;
      CeilingIntervalDynamics::Jacobians jac;
      ASSERT_TRUE(
          dynamics.LinearizeStateInput(z.data(), z.data() + 6, p.data(), 0.01, next.data(), &jac));
      Eigen::Matrix<double, 6, 10> analytic;
      analytic << jac.state, jac.input;

      using Jet = ceres::Jet<double, 10>;
      Jet zj[10], pj[ForceParameterizedModel::kNumParameters], out[6];
      for (int i = 0; i < 10; ++i) zj[i] = Jet(z[i], i);
      for (int i = 0; i < ForceParameterizedModel::kNumParameters; ++i) pj[i] = Jet(p[i]);
      const Jet delivered[4] = {zj[6] * CeilingThrustGain(ceiling, zj[2], zj[7], zj[8]), zj[7],
                                zj[8], zj[9]};
      ASSERT_TRUE(gl4.Step(zj, delivered, pj, 0.01, out));
      for (int r = 0; r < 6; ++r) {
        EXPECT_NEAR(out[r].a, next[r], 1e-14);
        EXPECT_LE((out[r].v.transpose() - analytic.row(r)).cwiseAbs().maxCoeff(), 1e-12);
      }
      // The height's column carries the ceiling's pull (free air: zero).
      EXPECT_GT(std::abs(jac.state(5, 2)), 1e-3);
      if (below < 0.1) continue;
      const double h = 1e-5;
      const Eigen::MatrixXd numeric = testing::CentralDifference(
          [&](const Eigen::VectorXd& zv) {
            Eigen::VectorXd stepped(6);
            EXPECT_TRUE(dynamics.Step(zv.data(), zv.data() + 6, p.data(), 0.01, stepped.data()));
            return stepped;
          },
          z, h);
      EXPECT_LE((numeric - analytic).cwiseAbs().maxCoeff(),
                testing::CentralDifferenceTolerance(h, 20.0));
    }
  }
}

// Holding the gain over the interval departs from GL4 on the continuous
// model by at most what the gain's change over the interval gives (its
// thrust change acting for dt): approaching 5 mm below the ceiling at
// 5 cm/s, where the pull is steepest, 0.2 mm/s (momentum model) and
// 1.5 mm/s (stress model) in one interval, in proportion to the speed.
TEST(CeilingIntervalDynamics, HeldGainDepartsFromTheContinuousModelByItsChangeOverTheInterval) {
  const DiscreteDynamics<ForceParameterizedModel> free_air;
  const auto p = Parameters();
  for (CeilingModel form :
       {CeilingModel::kMomentumTheory, CeilingModel::kInvertedCheesemanBennett}) {
    SCOPED_TRACE(CeilingModelName(form));
    const CeilingKnowledge ceiling = CeilingAt(1.0, form);
    // The rotors' plane where the vehicle's top is 5 mm below the ceiling.
    const double z = 1.0 - 0.005 - 0.04;
    const CeilingIntervalDynamics held(free_air, ceiling);
    const GaussLegendre4<ProximityAwareModel> continuous(ProximityAwareModel{ceiling});
    const double dt = 0.01, speed = 0.05;
    Vector6 x;
    x << 0.0, 0.0, z, 0.0, 0.0, speed;
    const Eigen::Vector4d u(10.0, 0.0, 0.0, 0.0);
    Vector6 with_held, with_continuous;
    ASSERT_TRUE(held.Step(x.data(), u.data(), p.data(), dt, with_held.data()));
    ASSERT_TRUE(continuous.Step(x.data(), u.data(), p.data(), dt, with_continuous.data()));
    const double gain_change = CeilingThrustGain(ceiling, z + speed * dt, 0.0, 0.0) -
                               CeilingThrustGain(ceiling, z, 0.0, 0.0);
    const double bound = u[0] / p[0] * std::abs(gain_change) * dt;
    const double velocity_error = (with_held - with_continuous).tail<3>().norm();
    EXPECT_GT(velocity_error, 0.0);
    EXPECT_LE(velocity_error, bound);
    EXPECT_LE(velocity_error, form == CeilingModel::kMomentumTheory ? 2e-4 : 2e-3);
    EXPECT_LE((with_held - with_continuous).head<3>().norm(), bound * dt);
  }
}

}  // namespace
}  // namespace proxima
