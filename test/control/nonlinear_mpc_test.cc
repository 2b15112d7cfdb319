#include "proxima/control/nonlinear_mpc.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>

#include <gtest/gtest.h>
#include <nlopt.hpp>

#include "proxima/models/constants.h"
#include "qp_checks.h"

// Counts heap allocations in this test binary (for the no-allocation test).
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace proxima {
namespace {

using State = NonlinearMpc::State;
constexpr double kMass = 1.4;

State StateOf(double x, double y, double z, double vx = 0, double vy = 0, double vz = 0) {
  State s;
  s << x, y, z, vx, vy, vz;
  return s;
}

// The NMPC's NLP in single-shooting form, solved by NLopt's SLSQP: an
// independent solve of the same problem.
struct ShootingProblem {
  NmpcOptions options;
  State x0, reference;
  Eigen::Vector3d force;
  DiscreteDynamics<ForceParameterizedModel> dynamics;
  Eigen::Matrix<double, ForceParameterizedModel::kNumParameters, 1> p;
  Eigen::Vector4d r_weight, nominal;

  double Evaluate(const double* u, double* gradient) const {
    const int n = options.horizon;
    std::vector<State> x(n + 1);
    std::vector<DiscreteDynamics<ForceParameterizedModel>::Jacobians> jac(n);
    x[0] = x0;
    double cost = 0.5 * (x[0] - reference).dot(options.state_weight.cwiseProduct(x[0] - reference));
    for (int k = 0; k < n; ++k) {
      dynamics.LinearizeStateInput(x[k].data(), u + 4 * k, p.data(), options.dt, x[k + 1].data(),
                                   &jac[k]);
      const Eigen::Map<const Eigen::Vector4d> uk(u + 4 * k);
      cost += 0.5 * (uk - nominal).dot(r_weight.cwiseProduct(uk - nominal));
      const auto& w = k + 1 < n + 1 && k + 1 < n ? options.state_weight : options.terminal_weight;
      cost += 0.5 * (x[k + 1] - reference).dot(w.cwiseProduct(x[k + 1] - reference));
    }
    if (gradient) {
      State lambda = options.terminal_weight.cwiseProduct(x[n] - reference);
      for (int k = n - 1; k >= 0; --k) {
        const Eigen::Map<const Eigen::Vector4d> uk(u + 4 * k);
        Eigen::Map<Eigen::Vector4d>(gradient + 4 * k) =
            r_weight.cwiseProduct(uk - nominal) + jac[k].input.transpose() * lambda;
        lambda = jac[k].state.transpose() * lambda;
        if (k > 0) lambda += options.state_weight.cwiseProduct(x[k] - reference);
      }
    }
    return cost;
  }
};

TEST(NonlinearMpc, ConvergedSqpEqualsAnIndependentNlpSolve) {
  NmpcOptions o;
  o.horizon = 12;
  o.dt = 0.02;
  o.max_sqp_iterations = 300;
  // Table II's yaw weight (0.04) makes the Gauss-Newton steps in yaw huge and
  // the line search slow; the oracle is about the solution, so weigh yaw 1.
  o.input_weight[3] = 1.0;
  o.sqp_tolerance = 1e-9;
  o.qp.tolerance = 1e-12;
  o.nominal_input = NominalInput::kHover;
  NonlinearMpc mpc(o, kMass);
  const State x0 = StateOf(0.4, -0.3, 0.0, 0.2, 0.0, -0.5);
  const State reference = StateOf(0.0, 0.0, 1.5);
  const Eigen::Vector3d force(0.3, -0.2, 0.8);
  mpc.SetSetpoint(reference, 0.2);
  mpc.SetForce(force);
  const NmpcSummary s = mpc.Feedback(x0);
  ASSERT_EQ(s.status, NmpcStatus::kSolved)
      << NmpcStatusName(s.status) << " after " << s.sqp_iterations << " iterations, step "
      << s.step_norm << ", qp " << QpStatusName(s.qp_status);
  EXPECT_TRUE(s.constraints_active);

  ShootingProblem nlp{o,  x0, reference, force, DiscreteDynamics<ForceParameterizedModel>(),
                      {}, {}, {}};
  nlp.p << kMass, 0.0, 0.0, force;
  nlp.r_weight = o.InputWeightInInputOrder();
  nlp.r_weight[0] /= std::pow(kMass * kGravity, 2);
  nlp.nominal << kMass * kGravity, 0.0, 0.0, 0.2;
  const int m = 4 * o.horizon;
  nlopt::opt opt(nlopt::LD_SLSQP, m);
  std::vector<double> lb(m), ub(m), u(m);
  for (int k = 0; k < o.horizon; ++k) {
    const Eigen::Vector4d lo = mpc.InputLower(k), hi = mpc.InputUpper(k);
    for (int i = 0; i < 4; ++i) {
      lb[4 * k + i] = lo[i];
      ub[4 * k + i] = hi[i];
      u[4 * k + i] = std::clamp(nlp.nominal[i], lo[i], hi[i]);
    }
  }
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(
      [](unsigned, const double* x, double* grad, void* data) {
        return static_cast<ShootingProblem*>(data)->Evaluate(x, grad);
      },
      &nlp);
  opt.set_ftol_rel(1e-15);
  opt.set_xtol_rel(1e-12);
  opt.set_maxeval(3000);
  double value = 0.0;
  opt.optimize(u, value);
  std::vector<double> ours(m);
  for (int k = 0; k < o.horizon; ++k) {
    for (int i = 0; i < 4; ++i) ours[4 * k + i] = mpc.PlannedInput(k)[i];
  }
  EXPECT_LE(nlp.Evaluate(ours.data(), nullptr), value + 1e-9 * std::abs(value));
  for (int j = 0; j < m; ++j) EXPECT_NEAR(ours[j], u[j], 1e-5) << j;
  // The planned states are the model's rollout of the planned inputs.
  State x = x0;
  const DiscreteDynamics<ForceParameterizedModel> dynamics;
  for (int k = 0; k < o.horizon; ++k) {
    State next;
    ASSERT_TRUE(
        dynamics.Step(x.data(), mpc.PlannedInput(k).data(), nlp.p.data(), o.dt, next.data()));
    x = next;
    EXPECT_LE((x - mpc.PredictedState(k + 1)).norm(), 1e-8) << k;
  }
}

TEST(NonlinearMpc, RespectsInputBoundsFarFromTheReference) {
  NonlinearMpc mpc(NmpcOptions(), kMass);
  mpc.SetSetpoint(StateOf(3.0, -2.0, 4.0), 0.0);
  const NmpcSummary s = mpc.Feedback(StateOf(0, 0, 0));
  ASSERT_EQ(s.status, NmpcStatus::kSolved);
  EXPECT_TRUE(s.constraints_active);
  for (int k = 0; k < mpc.horizon(); ++k) {
    const Eigen::Vector4d u = mpc.PlannedInput(k);
    EXPECT_LE(u[0], 1.5 * kMass * kGravity + 1e-9);
    EXPECT_GE(u[0], 0.5 * kMass * kGravity - 1e-9);
    EXPECT_LE(std::abs(u[1]), 0.5 + 1e-9);
    EXPECT_LE(std::abs(u[2]), 0.5 + 1e-9);
    EXPECT_LE(std::abs(u[3]), 0.5 + 1e-9);
  }
  EXPECT_NEAR(s.input[0], 1.5 * kMass * kGravity, 1e-6);  // climbing flat out
}

// A set-point above a soft height bound: on its own model the vehicle climbs
// to the bound and holds there, not at the set-point; the horizontal
// set-point is still reached. Without the bound it reaches the set-point.
// The NMPC's own model without a force, as the plant of a closed loop.
State StepOwnModel(const State& x, const Eigen::Vector4d& u, double dt) {
  const DiscreteDynamics<ForceParameterizedModel> plant;
  Eigen::Matrix<double, ForceParameterizedModel::kNumParameters, 1> p;
  p << kMass, 0.0, 0.0, 0.0, 0.0, 0.0;
  State next;
  EXPECT_TRUE(plant.Step(x.data(), u.data(), p.data(), dt, next.data()));
  return next;
}

TEST(NonlinearMpc, SoftStateBoundHoldsTheVehicleBelowIt) {
  for (bool bounded : {true, false}) {
    NmpcOptions options;
    if (bounded) options.state_upper[2] = 1.5;
    NonlinearMpc mpc(options, kMass);
    mpc.SetSetpoint(StateOf(0.3, 0, 2.0), 0.0);
    State x = StateOf(0, 0, 1);
    double highest = 0.0;
    for (int k = 0; k < 1000; ++k) {
      const NmpcSummary s = mpc.Feedback(x);
      ASSERT_EQ(s.status, NmpcStatus::kSolved) << k;
      x = StepOwnModel(x, s.input, options.dt);
      highest = std::max(highest, x[2]);
      mpc.Preparation();
    }
    EXPECT_NEAR(x[0], 0.3, 1e-3);
    if (bounded) {
      EXPECT_NEAR(x[2], 1.5, 2e-3);  // the l2 term lets it sit a little above
      EXPECT_LE(highest, 1.5 + 0.01);
    } else {
      EXPECT_NEAR(x[2], 2.0, 1e-3);
    }
  }
}

// A climb of 2.5 m saturates the thrust, which the approach then releases:
// at every step whose QP has a bound active the solution meets its KKT
// conditions to 1e-8 (primal and dual) and its first control equals the
// exact active-set solution of the same QP to 1e-6 N, whether the warm
// start or the interior point found it.
TEST(NonlinearMpc, BoundActivityIsExactAtEveryStep) {
  const NmpcOptions options;
  NonlinearMpc mpc(options, kMass);
  mpc.SetSetpoint(StateOf(0, 0, 3.5), 0.0);
  State x = StateOf(0, 0, 1);
  int constrained = 0, releases = 0, warm = 0;
  bool was_active = false;
  for (int k = 0; k < 300; ++k) {
    const NmpcSummary s = mpc.Feedback(x);
    ASSERT_EQ(s.status, NmpcStatus::kSolved) << k;
    if (s.constraints_active) {
      ++constrained;
      const StructuredQpSolver<6, 4>& qp = mpc.qp();
      SCOPED_TRACE("step " + std::to_string(k));
      testing::ExpectKkt(qp, qp.x(0), 1e-8);
      const testing::DenseQp dense = testing::Condense(qp, qp.x(0));
      Eigen::VectorXd exact(4 * qp.horizon());
      for (int j = 0; j < qp.horizon(); ++j) exact.segment<4>(4 * j) = qp.u(j);
      EXPECT_TRUE(qp.polished());
      warm += qp.iterations() == 0;
      ASSERT_TRUE(testing::SolveInputBoxExactly(dense, &exact));
      EXPECT_LE((qp.u(0) - exact.head<4>()).cwiseAbs().maxCoeff(), 1e-6);
    }
    releases += was_active && !s.constraints_active;
    was_active = s.constraints_active;
    x = StepOwnModel(x, s.input, options.dt);
    mpc.Preparation();
  }
  EXPECT_GT(constrained, 10);
  EXPECT_GT(releases, 0);
  // From the second constrained step on, the remembered active set (or a
  // few changes of it) solves them without the interior point.
  EXPECT_GE(warm, constrained - 2);
}

// A soft upper bound on the height at 2.36 m, and the hover the next two
// tests ask for 1 cm above it, against a 1.2 N upward force.
NmpcOptions SoftHeightBound() {
  NmpcOptions options;
  options.state_upper[2] = 2.36;
  return options;
}
void HoverAboveTheSoftBound(NonlinearMpc* mpc) {
  mpc->SetSetpoint(StateOf(0, 0, 2.37), 0.0);
  mpc->SetForce(Eigen::Vector3d(0.0, 0.0, 1.2));
}

// A state kept past the soft height bound (the set-point 1 cm above it,
// the height disturbed by 1 mm every step): the remembered set, shifted,
// needs several changes, most of them at the first stages, which cost
// little (a change refactorises only the stages up to the last it
// touched). Holding of each run of nodes past the bound the most violated
// alone (MarkViolationPeaks), the active set solves all 200 steps
// exactly within the changes' budget, without the interior point (199
// with a budget of three recursions; 129 with that budget when every node
// past the bound is held at once, which fails).
TEST(NonlinearMpc, StatesPastASoftBoundAreSolvedByTheActiveSet) {
  NonlinearMpc mpc(SoftHeightBound(), kMass);
  HoverAboveTheSoftBound(&mpc);
  State x = StateOf(0, 0, 2.37);
  int constrained = 0, warm = 0;
  for (int k = 0; k < 200; ++k) {
    x[0] = 1e-3 * std::sin(0.3 * k);
    x[2] = 2.37 + 1e-3 * std::cos(0.2 * k);
    x[5] = 5e-3 * std::sin(0.5 * k);
    const NmpcSummary s = mpc.Feedback(x);
    ASSERT_EQ(s.status, NmpcStatus::kSolved) << k;
    ASSERT_TRUE(s.constraints_active) << k;
    ++constrained;
    const StructuredQpSolver<6, 4>& qp = mpc.qp();
    SCOPED_TRACE("step " + std::to_string(k));
    testing::ExpectKkt(qp, qp.x(0), qp.polished() ? 1e-8 : 1e-6);
    warm += qp.iterations() == 0;
    mpc.Preparation();
  }
  EXPECT_GE(warm, 0.9 * constrained);
}

// The closed loop held on a soft height bound (the plan's own next state,
// disturbed by 0.1 mm and 1 mm/s): the remembered set, shifted with its
// last stages left in place (they follow the horizon's end), holds as it
// is on half the steps (252 of 495 over 7 s; 11 with the whole set
// shifted), and the changes solve the rest: every constrained step
// KKT-exact without the interior point. Where the held arc grows, a run
// past the bound next to it is held midway between its peak and the arc
// (MarkViolationPeaks), and a state that grazes the bound by less than
// the primal tolerance is left free: 1250 changes in all (1441 holding
// every graze, 1812 also holding a run at its peak).
TEST(NonlinearMpc, OnASoftBoundTheShiftedSetHoldsWithoutChanges) {
  NonlinearMpc mpc(SoftHeightBound(), kMass);
  HoverAboveTheSoftBound(&mpc);
  State x = StateOf(0, 0, 2.37);
  int held = 0, unchanged = 0, constrained = 0, changes = 0;
  for (int k = 0; k < 1000; ++k) {
    const NmpcSummary s = mpc.Feedback(x);
    ASSERT_EQ(s.status, NmpcStatus::kSolved) << k;
    const StructuredQpSolver<6, 4>& qp = mpc.qp();
    constrained += k >= 300 && s.constraints_active;
    if (k >= 300 && s.constraints_active && qp.iterations() == 0) {  // 3 s onto the bound
      SCOPED_TRACE("step " + std::to_string(k));
      testing::ExpectKkt(qp, qp.x(0), 1e-8);
      ++held;
      unchanged += qp.active_set_changes() == 0;
      changes += qp.active_set_changes();
    }
    x = mpc.PredictedState(1);
    x[2] += 1e-4 * std::sin(0.3 * k);
    x[5] += 1e-3 * std::cos(0.2 * k);
    mpc.Preparation();
  }
  EXPECT_GT(held, 50);
  EXPECT_EQ(held, constrained);
  EXPECT_GE(unchanged, 0.4 * held);
  EXPECT_LT(changes, 2.8 * held);
}

TEST(NonlinearMpc, HoversAtTheEquilibriumOfTheForce) {
  NonlinearMpc mpc(NmpcOptions(), kMass);
  const Eigen::Vector3d force(0.5, 0.0, 1.2);
  mpc.SetSetpoint(StateOf(0, 0, 1), 0.0);
  mpc.SetForce(force);
  NmpcSummary s;
  for (int k = 0; k < 5; ++k) {
    s = mpc.Feedback(StateOf(0, 0, 1));
    mpc.Preparation();
  }
  const Eigen::Vector3d thrust(0, 0, kMass * kGravity);
  EXPECT_NEAR(s.input[0], (thrust - force).norm(), 1e-6);
  EXPECT_NEAR(s.input[2], -std::atan2(0.5, kMass * kGravity - 1.2), 1e-6);  // pitch back
}

// Under a known ceiling the rotors' gain carries part of the weight: the
// NMPC hovers at the thrust that, times the gain there, balances it, and
// its real-time steps still allocate nothing.
TEST(NonlinearMpc, UnderAKnownCeilingHoversAtTheThrustItsPullLeaves) {
  NonlinearMpc mpc(NmpcOptions(), kMass);
  CeilingKnowledge ceiling;
  ceiling.height = 1.08;  // the rotors 8 cm below it
  mpc.SetCeiling(ceiling);
  EXPECT_TRUE(mpc.HasCeiling());
  const Eigen::Vector3d force(0.0, 0.0, 0.3);
  mpc.SetSetpoint(StateOf(0, 0, 1), 0.0);
  mpc.SetForce(force);
  mpc.Feedback(StateOf(0, 0, 1));
  mpc.Preparation();
  const long before = g_allocations.load();
  NmpcSummary s;
  for (int k = 0; k < 20; ++k) {
    s = mpc.Feedback(StateOf(0, 0, 1));
    mpc.Preparation();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  const double gain = CeilingThrustGain(ceiling, 1.0, 0.0, 0.0);
  EXPECT_GT(gain, 1.02);
  EXPECT_NEAR(s.input[0], (kMass * kGravity - force.z()) / gain, 1e-6);
  EXPECT_NEAR(mpc.PredictedState(mpc.horizon())[2], 1.0, 1e-6);
  ceiling.rotor_radius = -1.0;
  EXPECT_THROW(mpc.SetCeiling(ceiling), std::invalid_argument);
  mpc.SetCeiling(std::nullopt);
  EXPECT_FALSE(mpc.HasCeiling());
}

TEST(NonlinearMpc, RealTimeStepsAllocateNothing) {
  NmpcOptions options;
  options.state_upper[2] = 1.3;  // a soft height bound, binding at the end
  NonlinearMpc mpc(options, kMass);
  mpc.SetSetpoint(StateOf(0.5, 0.2, 1.2), 0.1);
  State x = StateOf(0, 0, 1);
  mpc.Feedback(x);  // first step: initialisation may allocate
  mpc.Preparation();
  const long before = g_allocations.load();
  for (int k = 0; k < 50; ++k) {
    x += 0.01 * StateOf(0.1, 0.0, 0.05);
    mpc.SetForce(Eigen::Vector3d(0.0, 0.0, 0.01 * k));
    const NmpcSummary s = mpc.Feedback(x);
    ASSERT_NE(s.status, NmpcStatus::kQpFailure);
    mpc.Preparation();
  }
  mpc.SetSetpoint(StateOf(5, 5, 5), 0.0);  // drive the input bounds active
  mpc.Preparation();
  EXPECT_TRUE(mpc.Feedback(x).constraints_active);
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(NonlinearMpc, BadStatesAreReportedAndGetTheFallback) {
  NonlinearMpc mpc(NmpcOptions(), kMass);
  mpc.SetSetpoint(StateOf(0, 0, 1), 0.0);
  mpc.Feedback(StateOf(0, 0, 1));
  State bad = StateOf(0, 0, 1);
  bad[2] = std::nan("");
  const NmpcSummary s = mpc.Feedback(bad);
  EXPECT_EQ(s.status, NmpcStatus::kModelFailure);
  EXPECT_TRUE(s.fallback_used);
  EXPECT_TRUE(s.input.allFinite());
  EXPECT_NEAR(s.input[0], kMass * kGravity, 0.5);
  // And it recovers on the next good state.
  EXPECT_EQ(mpc.Feedback(StateOf(0, 0, 1)).status, NmpcStatus::kSolved);
}

TEST(NmpcOptions, RejectsBadOptionsAndMass) {
  NmpcOptions o;
  o.min_thrust = 2.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_thrust"), std::string::npos);
  EXPECT_THROW(NonlinearMpc(o, kMass), std::invalid_argument);
  EXPECT_THROW(NonlinearMpc(NmpcOptions(), -1.0), std::invalid_argument);
  EXPECT_EQ(PaperNmpcOptions().state_weight[2], 10.0);
  EXPECT_EQ(PaperNmpcOptions().nominal_input, NominalInput::kHover);
  NmpcOptions bounds;
  bounds.state_lower[2] = 2.0;
  bounds.state_upper[2] = 1.0;
  EXPECT_FALSE(bounds.IsValid(&error));
  EXPECT_NE(error.find("state bound 2"), std::string::npos) << error;
  NmpcOptions hard;
  hard.state_bound_l1 = 0.0;
  hard.state_bound_l2 = 0.0;
  EXPECT_FALSE(hard.IsValid(&error));
  EXPECT_NE(error.find("soft"), std::string::npos) << error;
  NmpcOptions budget;
  budget.qp.active_set_budget = -1;
  EXPECT_FALSE(budget.IsValid(&error));
  EXPECT_NE(error.find("active_set_budget"), std::string::npos) << error;
}

}  // namespace
}  // namespace proxima
