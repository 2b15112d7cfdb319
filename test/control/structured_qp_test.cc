#include "proxima/control/structured_qp.h"

#include <random>

#include <gtest/gtest.h>

#include "proxima/control/internal/structured_qp_impl.h"
#include "qp_checks.h"

namespace proxima {
namespace {

using Qp = StructuredQpSolver<6, 4>;
using testing::Condense;
using testing::DenseQp;
using testing::ExpectKkt;
using testing::SolveWithSlsqp;

// A hovering vehicle's linearisation: double integrators in x, y, z with
// tilt-to-acceleration gains.
void HoverDynamics(QpStage<6, 4>* s, double dt) {
  s->A.setIdentity();
  s->A.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
  s->B.setZero();
  const double g = 9.81;
  s->B(5, 0) = dt / 1.4;  // thrust -> vz
  s->B(4, 1) = -g * dt;   // roll -> vy
  s->B(3, 2) = g * dt;    // pitch -> vx
  s->B(2, 0) = 0.5 * dt * dt / 1.4;
  s->B(1, 1) = -0.5 * g * dt * dt;
  s->B(0, 2) = 0.5 * g * dt * dt;
}

void FillCosts(Qp* qp, std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto& s : qp->stages()) {
    HoverDynamics(&s, 0.05);
    s.Q = Eigen::Matrix<double, 6, 1>(30, 30, 10, 1, 1, 2.5).asDiagonal();
    s.R = Eigen::Vector4d(0.5, 30, 30, 0.04).asDiagonal();
    for (int i = 0; i < 6; ++i) s.q[i] = 0.5 * n(*rng);
    for (int i = 0; i < 4; ++i) s.r[i] = 0.1 * n(*rng);
    for (int i = 0; i < 6; ++i) s.b[i] = 0.01 * n(*rng);
  }
  qp->terminal_Q() = Eigen::Matrix<double, 6, 1>(60, 60, 20, 2, 2, 5).asDiagonal();
  qp->terminal_q().setZero();
}

// With the DARE solution as terminal cost, every stage's gain is the LQR
// gain; `damping` on the velocities makes A other than a double integrator
// (the solver's dense products instead of the structured ones).
void ExpectUnconstrainedLqEqualsTheInfiniteHorizonLqr(double damping) {
  QpStage<6, 4> stage;
  HoverDynamics(&stage, 0.05);
  stage.A.bottomRightCorner<3, 3>() *= 1.0 - damping;
  stage.Q = Eigen::Matrix<double, 6, 1>(30, 30, 10, 1, 1, 2.5).asDiagonal();
  stage.R = Eigen::Vector4d(0.5, 30, 30, 0.04).asDiagonal();
  Eigen::Matrix<double, 6, 6> p = stage.Q;
  for (int it = 0; it < 20000; ++it) {  // value iteration of the DARE
    const Eigen::Matrix4d h = stage.R + stage.B.transpose() * p * stage.B;
    const Eigen::Matrix<double, 4, 6> k = -h.ldlt().solve(stage.B.transpose() * p * stage.A);
    p = stage.Q + stage.A.transpose() * p * (stage.A + stage.B * k);
    p = 0.5 * (p + p.transpose()).eval();
  }
  const Eigen::Matrix4d h = stage.R + stage.B.transpose() * p * stage.B;
  const Eigen::Matrix<double, 4, 6> lqr = -h.ldlt().solve(stage.B.transpose() * p * stage.A);
  Qp qp(25);
  for (auto& s : qp.stages()) s = stage;
  qp.terminal_Q() = p;
  Eigen::Matrix<double, 6, 1> x0;
  x0 << 0.3, -0.2, 0.5, 0.1, 0.0, -0.3;
  ASSERT_EQ(qp.SolveUnconstrained(x0), QpStatus::kSolved);
  for (int k = 0; k < 25; ++k) {
    EXPECT_LE((qp.gain(k) - lqr).cwiseAbs().maxCoeff(), 1e-8 * lqr.cwiseAbs().maxCoeff()) << k;
    EXPECT_LE((qp.u(k) - lqr * qp.x(k)).norm(), 1e-9) << k;
  }
  // Without bounds the interior point returns the same solution.
  const Eigen::Vector4d u0 = qp.u(0);
  ASSERT_EQ(qp.Solve(x0), QpStatus::kSolved);
  EXPECT_LE((qp.u(0) - u0).norm(), 1e-12);
}

TEST(StructuredQp, UnconstrainedLqEqualsTheInfiniteHorizonLqr) {
  ExpectUnconstrainedLqEqualsTheInfiniteHorizonLqr(0.0);
  ExpectUnconstrainedLqEqualsTheInfiniteHorizonLqr(0.02);
}

TEST(StructuredQp, ConstrainedSolutionMeetsKktAndMatchesADenseSolver) {
  std::mt19937 rng(11);
  QpOptions tight;
  tight.tolerance = 1e-12;
  Qp qp(12, tight);
  FillCosts(&qp, &rng);
  for (auto& s : qp.stages()) {
    s.lower = Eigen::Vector4d(-0.5, -0.05, -0.05, -0.2);
    s.upper = Eigen::Vector4d(0.5, 0.05, 0.05, 0.2);
  }
  qp.stages()[3].lower[3] = -std::numeric_limits<double>::infinity();  // one-sided bound
  Eigen::Matrix<double, 6, 1> x0;
  x0 << 1.0, -1.0, 0.5, 0.5, -0.5, 0.2;
  ASSERT_EQ(qp.Solve(x0), QpStatus::kSolved) << qp.iterations();
  // Polished: the exact solution of its active set, KKT to roundoff.
  EXPECT_TRUE(qp.polished());
  ExpectKkt(qp, x0, 1e-10);
  int active = 0;
  for (int k = 0; k < 12; ++k) {
    for (int i = 0; i < 4; ++i) {
      active += qp.lower_multiplier(k)[i] > 1e-6 || qp.upper_multiplier(k)[i] > 1e-6;
    }
  }
  EXPECT_GT(active, 4) << "the test should exercise active bounds";
  // Optimal in the dense formulation too: the condensed gradient vanishes
  // on free inputs and points out of the box on active ones; and SLSQP on
  // the dense QP finds nothing better.
  const DenseQp dense = Condense(qp, x0);
  Eigen::VectorXd u(48);
  for (int k = 0; k < 12; ++k) u.segment(4 * k, 4) = qp.u(k);
  const Eigen::VectorXd gradient = dense.h * u + dense.g;
  const double scale = dense.g.cwiseAbs().maxCoeff();
  for (int j = 0; j < 48; ++j) {
    if (u[j] <= dense.lower[j] + 1e-7) {
      EXPECT_GE(gradient[j], -1e-6 * scale) << j;
    } else if (u[j] >= dense.upper[j] - 1e-7) {
      EXPECT_LE(gradient[j], 1e-6 * scale) << j;
    } else {
      EXPECT_NEAR(gradient[j], 0.0, 1e-6 * scale) << j;
    }
  }
  const Eigen::VectorXd reference = SolveWithSlsqp(dense);
  EXPECT_LE(dense.Cost(u), dense.Cost(reference) + 1e-9 * std::abs(dense.Cost(u)));
  EXPECT_LE((u - reference).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(qp.iterations(), 30);
}

// Boxes on the states: a hard bound on the height from stage 4 on, and a
// soft (l1 + l2) lower bound on the lateral velocity that the start makes
// the first stage violate (the roll bound limits how fast vy can change).
// KKT holds, with the soft violations' own conditions, and the dense
// formulation (SLSQP over the inputs and the violations) finds nothing
// better.
// The input-bounded QP of the state-box tests below, solved from the x0 it
// returns.
Eigen::Matrix<double, 6, 1> SolveInputBoundedQp(Qp* qp) {
  std::mt19937 rng(5);
  FillCosts(qp, &rng);
  for (auto& s : qp->stages()) {
    s.lower = Eigen::Vector4d(-5.0, -0.3, -0.3, -0.2);
    s.upper = Eigen::Vector4d(5.0, 0.3, 0.3, 0.2);
  }
  Eigen::Matrix<double, 6, 1> x0;
  x0 << 1.0, -1.0, 0.5, 0.5, -0.5, 0.2;
  EXPECT_EQ(qp->Solve(x0), QpStatus::kSolved);
  return x0;
}

// The largest x_k[i] of the solution over k >= from.
double Largest(const Qp& qp, int i, int from) {
  double largest = -1e9;
  for (int k = from; k <= qp.horizon(); ++k) largest = std::max(largest, qp.x(k)[i]);
  return largest;
}

// The polished solution is exact (KKT to roundoff) and SLSQP on the
// condensed QP finds nothing better.
void ExpectExactAndTheDenseSolversOptimum(const Qp& qp, const Eigen::Matrix<double, 6, 1>& x0) {
  EXPECT_TRUE(qp.polished());
  ExpectKkt(qp, x0, 1e-9);
  const int n = qp.horizon();
  const DenseQp dense = Condense(qp, x0);
  Eigen::VectorXd u(4 * n);
  for (int k = 0; k < n; ++k) u.segment(4 * k, 4) = qp.u(k);
  const Eigen::VectorXd reference = SolveWithSlsqp(dense);
  const double cost = dense.CostWithPenalties(u);
  EXPECT_LE(cost, dense.CostWithPenalties(reference) + 1e-9 * std::abs(cost));
  EXPECT_LE((u - reference).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(qp.iterations(), 40);
}

TEST(StructuredQp, HardAndSoftStateBoxesMeetKktAndMatchADenseSolver) {
  QpOptions tight;
  tight.tolerance = 1e-12;
  const int n = 12;
  Qp qp(n, tight);
  const Eigen::Matrix<double, 6, 1> x0 = SolveInputBoundedQp(&qp);
  // 3 mm below the plan's highest point: reachable with the thrust bound.
  const double ceiling = Largest(qp, 2, 4) - 0.003;
  for (int k = 1; k <= n; ++k) {
    Box<6>& box = qp.state_box(k);
    if (k >= 4) box.upper[2] = ceiling;  // hard
    box.lower[4] = -0.3;                 // soft: vy starts at -0.5
    box.soft_l1[4] = 0.05;
    box.soft_l2[4] = 1.0;
  }
  ASSERT_EQ(qp.Solve(x0), QpStatus::kSolved) << qp.iterations();
  // The polish holds the state bounds too (the height on its hard bound,
  // vy beyond its soft one).
  ExpectExactAndTheDenseSolversOptimum(qp, x0);
  int height_active = 0, soft_violated = 0;
  for (int k = 1; k <= n; ++k) {
    if (k >= 4) {
      EXPECT_LE(qp.x(k)[2], ceiling + 1e-9);
    }
    height_active += qp.state_upper_multiplier(k)[2] > 1e-6;
    soft_violated += qp.state_lower_violation(k)[4] > 1e-6;
  }
  EXPECT_GT(height_active, 0);
  EXPECT_GT(soft_violated, 0);
}

// A wall in x and a ceiling from node 10 (the pitch is on its bound
// until node 8), both hard and 3 mm inside the plan's extremes there: both
// bind on node 10, whose stage's inputs (pitch and thrust) then meet two
// equalities at once.
TEST(StructuredQp, TwoStatesHeldOnOneNodeMeetKktAndMatchADenseSolver) {
  QpOptions tight;
  tight.tolerance = 1e-12;
  const int n = 12, from = 10;
  Qp qp(n, tight);
  const Eigen::Matrix<double, 6, 1> x0 = SolveInputBoundedQp(&qp);
  const double wall = Largest(qp, 0, from) - 0.003, ceiling = Largest(qp, 2, from) - 0.003;
  for (int k = from; k <= n; ++k) {
    qp.state_box(k).upper[0] = wall;
    qp.state_box(k).upper[2] = ceiling;
  }
  ASSERT_EQ(qp.Solve(x0), QpStatus::kSolved) << qp.iterations();
  ExpectExactAndTheDenseSolversOptimum(qp, x0);
  int both = 0;
  for (int k = from; k <= n; ++k) {
    EXPECT_LE(qp.x(k)[0], wall + 1e-9);
    EXPECT_LE(qp.x(k)[2], ceiling + 1e-9);
    both += qp.state_upper_multiplier(k)[0] > 1e-6 && qp.state_upper_multiplier(k)[2] > 1e-6;
  }
  EXPECT_GT(both, 0);
}

// A receding horizon under a soft ceiling on the height: the first solve
// runs the interior point; each later one, from the state the plan
// predicted (disturbed by 1 mm, 1 mm/s) with the active set shifted by a
// stage, starts from the remembered holds (heights on the bound, or beyond
// it where l1 is too small to hold them). Every solution ends exact where
// it is polished (KKT to 1e-8: roundoff, amplified where held heights'
// equalities rest on the thrust's small entry in B; the interior point's
// own solution), in at least `polished_share` of the warm solves, and on
// the interior point's tolerance where not; the remembered set serves
// without an interior-point iteration in at least `warm_share` of the
// steps, and where the interior point runs it takes fewer iterations from
// the last one's iterate than from the usual start. Heights held on the
// bound by the thrust alone (relative degree 2) make the set change from
// step to step under the disturbances: the equalities at consecutive nodes
// reverse the vertical speed at each node unless it is zero, so the exact
// set interleaves held and free nodes.
void ExpectWarmStartsExactUnderASoftCeiling(double l1, int expected_mode, double warm_share,
                                            double polished_share) {
  std::mt19937 rng(11);
  const int n = 20;  // 1 s
  // `interior` changes no set: where the shifted one fails, its interior
  // point runs from the last one's multipliers and slacks.
  Qp warm(n),
      cold(n,
           [] {
             QpOptions o;
             o.warm_start = false;
             return o;
           }()),
      interior(n, [] {
        QpOptions o;
        o.active_set_budget = 0;
        return o;
      }());
  for (Qp* qp : {&warm, &cold, &interior}) {
    // A time-invariant problem, as a receding horizon's near a set-point:
    // the height's target 5 cm above the ceiling.
    std::mt19937 same(3);
    FillCosts(qp, &same);
    for (auto& s : qp->stages()) {
      s.lower = Eigen::Vector4d(-5.0, -0.3, -0.3, -0.2);
      s.upper = Eigen::Vector4d(5.0, 0.3, 0.3, 0.2);
      s.q.setZero();
      s.q[2] = -s.Q(2, 2) * 0.1;
      s.r.setZero();
      s.b.setZero();
    }
    qp->terminal_q()[2] = -qp->terminal_Q()(2, 2) * 0.1;
    for (int k = 1; k <= n; ++k) {
      qp->state_box(k).upper[2] = 0.05;
      qp->state_box(k).soft_l1[2] = l1;
      qp->state_box(k).soft_l2[2] = 100.0;
    }
  }
  Eigen::Matrix<double, 6, 1> x0;
  x0 << 0.1, -0.1, 0.0, 0.0, 0.0, 0.3;  // climbing to the ceiling: 10 steps
  std::normal_distribution<double> disturbance(0.0, 1e-3);
  const int steps = 30;
  int without_iterations = 0, held = 0, warm_iterations = 0, cold_iterations = 0, polished = 0;
  for (int step = 0; step < steps; ++step) {
    ASSERT_EQ(warm.Solve(x0), QpStatus::kSolved) << step;
    ASSERT_EQ(cold.Solve(x0), QpStatus::kSolved) << step;
    ASSERT_EQ(interior.Solve(x0), QpStatus::kSolved) << step;
    // Exact where both are polished; else the interior point's own KKT
    // tolerance, which at weakly active bounds leaves the inputs as
    // accurate as its square root.
    polished += warm.polished();
    if (warm.polished() && cold.polished()) {
      ExpectKkt(warm, x0, 1e-8);
      for (int k = 0; k < n; ++k) {
        EXPECT_LE((warm.u(k) - cold.u(k)).cwiseAbs().maxCoeff(), 1e-8) << step << " " << k;
      }
    } else {
      for (const Qp* qp : {&warm, &cold}) ExpectKkt(*qp, x0, qp->polished() ? 1e-8 : 1e-6);
    }
    for (int k = 1; k <= n; ++k) {
      const bool on = std::abs(warm.x(k)[2] - 0.05) < 1e-9;
      const bool beyond = warm.state_upper_violation(k)[2] > 1e-6;
      held += expected_mode == 1 ? on && !beyond : beyond;
    }
    if (step > 0) without_iterations += warm.iterations() == 0;
    if (step > 0 && interior.iterations() > 0) {
      warm_iterations += interior.iterations();
      cold_iterations += cold.iterations();
    }
    x0 = warm.x(1);
    for (int i = 0; i < 6; ++i) x0[i] += disturbance(rng);
    warm.ShiftActiveSet(1);
    interior.ShiftActiveSet(1);
  }
  EXPECT_GT(held, steps);  // the ceiling binds in the mode asked for
  EXPECT_GE(without_iterations, warm_share * (steps - 1));
  EXPECT_GE(polished, polished_share * steps);
  // Where the interior point runs, from the last one's multipliers and
  // slacks: fewer iterations than from the usual start.
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(StructuredQp, WarmStartsAreExactWithHeightsHeldOnASoftBound) {
  ExpectWarmStartsExactUnderASoftCeiling(1e3, 1, 0.2, 0.9);
}

TEST(StructuredQp, WarmStartsAreExactWithHeightsBeyondASoftBound) {
  ExpectWarmStartsExactUnderASoftCeiling(0.5, 2, 0.6, 0.9);
}

TEST(StructuredQp, ReportsInfeasibleBounds) {
  Qp qp(3);
  qp.stages()[1].lower[0] = 1.0;
  qp.stages()[1].upper[0] = 0.0;
  EXPECT_EQ(qp.Solve(Eigen::Matrix<double, 6, 1>::Zero()), QpStatus::kInfeasible);
  qp.stages()[1].upper[0] = 2.0;
  qp.state_box(2).lower[3] = 1.0;
  qp.state_box(2).upper[3] = 0.5;
  EXPECT_EQ(qp.Solve(Eigen::Matrix<double, 6, 1>::Zero()), QpStatus::kInfeasible);
}

// A hard state bound that no input can meet is reported, not solved.
TEST(StructuredQp, UnreachableHardStateBoundIsNotSolved) {
  Qp qp(5);
  for (auto& s : qp.stages()) {
    HoverDynamics(&s, 0.05);
    s.Q = Eigen::Matrix<double, 6, 6>::Identity();
    s.lower = Eigen::Vector4d::Constant(-0.1);
    s.upper = Eigen::Vector4d::Constant(0.1);
  }
  qp.terminal_Q().setIdentity();
  qp.state_box(1).lower[0] = 1.0;  // 1 m in 50 ms from rest
  EXPECT_NE(qp.Solve(Eigen::Matrix<double, 6, 1>::Zero()), QpStatus::kSolved);
}

}  // namespace
}  // namespace proxima
