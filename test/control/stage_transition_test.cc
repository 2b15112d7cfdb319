#include "proxima/control/internal/stage_transition.h"

#include <gtest/gtest.h>

namespace proxima {
namespace {

using internal::StageTransition;
using StateMatrix = Eigen::Matrix<double, 6, 6>;

StateMatrix DoubleIntegrator(double h) {
  StateMatrix a = StateMatrix::Identity();
  a.topRightCorner<3, 3>().diagonal().setConstant(h);
  return a;
}

// The structured products against Eigen's dense ones: equal bit for bit
// (the structure only skips exact zeros and unit factors), for a double
// integrator and for transitions that are not one (dense products).
void ExpectProductsAsDense(const StateMatrix& a, bool double_integrator) {
  StageTransition<6> transition;
  transition.Classify(a);
  EXPECT_EQ(transition.double_integrator(), double_integrator);
  const Eigen::Matrix<double, 4, 6> m = Eigen::Matrix<double, 4, 6>::Random();
  const StateMatrix p = StateMatrix::Random();
  const Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Random();
  const Eigen::Matrix<double, 4, 6> ma = m * a;
  const StateMatrix pa = p * a, ap = a * p, atp = a.transpose() * p;
  const Eigen::Matrix<double, 6, 1> av = a * v, atv = a.transpose() * v;
  EXPECT_TRUE((transition.RightOf(a, m).array() == ma.array()).all());
  EXPECT_TRUE((transition.RightOf(a, p).array() == pa.array()).all());
  EXPECT_TRUE((transition.Times(a, p).array() == ap.array()).all());
  EXPECT_TRUE((transition.Times(a, v).array() == av.array()).all());
  EXPECT_TRUE((transition.TransposeTimes(a, p).array() == atp.array()).all());
  EXPECT_TRUE((transition.TransposeTimes(a, v).array() == atv.array()).all());
}

TEST(StageTransition, DoubleIntegratorProductsEqualTheDenseOnes) {
  for (double h : {0.01, 0.0, -0.3, 1e-7}) ExpectProductsAsDense(DoubleIntegrator(h), true);
}

TEST(StageTransition, OtherTransitionsAreMultipliedDensely) {
  StateMatrix drag = DoubleIntegrator(0.01);
  drag(3, 3) = 0.999;  // a velocity's damping
  ExpectProductsAsDense(drag, false);
  StateMatrix ceiling = DoubleIntegrator(0.01);
  ceiling(5, 2) = 1e-4;  // a force that depends on the height
  ExpectProductsAsDense(ceiling, false);
  StateMatrix steps = DoubleIntegrator(0.01);
  steps(1, 4) = 0.02;  // a different step per axis
  ExpectProductsAsDense(steps, false);
  ExpectProductsAsDense(StateMatrix::Random(), false);
}

}  // namespace
}  // namespace proxima
