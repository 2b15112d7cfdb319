// One finite-difference check of an integrator over a model functor, for
// every model of every library (models, the controller's).
#ifndef PROXIMA_TEST_SUPPORT_DISCRETISATION_CHECK_H_
#define PROXIMA_TEST_SUPPORT_DISCRETISATION_CHECK_H_

#include <cmath>

#include <gtest/gtest.h>

#include "finite_difference.h"
#include "proxima/models/integrators.h"

namespace proxima::testing {

template <class Integrator>
struct ModelOf;
template <template <class> class Integrator, class Model>
struct ModelOf<Integrator<Model>> {
  using type = Model;
};

/// The discrete Jacobians (state, input, parameters) of one step against
/// central differences of the step, at a tilted, moving state with thrust
/// near hover, mass 1.3 kg, drag 0.4 and any further parameters nonzero.
template <class Integrator>
void ExpectDiscreteJacobiansMatchFiniteDifferences(const Integrator& integrator) {
  using Model = typename ModelOf<Integrator>::type;
  constexpr int nx = Model::kNumStates, nu = Model::kNumInputs, np = Model::kNumParameters;
  Eigen::Matrix<double, nx + nu + np, 1> z;
  for (int i = 0; i < nx; ++i) z[i] = 0.4 * std::sin(1.3 * i + 0.2);
  z.template segment<nu>(nx) << 14.0, 0.1, -0.2, 0.7;
  for (int i = 0; i < np; ++i) z[nx + nu + i] = 0.3 * std::cos(0.7 * i + 0.5);
  z[nx + nu] = 1.3;      // mass
  z[nx + nu + 1] = 0.4;  // drag
  const double dt = 0.01;
  double x_next[nx];
  DiscreteJacobians<nx, nu, np> jac;
  ASSERT_TRUE(Linearize(integrator, z.data(), z.data() + nx, z.data() + nx + nu, dt, x_next, &jac));
  const double h = 1e-5;
  const Eigen::MatrixXd numeric = CentralDifference(
      [&](const Eigen::VectorXd& zv) {
        Eigen::VectorXd out(nx);
        EXPECT_TRUE(
            integrator.Step(zv.data(), zv.data() + nx, zv.data() + nx + nu, dt, out.data()));
        return out;
      },
      z, h);
  Eigen::MatrixXd analytic(nx, nx + nu + np);
  analytic << jac.state, jac.input, jac.parameter;
  EXPECT_LE((numeric - analytic).cwiseAbs().maxCoeff(), CentralDifferenceTolerance(h, 20.0));
}

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_SUPPORT_DISCRETISATION_CHECK_H_
