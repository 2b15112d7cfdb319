// The controller's prediction model: the force held as a parameter, through
// both integrators, against finite differences (as every force model is).
#include "proxima/control/force_parameterized_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "discretisation_check.h"

namespace proxima {
namespace {

template <class Discretisation>
class ForceParameterizedDiscretisation : public ::testing::Test {};
using Discretisations =
    ::testing::Types<ExplicitRk4<ForceParameterizedModel>, GaussLegendre4<ForceParameterizedModel>>;
TYPED_TEST_SUITE(ForceParameterizedDiscretisation, Discretisations,
                 ::testing::internal::DefaultNameGenerator);

TYPED_TEST(ForceParameterizedDiscretisation, JacobiansMatchFiniteDifferences) {
  testing::ExpectDiscreteJacobiansMatchFiniteDifferences(TypeParam());
}

// The force parameter acts as the translational model's force state.
TEST(ForceParameterizedModel, EvaluatesTheTranslationalModel) {
  const double x6[6] = {0.1, 0.2, 1.0, 0.3, -0.1, 0.2};
  const double u[4] = {13.0, 0.1, -0.05, 0.3};
  const double p[6] = {1.4, 0.2, 0.1, 0.5, -0.3, 0.8};
  double xdot6[6], x9[9] = {0.1, 0.2, 1.0, 0.3, -0.1, 0.2, 0.5, -0.3, 0.8}, xdot9[9];
  ASSERT_TRUE(ForceParameterizedModel()(x6, u, p, xdot6));
  ASSERT_TRUE(TranslationalModel()(x9, u, p, xdot9));
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(xdot6[i], xdot9[i]);
}

// Under a ceiling 12 cm above the check's state (z = 0.134 m): the pull's
// derivatives through the height and the tilt too, for both forms.
TEST(ProximityAwareModel, JacobiansMatchFiniteDifferences) {
  for (CeilingModel form :
       {CeilingModel::kMomentumTheory, CeilingModel::kInvertedCheesemanBennett}) {
    ProximityAwareModel model;
    model.ceiling.height = 0.4 * std::sin(2.8) + 0.12;
    model.ceiling.proximity.ceiling_model = form;
    model.ceiling.proximity.alpha = 1.3;
    SCOPED_TRACE(CeilingModelName(form));
    testing::ExpectDiscreteJacobiansMatchFiniteDifferences(ExplicitRk4<ProximityAwareModel>(model));
    testing::ExpectDiscreteJacobiansMatchFiniteDifferences(
        GaussLegendre4<ProximityAwareModel>(model));
  }
}

// The commanded thrust times the rotors' mean gain, the rest as without a
// ceiling; far below it, the ceiling-free model.
TEST(ProximityAwareModel, ScalesTheThrustByTheRotorsGain) {
  ProximityAwareModel model;
  model.ceiling.height = 1.08;
  const double x[6] = {0.1, 0.2, 1.0, 0.3, -0.1, 0.2};
  const double u[4] = {13.0, 0.1, -0.05, 0.3};
  const double p[6] = {1.4, 0.2, 0.1, 0.5, -0.3, 0.8};
  const double gain = CeilingThrustGain(model.ceiling, x[2], u[1], u[2]);
  EXPECT_GT(gain, 1.05);
  const double scaled[4] = {13.0 * gain, 0.1, -0.05, 0.3};
  double with[6], without[6];
  ASSERT_TRUE(model(x, u, p, with));
  ASSERT_TRUE(ForceParameterizedModel()(x, scaled, p, without));
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(with[i], without[i]);
  model.ceiling.height = 100.0;  // the pull there: 5e-8 of the thrust
  ASSERT_TRUE(model(x, u, p, with));
  ASSERT_TRUE(ForceParameterizedModel()(x, u, p, without));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(with[i], without[i], 1e-6);
}

}  // namespace
}  // namespace proxima
