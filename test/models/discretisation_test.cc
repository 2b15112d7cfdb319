// The discrete Jacobians of every integrator over every force model against
// finite differences (the controller's model has its own test in
// control_test). Apart from integrators_test.cc, so that their Jet
// instantiations compile in parallel with it.
#include <gtest/gtest.h>

#include "discretisation_check.h"
#include "proxima/models/integrators.h"
#include "proxima/models/translational_model.h"

namespace proxima {
namespace {

template <class Discretisation>
class DiscretisationTest : public ::testing::Test {};
using Discretisations =
    ::testing::Types<ExplicitRk4<TranslationalModel>, GaussLegendre4<TranslationalModel>,
                     ExplicitRk4<ForceRateModel>, GaussLegendre4<ForceRateModel>,
                     ExplicitRk4<GaussMarkovForceModel>, GaussLegendre4<GaussMarkovForceModel>>;
TYPED_TEST_SUITE(DiscretisationTest, Discretisations, ::testing::internal::DefaultNameGenerator);

TYPED_TEST(DiscretisationTest, JacobiansMatchFiniteDifferences) {
  testing::ExpectDiscreteJacobiansMatchFiniteDifferences(TypeParam());
}

}  // namespace
}  // namespace proxima
