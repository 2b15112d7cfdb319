// The controller's prediction model: the force held as a parameter, through
// both integrators, against finite differences (as every force model is).
#include "proxima/control/force_parameterized_model.h"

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

}  // namespace
}  // namespace proxima
