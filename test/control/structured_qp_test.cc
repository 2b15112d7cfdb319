#include "proxima/control/structured_qp.h"

#include <random>

#include <gtest/gtest.h>
#include <nlopt.hpp>

#include "proxima/control/structured_qp_impl.h"

namespace proxima {
namespace {

using Qp = StructuredQpSolver<6, 4>;

// A hovering vehicle's linearisation: double integrators in x, y, z with
// tilt-to-acceleration gains.
void HoverDynamics(QpStage<6, 4>* s, double dt) {
  s->A.setIdentity();
  s->A.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
  s->B.setZero();
  const double g = 9.81;
  s->B(5, 0) = dt / 1.4;        // thrust -> vz
  s->B(4, 1) = -g * dt;         // roll -> vy
  s->B(3, 2) = g * dt;          // pitch -> vx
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

TEST(StructuredQp, UnconstrainedLqEqualsTheInfiniteHorizonLqr) {
  // With the DARE solution as terminal cost, every stage's gain is the LQR gain.
  QpStage<6, 4> stage;
  HoverDynamics(&stage, 0.05);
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

// KKT of the box-constrained QP at the solver's solution.
void ExpectKkt(const Qp& qp, const Eigen::Matrix<double, 6, 1>& x0, double tolerance) {
  const int n = qp.horizon();
  EXPECT_LE((qp.x(0) - x0).norm(), 1e-14);
  for (int k = 0; k < n; ++k) {
    const auto& s = qp.stages()[k];
    EXPECT_LE((s.A * qp.x(k) + s.B * qp.u(k) + s.b - qp.x(k + 1)).norm(), tolerance);
    const Eigen::Vector4d stationarity = s.R * qp.u(k) + s.r + s.B.transpose() * qp.costate(k + 1) -
                                         qp.lower_multiplier(k) + qp.upper_multiplier(k);
    EXPECT_LE(stationarity.norm(), tolerance) << k;
    if (k > 0) {
      const auto rx = s.Q * qp.x(k) + s.q + s.A.transpose() * qp.costate(k + 1) - qp.costate(k);
      EXPECT_LE(rx.norm(), tolerance) << k;
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(qp.u(k)[i], s.lower[i] - tolerance);
      EXPECT_LE(qp.u(k)[i], s.upper[i] + tolerance);
      EXPECT_GE(qp.lower_multiplier(k)[i], -tolerance);
      EXPECT_GE(qp.upper_multiplier(k)[i], -tolerance);
      if (std::isfinite(s.lower[i])) {
        EXPECT_LE(qp.lower_multiplier(k)[i] * (qp.u(k)[i] - s.lower[i]), tolerance);
      }
      if (std::isfinite(s.upper[i])) {
        EXPECT_LE(qp.upper_multiplier(k)[i] * (s.upper[i] - qp.u(k)[i]), tolerance);
      }
    }
  }
  const auto rn = qp.terminal_Q() * qp.x(n) + qp.terminal_q() - qp.costate(n);
  EXPECT_LE(rn.norm(), tolerance);
}

// The same QP condensed to the inputs U (x_k = c_k + G_k U): an independent
// dense formulation, 1/2 U'H U + g'U over the box.
struct DenseQp {
  Eigen::MatrixXd h;
  Eigen::VectorXd g, lower, upper;
  double Cost(const Eigen::VectorXd& u) const { return 0.5 * u.dot(h * u) + g.dot(u); }
};

// Solves the dense QP with NLopt's SLSQP.
Eigen::VectorXd SolveWithSlsqp(const DenseQp& dense) {
  const int m = static_cast<int>(dense.g.size());
  nlopt::opt opt(nlopt::LD_SLSQP, m);
  std::vector<double> lb(dense.lower.data(), dense.lower.data() + m);
  std::vector<double> ub(dense.upper.data(), dense.upper.data() + m);
  std::vector<double> u(m);
  for (int i = 0; i < m; ++i) u[i] = std::clamp(0.0, lb[i], ub[i]);
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(
      [](unsigned dim, const double* x, double* grad, void* d) {
        const auto* qp = static_cast<const DenseQp*>(d);
        const Eigen::Map<const Eigen::VectorXd> v(x, dim);
        if (grad) Eigen::Map<Eigen::VectorXd>(grad, dim) = qp->h * v + qp->g;
        return qp->Cost(v);
      },
      const_cast<DenseQp*>(&dense));
  opt.set_ftol_rel(1e-16);
  opt.set_xtol_rel(1e-13);
  opt.set_maxeval(5000);
  double value = 0.0;
  opt.optimize(u, value);
  return Eigen::Map<Eigen::VectorXd>(u.data(), m);
}

DenseQp Condense(Qp& qp, const Eigen::Matrix<double, 6, 1>& x0) {
  const Eigen::MatrixXd terminal_Q = qp.terminal_Q();
  const Eigen::VectorXd terminal_q = qp.terminal_q();
  const int n = qp.horizon(), m = 4 * n;
  // x_k = c_k + G_k U, cost 1/2 U'H U + g'U.
  std::vector<Eigen::MatrixXd> gk(n + 1, Eigen::MatrixXd::Zero(6, m));
  std::vector<Eigen::VectorXd> ck(n + 1);
  ck[0] = x0;
  for (int k = 0; k < n; ++k) {
    const auto& s = qp.stages()[k];
    ck[k + 1] = s.A * ck[k] + s.b;
    gk[k + 1] = s.A * gk[k];
    gk[k + 1].middleCols(4 * k, 4) += s.B;
  }
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m);
  for (int k = 0; k <= n; ++k) {
    const Eigen::MatrixXd q = k < n ? Eigen::MatrixXd(qp.stages()[k].Q) : terminal_Q;
    const Eigen::VectorXd lin = k < n ? Eigen::VectorXd(qp.stages()[k].q) : terminal_q;
    h += gk[k].transpose() * q * gk[k];
    g += gk[k].transpose() * (q * ck[k] + lin);
    if (k < n) {
      h.block(4 * k, 4 * k, 4, 4) += qp.stages()[k].R;
      g.segment(4 * k, 4) += qp.stages()[k].r;
    }
  }
  DenseQp dense{h, g, Eigen::VectorXd(m), Eigen::VectorXd(m)};
  for (int k = 0; k < n; ++k) {
    dense.lower.segment(4 * k, 4) = qp.stages()[k].lower;
    dense.upper.segment(4 * k, 4) = qp.stages()[k].upper;
  }
  return dense;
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
  ExpectKkt(qp, x0, 1e-7);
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

TEST(StructuredQp, ReportsInfeasibleBounds) {
  Qp qp(3);
  qp.stages()[1].lower[0] = 1.0;
  qp.stages()[1].upper[0] = 0.0;
  EXPECT_EQ(qp.Solve(Eigen::Matrix<double, 6, 1>::Zero()), QpStatus::kInfeasible);
}

}  // namespace
}  // namespace proxima
