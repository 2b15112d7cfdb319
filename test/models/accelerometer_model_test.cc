// The accelerometer's outputs in closed form against Jets of the templated
// Output(), with and without rotor drag, over random states and attitudes.
#include "proxima/models/accelerometer_model.h"

#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "proxima/models/autodiff.h"

namespace proxima {
namespace {

constexpr int kNx = AccelerometerModel::kNumStates, kNu = AccelerometerModel::kNumInputs,
              kNy = AccelerometerModel::kNumOutputs;

TEST(AccelerometerModel, ClosedFormOutputJacobiansAreTheJets) {
  const AccelerometerModel model;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const RotorDrag drag : {RotorDrag{}, RotorDrag{0.35, 0.12}}) {
    const auto p = MakeModelParameters(1.3, drag);
    for (int trial = 0; trial < 20; ++trial) {
      double x[kNx], u[kNu];
      for (double& xi : x) xi = 2.0 * unit(rng);
      u[input::kThrust] = 12.0 + unit(rng);
      u[input::kRoll] = 0.6 * unit(rng);
      u[input::kPitch] = 0.6 * unit(rng);
      u[input::kYaw] = 3.0 * unit(rng);

      double y[kNy];
      Eigen::Matrix<double, kNy, kNx> hx;
      Eigen::Matrix<double, kNy, kNu> hu;
      ASSERT_TRUE(model.LinearizeOutput(x, u, p.data(), y, &hx, &hu));

      using Jet = ceres::Jet<double, kNx + kNu>;
      Jet xj[kNx], uj[kNu], pj[parameter::kSize], yj[kNy];
      for (int i = 0; i < kNx; ++i) xj[i] = Jet(x[i], i);
      for (int i = 0; i < kNu; ++i) uj[i] = Jet(u[i], kNx + i);
      for (int i = 0; i < parameter::kSize; ++i) pj[i] = Jet(p[i]);
      ASSERT_TRUE(model.Output(xj, uj, pj, yj));
      for (int i = 0; i < kNy; ++i) {
        SCOPED_TRACE("output " + std::to_string(i) + ", drag " + std::to_string(drag.horizontal));
        EXPECT_NEAR(y[i], yj[i].a, 1e-13);
        EXPECT_LE((hx.row(i).transpose() - yj[i].v.head<kNx>()).cwiseAbs().maxCoeff(), 1e-13);
        EXPECT_LE((hu.row(i).transpose() - yj[i].v.tail<kNu>()).cwiseAbs().maxCoeff(), 1e-13);
      }
      // What the estimators call dispatches to the closed form.
      double y_dispatched[kNy];
      Eigen::Matrix<double, kNy, kNx> hx_dispatched;
      Eigen::Matrix<double, kNy, kNu> hu_dispatched;
      ASSERT_TRUE(
          LinearizeOutputs(model, x, u, p.data(), y_dispatched, &hx_dispatched, &hu_dispatched));
      for (int i = 0; i < kNy; ++i) EXPECT_EQ(y_dispatched[i], y[i]);
      EXPECT_EQ(hx_dispatched, hx);
      EXPECT_EQ(hu_dispatched, hu);
    }
  }
  static_assert(DeclaresOutputJacobians<AccelerometerModel>::value);
}

TEST(AccelerometerModel, ClosedFormRejectsANonPositiveMass) {
  const AccelerometerModel model;
  auto p = MakeModelParameters(0.0);
  double x[kNx] = {}, u[kNu] = {10.0, 0.0, 0.0, 0.0}, y[kNy];
  Eigen::Matrix<double, kNy, kNx> hx;
  Eigen::Matrix<double, kNy, kNu> hu;
  EXPECT_FALSE(model.LinearizeOutput(x, u, p.data(), y, &hx, &hu));
}

}  // namespace
}  // namespace proxima
