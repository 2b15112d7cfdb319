#include "proxima/models/integrators.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "finite_difference.h"
#include "proxima/models/translational_model.h"

namespace proxima {
namespace {

// A nonlinear test model (damped, driven pendulum) for order and Newton tests:
// x = [angle, rate], u = [torque], p = [damping].
struct PendulumModel {
  static constexpr int kNumStates = 2;
  static constexpr int kNumInputs = 1;
  static constexpr int kNumParameters = 1;
  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    using std::sin;
    xdot[0] = x[1];
    xdot[1] = -9.0 * sin(x[0]) - p[0] * x[1] + u[0];
    return true;
  }
};

// Drives one finite-difference and order test over every integrator type.
template <class Integrator>
class IntegratorTest : public ::testing::Test {};
using IntegratorTypes =
    ::testing::Types<ExplicitRk4<TranslationalModel>, GaussLegendre4<TranslationalModel>>;
// The name generator is explicit: clang -Wpedantic rejects an empty variadic.
TYPED_TEST_SUITE(IntegratorTest, IntegratorTypes, ::testing::internal::DefaultNameGenerator);

// Without parameters, GL4 on a model linear in the state composes per-step
// transition matrices instead of pushing Jets through the step: the same
// Jacobians as the Jet path (which Linearize<true> takes) to roundoff.
// With rotor drag the state Jacobian turns with the attitude; without it,
// it is free of the input and GL4 differentiates one model evaluation per
// interval (GaussLegendre4::LinearizeStateInput): both paths are checked.
TYPED_TEST(IntegratorTest, StateInputJacobiansEqualTheJetPath) {
  const TypeParam integrator(TranslationalModel(), IntegratorOptions::WithSteps(3));
  Eigen::Matrix<double, 9, 1> x;
  x << 0.1, -0.2, 1.5, 0.3, -0.4, 0.2, 0.5, -0.3, 1.2;
  Eigen::Vector4d u(14.0, 0.3, -0.2, 0.7);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1.3, 0.4, 0.25), Eigen::Vector3d(1.3, 0, 0)}) {
    SCOPED_TRACE(p[1] > 0.0 ? "with drag" : "without drag");
    double with_p[9], without_p[9];
    DiscreteJacobians<9, 4, 3> full, state_input;
    ASSERT_TRUE(Linearize<true>(integrator, x.data(), u.data(), p.data(), 0.02, with_p, &full));
    ASSERT_TRUE(
        Linearize<false>(integrator, x.data(), u.data(), p.data(), 0.02, without_p, &state_input));
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(with_p[i], without_p[i], 1e-14);
    EXPECT_LE((full.state - state_input.state).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((full.input - state_input.input).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// The paper's model with its linearity hidden: GL4 then runs Newton on the
// stages, the reference for the shortcuts a model linear in the state takes.
struct NewtonOnTheStages {
  static constexpr int kNumStates = TranslationalModel::kNumStates;
  static constexpr int kNumInputs = TranslationalModel::kNumInputs;
  static constexpr int kNumParameters = TranslationalModel::kNumParameters;
  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    return TranslationalModel()(x, u, p, xdot);
  }
};

// Summed, GL4's stages of a model linear in the state make each step
// x+ = x + h D^-1 f(x): the values and Jacobians over several steps equal
// Newton's on the stages, with and without drag.
TEST(GaussLegendre4, AffineStepsEqualNewtonOnTheStages) {
  IntegratorOptions options = IntegratorOptions::WithSteps(3);
  options.newton_tolerance = 1e-15;
  options.max_newton_iterations = 20;
  const GaussLegendre4<TranslationalModel> affine(TranslationalModel(), options);
  const GaussLegendre4<NewtonOnTheStages> newton(NewtonOnTheStages(), options);
  Eigen::Matrix<double, 9, 1> x;
  x << 0.1, -0.2, 1.5, 0.3, -0.4, 0.2, 0.5, -0.3, 1.2;
  const Eigen::Vector4d u(14.0, 0.3, -0.2, 0.7);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1.3, 0.4, 0.25), Eigen::Vector3d(1.3, 0, 0)}) {
    SCOPED_TRACE(p[1] > 0.0 ? "with drag" : "without drag");
    Eigen::Matrix<double, 9, 1> a, b;
    ASSERT_TRUE(affine.Step(x.data(), u.data(), p.data(), 0.05, a.data()));
    ASSERT_TRUE(newton.Step(x.data(), u.data(), p.data(), 0.05, b.data()));
    EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-14);
    DiscreteJacobians<9, 4, 3> fast, reference;
    ASSERT_TRUE(Linearize<false>(affine, x.data(), u.data(), p.data(), 0.05, a.data(), &fast));
    ASSERT_TRUE(Linearize<false>(newton, x.data(), u.data(), p.data(), 0.05, b.data(), &reference));
    EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((fast.state - reference.state).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((fast.input - reference.input).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TYPED_TEST(IntegratorTest, ExactForConstantAccelerationWithoutDrag) {
  const TypeParam integrator;
  Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
  x[state::kVx] = 0.5;
  x[state::kFz] = 1.0;
  const Eigen::Vector4d u(10.0, 0.0, 0.3, 0.0);
  const auto p = MakeModelParameters(1.0);
  double x_next[9];
  const double dt = 0.4;
  ASSERT_TRUE(integrator.Step(x.data(), u.data(), p.data(), dt, x_next));
  const double ax = 10.0 * std::sin(0.3);
  const double az = 10.0 * std::cos(0.3) + 1.0 - kGravity;
  EXPECT_NEAR(x_next[state::kPx], 0.5 * dt + 0.5 * ax * dt * dt, 1e-13);
  EXPECT_NEAR(x_next[state::kPz], 0.5 * az * dt * dt, 1e-13);
  EXPECT_NEAR(x_next[state::kVz], az * dt, 1e-13);
}

// Error of one interval of length dt with n steps against a reference.
template <template <class> class Method, class Model, int N>
double IntervalError(int steps, double dt, const Eigen::Matrix<double, N, 1>& x0, const double* u,
                     const double* p, const Eigen::Matrix<double, N, 1>& reference) {
  IntegratorOptions options;
  options.steps_per_interval = steps;
  const Method<Model> integrator(Model(), options);
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
  EXPECT_TRUE(integrator.Step(x0.data(), u, p, dt, x.data()));
  return (x - reference).norm();
}

template <template <class> class Method>
void ExpectOrderFour() {
  // Pendulum: reference from the same method with many more steps.
  const Eigen::Vector2d x0(1.0, 0.0);
  const double u[1] = {0.5}, p[1] = {0.3};
  const double dt = 1.0;
  Eigen::Vector2d reference;
  {
    IntegratorOptions fine;
    fine.steps_per_interval = 4096;
    const Method<PendulumModel> integrator(PendulumModel(), fine);
    ASSERT_TRUE(integrator.Step(x0.data(), u, p, dt, reference.data()));
  }
  const double e1 = IntervalError<Method, PendulumModel, 2>(16, dt, x0, u, p, reference);
  const double e2 = IntervalError<Method, PendulumModel, 2>(32, dt, x0, u, p, reference);
  const double order = std::log2(e1 / e2);
  EXPECT_NEAR(order, 4.0, 0.3) << "errors " << e1 << " " << e2;

  // Translational model with drag: exact solution is exponential.
  Eigen::Matrix<double, 9, 1> y0 = Eigen::Matrix<double, 9, 1>::Zero();
  y0[state::kVx] = 2.0;
  const double uu[4] = {0.0, 0.0, 0.0, 0.0};
  const auto pp = MakeModelParameters(1.0, RotorDrag::Isotropic(3.0));  // v' = -3 v - g e_z
  const double t = 1.0;
  Eigen::Matrix<double, 9, 1> exact = y0;
  exact[state::kVx] = 2.0 * std::exp(-3.0 * t);
  exact[state::kPx] = 2.0 / 3.0 * (1.0 - std::exp(-3.0 * t));
  const double vz_inf = -kGravity / 3.0;
  exact[state::kVz] = vz_inf * (1.0 - std::exp(-3.0 * t));
  exact[state::kPz] = vz_inf * (t - (1.0 - std::exp(-3.0 * t)) / 3.0);
  const double d1 = IntervalError<Method, TranslationalModel, 9>(8, t, y0, uu, pp.data(), exact);
  const double d2 = IntervalError<Method, TranslationalModel, 9>(16, t, y0, uu, pp.data(), exact);
  EXPECT_NEAR(std::log2(d1 / d2), 4.0, 0.3) << "errors " << d1 << " " << d2;
}

TEST(ExplicitRk4, ConvergesWithOrderFour) { ExpectOrderFour<ExplicitRk4>(); }
TEST(GaussLegendre4, ConvergesWithOrderFour) { ExpectOrderFour<GaussLegendre4>(); }

// The cache a trajectory's intervals share gives each interval what it
// would get alone, and is recomputed when the interval or the parameters
// change (here the mass, then dt).
TEST(GaussLegendre4, IntervalCacheServesEveryIntervalAsAlone) {
  const GaussLegendre4<TranslationalModel> integrator(TranslationalModel(),
                                                      IntegratorOptions::WithSteps(2));
  GaussLegendre4<TranslationalModel>::IntervalCache cache;
  const double masses[] = {1.3, 1.3, 1.3, 0.9, 0.9};
  const double intervals[] = {0.01, 0.01, 0.01, 0.01, 0.02};
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE(k);
    Eigen::Matrix<double, 9, 1> x;
    for (int i = 0; i < 9; ++i) x[i] = 0.3 * std::sin(1.7 * i + k);
    const Eigen::Vector4d u(12.0 + k, 0.1 * k, -0.05 * k, 0.2);
    const Eigen::Vector3d p(masses[k], 0.0, 0.0);
    Eigen::Matrix<double, 9, 1> shared, alone;
    Eigen::Matrix<double, 9, 9> shared_state, alone_state;
    Eigen::Matrix<double, 9, 4> shared_input, alone_input;
    ASSERT_TRUE(integrator.LinearizeStateInput(x.data(), u.data(), p.data(), intervals[k],
                                               shared.data(), &shared_state, &shared_input,
                                               &cache));
    ASSERT_TRUE(integrator.LinearizeStateInput(x.data(), u.data(), p.data(), intervals[k],
                                               alone.data(), &alone_state, &alone_input));
    EXPECT_EQ(shared, alone);
    EXPECT_EQ(shared_state, alone_state);
    EXPECT_EQ(shared_input, alone_input);
    EXPECT_TRUE(cache.Holds(p.data(), intervals[k]));
  }
}

// With rotor drag the state Jacobian turns with the attitude, but not in the
// body axes (StateFrame): one cache of the frame's matrices, filled at the
// first interval's attitude, gives every later interval, at other
// attitudes, what it would get alone (the direct path, one factorisation
// of its own). Each model with a frame; the drag is then removed (the
// cache refills in the world's coordinates).
template <class Model>
class StateFrameTest : public ::testing::Test {};
using ModelsWithFrames =
    ::testing::Types<TranslationalModel, ForceRateModel, GaussMarkovForceModel, AccelerometerModel>;
TYPED_TEST_SUITE(StateFrameTest, ModelsWithFrames, ::testing::internal::DefaultNameGenerator);

TYPED_TEST(StateFrameTest, SharedFrameMatricesServeEveryAttitude) {
  constexpr int n = TypeParam::kNumStates;
  using Vector = Eigen::Matrix<double, n, 1>;
  const DiscreteDynamics<TypeParam> dynamics(IntegratorKind::kGaussLegendre4,
                                             IntegratorOptions::WithSteps(2));
  typename DiscreteDynamics<TypeParam>::IntervalCache cache;
  for (const RotorDrag& drag : {RotorDrag{0.4, 0.15}, RotorDrag{}}) {
    const auto p = MakeModelParameters(1.3, drag);
    for (int k = 0; k < 8; ++k) {
      SCOPED_TRACE("interval " + std::to_string(k) + ", drag " + std::to_string(drag.horizontal));
      Vector x;
      for (int i = 0; i < n; ++i) x[i] = 0.8 * std::sin(1.7 * i + 2.3 * k);
      const Eigen::Vector4d u(12.0 + k, 0.35 * std::sin(k), -0.3 * std::cos(2.0 * k),
                              0.9 * k - 3.0);
      Vector shared, alone, stepped, stepped_alone;
      typename DiscreteDynamics<TypeParam>::Jacobians shared_jacobians, alone_jacobians;
      ASSERT_TRUE(dynamics.LinearizeStateInput(x.data(), u.data(), p.data(), 0.02, shared.data(),
                                               &shared_jacobians, &cache));
      ASSERT_TRUE(dynamics.LinearizeStateInput(x.data(), u.data(), p.data(), 0.02, alone.data(),
                                               &alone_jacobians));
      ASSERT_TRUE(dynamics.Step(x.data(), u.data(), p.data(), 0.02, stepped.data(), &cache));
      ASSERT_TRUE(dynamics.Step(x.data(), u.data(), p.data(), 0.02, stepped_alone.data()));
      EXPECT_LE((shared - alone).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LE((stepped - stepped_alone).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LE((shared_jacobians.state - alone_jacobians.state).cwiseAbs().maxCoeff(), 1e-13);
      EXPECT_LE((shared_jacobians.input - alone_jacobians.input).cwiseAbs().maxCoeff(), 1e-13);
      EXPECT_TRUE(cache.Holds(p.data(), 0.02));
    }
  }
}

TEST(GaussLegendre4, ReportsNewtonFailureOnNonlinearStages) {
  IntegratorOptions options;
  options.max_newton_iterations = 1;
  const GaussLegendre4<PendulumModel> integrator(PendulumModel(), options);
  const double x[2] = {1.0, 0.0}, u[1] = {0.0}, p[1] = {0.0};
  double x_next[2];
  EXPECT_FALSE(integrator.Step(x, u, p, 0.5, x_next));
  options.max_newton_iterations = 20;
  const GaussLegendre4<PendulumModel> patient(PendulumModel(), options);
  EXPECT_TRUE(patient.Step(x, u, p, 0.5, x_next));
}

TEST(GaussLegendre4, OneNewtonIterationIsExactForThePaperModel) {
  IntegratorOptions options;
  options.max_newton_iterations = 1;
  const GaussLegendre4<TranslationalModel> integrator(TranslationalModel(), options);
  Eigen::Matrix<double, 9, 1> x = Eigen::Matrix<double, 9, 1>::Zero();
  x[state::kVx] = 1.0;
  const Eigen::Vector4d u(15.0, 0.1, 0.2, 0.3);
  const auto p = MakeModelParameters(1.4, {0.5, 0.3});
  double x_next[9];
  EXPECT_TRUE(integrator.Step(x.data(), u.data(), p.data(), 0.01, x_next));
}

TEST(GaussLegendre4, SymplecticPendulumKeepsEnergyBetterThanRk4) {
  // Undamped, undriven: GL4 conserves the quadratic invariants' neighbourhood.
  const double u[1] = {0.0}, p[1] = {0.0};
  auto energy = [](const Eigen::Vector2d& s) { return 0.5 * s[1] * s[1] - 9.0 * std::cos(s[0]); };
  IntegratorOptions options;
  options.steps_per_interval = 1;
  const GaussLegendre4<PendulumModel> gl(PendulumModel(), options);
  const ExplicitRk4<PendulumModel> rk(PendulumModel(), options);
  Eigen::Vector2d a(2.0, 0.0), b(2.0, 0.0);
  const double e0 = energy(a);
  for (int k = 0; k < 2000; ++k) {
    Eigen::Vector2d na, nb;
    ASSERT_TRUE(gl.Step(a.data(), u, p, 0.1, na.data()));
    ASSERT_TRUE(rk.Step(b.data(), u, p, 0.1, nb.data()));
    a = na;
    b = nb;
  }
  EXPECT_LT(std::abs(energy(a) - e0), std::abs(energy(b) - e0));
}

TEST(IntegratorOptions, Validates) {
  std::string error;
  EXPECT_TRUE(IntegratorOptions().IsValid(&error));
  IntegratorOptions bad;
  bad.steps_per_interval = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("steps_per_interval"), std::string::npos);
}

}  // namespace
}  // namespace proxima
