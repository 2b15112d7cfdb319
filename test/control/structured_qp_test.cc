#include "proxima/control/structured_qp.h"

#include <random>

#include <gtest/gtest.h>
#include <nlopt.hpp>

#include "proxima/control/internal/structured_qp_impl.h"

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

// KKT of the state box of x_k (hard or soft) at the solver's solution: the
// multipliers' term is added to the state's stationarity residual.
void ExpectStateBoxKkt(const Qp& qp, int k, double tolerance, Eigen::Matrix<double, 6, 1>* rx) {
  const Box<6>& box = qp.state_box(k);
  const Eigen::Matrix<double, 6, 1> x = qp.x(k);
  *rx += -qp.state_lower_multiplier(k) + qp.state_upper_multiplier(k);
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    const auto& bound = side == 0 ? box.lower : box.upper;
    const auto& lambda = side == 0 ? qp.state_lower_multiplier(k) : qp.state_upper_multiplier(k);
    const auto& violation = side == 0 ? qp.state_lower_violation(k) : qp.state_upper_violation(k);
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite(bound[i])) continue;
      const double slack = sign * (x[i] - bound[i]) + violation[i];
      EXPECT_GE(slack, -tolerance) << "x_" << k << "[" << i << "]";
      EXPECT_GE(lambda[i], -tolerance);
      EXPECT_LE(std::abs(lambda[i] * slack), tolerance);
      EXPECT_GE(violation[i], -tolerance);
      if (box.soft_l1[i] > 0 || box.soft_l2[i] > 0) {
        // The violation's own stationarity: l1 + l2 s - lambda = kappa >= 0,
        // kappa s = 0.
        const double kappa = box.soft_l1[i] + box.soft_l2[i] * violation[i] - lambda[i];
        EXPECT_GE(kappa, -tolerance);
        EXPECT_LE(std::abs(kappa * violation[i]), tolerance);
      } else {
        EXPECT_EQ(violation[i], 0.0);
      }
    }
  }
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
      Eigen::Matrix<double, 6, 1> rx =
          s.Q * qp.x(k) + s.q + s.A.transpose() * qp.costate(k + 1) - qp.costate(k);
      ExpectStateBoxKkt(qp, k, tolerance, &rx);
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
  Eigen::Matrix<double, 6, 1> rn = qp.terminal_Q() * qp.x(n) + qp.terminal_q() - qp.costate(n);
  ExpectStateBoxKkt(qp, n, tolerance, &rn);
  EXPECT_LE(rn.norm(), tolerance);
}

// The same QP condensed to the inputs U (x_k = c_k + G_k U): an independent
// dense formulation, 1/2 U'H U + g'U over the box.
struct DenseQp {
  Eigen::MatrixXd h;
  Eigen::VectorXd g, lower, upper;
  // State bounds as rows a'U + c >= 0, each with its soft penalty (l1, l2;
  // zero for a hard row), whose violation is an extra variable.
  Eigen::MatrixXd rows;
  Eigen::VectorXd offsets, l1, l2;
  double Cost(const Eigen::VectorXd& u) const { return 0.5 * u.dot(h * u) + g.dot(u); }
  // The cost of U with each soft row's least violation.
  double CostWithPenalties(const Eigen::VectorXd& u) const {
    double cost = Cost(u);
    for (int j = 0; j < offsets.size(); ++j) {
      const double s = std::max(0.0, -(rows.row(j).dot(u) + offsets[j]));
      cost += l1[j] * s + 0.5 * l2[j] * s * s;
    }
    return cost;
  }
};

// Solves the dense QP with NLopt's SLSQP over [U, violations]; returns U.
Eigen::VectorXd SolveWithSlsqp(const DenseQp& dense) {
  const int m = static_cast<int>(dense.g.size());
  const int rows = static_cast<int>(dense.offsets.size());
  const int dim = m + rows;
  nlopt::opt opt(nlopt::LD_SLSQP, dim);
  std::vector<double> lb(dim, 0.0), ub(dim, 0.0);
  for (int i = 0; i < m; ++i) {
    lb[i] = dense.lower[i];
    ub[i] = dense.upper[i];
  }
  for (int j = 0; j < rows; ++j) {
    const bool soft = dense.l1[j] > 0 || dense.l2[j] > 0;
    ub[m + j] = soft ? HUGE_VAL : 0.0;
  }
  std::vector<double> z(dim, 0.0);
  for (int i = 0; i < m; ++i) z[i] = std::clamp(0.0, lb[i], ub[i]);
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(
      [](unsigned n, const double* x, double* grad, void* d) {
        const auto* qp = static_cast<const DenseQp*>(d);
        const int inputs = static_cast<int>(qp->g.size());
        const Eigen::Map<const Eigen::VectorXd> v(x, inputs), s(x + inputs, n - inputs);
        if (grad) {
          Eigen::Map<Eigen::VectorXd>(grad, inputs) = qp->h * v + qp->g;
          Eigen::Map<Eigen::VectorXd>(grad + inputs, n - inputs) = qp->l1 + qp->l2.cwiseProduct(s);
        }
        return qp->Cost(v) + qp->l1.dot(s) + 0.5 * s.dot(qp->l2.cwiseProduct(s));
      },
      const_cast<DenseQp*>(&dense));
  if (rows > 0) {
    // -(a'U + c) - s <= 0 for each row.
    opt.add_inequality_mconstraint(
        [](unsigned count, double* result, unsigned n, const double* x, double* grad, void* d) {
          const auto* qp = static_cast<const DenseQp*>(d);
          const int inputs = static_cast<int>(qp->g.size());
          const Eigen::Map<const Eigen::VectorXd> v(x, inputs);
          for (unsigned j = 0; j < count; ++j) {
            result[j] = -(qp->rows.row(j).dot(v) + qp->offsets[j]) - x[inputs + j];
            if (grad) {
              for (unsigned i = 0; i < n; ++i) grad[j * n + i] = 0.0;
              for (int i = 0; i < inputs; ++i) grad[j * n + i] = -qp->rows(j, i);
              grad[j * n + inputs + j] = -1.0;
            }
          }
        },
        const_cast<DenseQp*>(&dense), std::vector<double>(rows, 1e-12));
  }
  opt.set_ftol_rel(1e-16);
  opt.set_xtol_rel(1e-13);
  opt.set_maxeval(5000);
  double value = 0.0;
  opt.optimize(z, value);
  return Eigen::Map<Eigen::VectorXd>(z.data(), m);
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
  DenseQp dense;
  dense.h = h;
  dense.g = g;
  dense.lower.resize(m);
  dense.upper.resize(m);
  for (int k = 0; k < n; ++k) {
    dense.lower.segment(4 * k, 4) = qp.stages()[k].lower;
    dense.upper.segment(4 * k, 4) = qp.stages()[k].upper;
  }
  // sign (x_k,i - bound) >= 0 with x_k = c_k + G_k U.
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> offsets, l1, l2;
  for (int k = 1; k <= n; ++k) {
    const Box<6>& box = qp.state_box(k);
    for (int i = 0; i < 6; ++i) {
      for (int side = 0; side < 2; ++side) {
        const double bound = side == 0 ? box.lower[i] : box.upper[i];
        if (!std::isfinite(bound)) continue;
        const double sign = side == 0 ? 1.0 : -1.0;
        rows.push_back(sign * gk[k].row(i));
        offsets.push_back(sign * (ck[k][i] - bound));
        l1.push_back(box.soft_l1[i]);
        l2.push_back(box.soft_l2[i]);
      }
    }
  }
  const int count = static_cast<int>(rows.size());
  dense.rows.resize(count, m);
  for (int j = 0; j < count; ++j) dense.rows.row(j) = rows[j];
  dense.offsets = Eigen::Map<Eigen::VectorXd>(offsets.data(), count);
  dense.l1 = Eigen::Map<Eigen::VectorXd>(l1.data(), count);
  dense.l2 = Eigen::Map<Eigen::VectorXd>(l2.data(), count);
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

// Boxes on the states: a hard bound on the height from stage 4 on, and a
// soft (l1 + l2) lower bound on the lateral velocity that the start makes
// the first stage violate (the roll bound limits how fast vy can change).
// KKT holds, with the soft violations' own conditions, and the dense
// formulation (SLSQP over the inputs and the violations) finds nothing
// better.
TEST(StructuredQp, HardAndSoftStateBoxesMeetKktAndMatchADenseSolver) {
  std::mt19937 rng(5);
  QpOptions tight;
  tight.tolerance = 1e-12;
  const int n = 12;
  Qp qp(n, tight);
  FillCosts(&qp, &rng);
  for (auto& s : qp.stages()) {
    s.lower = Eigen::Vector4d(-5.0, -0.3, -0.3, -0.2);
    s.upper = Eigen::Vector4d(5.0, 0.3, 0.3, 0.2);
  }
  Eigen::Matrix<double, 6, 1> x0;
  x0 << 1.0, -1.0, 0.5, 0.5, -0.5, 0.2;
  ASSERT_EQ(qp.Solve(x0), QpStatus::kSolved);
  // 3 mm below the plan's highest point: reachable with the thrust bound.
  double highest = -1e9;
  for (int k = 4; k <= n; ++k) highest = std::max(highest, qp.x(k)[2]);
  const double ceiling = highest - 0.003;
  for (int k = 1; k <= n; ++k) {
    Box<6>& box = qp.state_box(k);
    if (k >= 4) box.upper[2] = ceiling;  // hard
    box.lower[4] = -0.3;                 // soft: vy starts at -0.5
    box.soft_l1[4] = 0.05;
    box.soft_l2[4] = 1.0;
  }
  ASSERT_EQ(qp.Solve(x0), QpStatus::kSolved) << qp.iterations();
  ExpectKkt(qp, x0, 1e-7);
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
  const DenseQp dense = Condense(qp, x0);
  Eigen::VectorXd u(4 * n);
  for (int k = 0; k < n; ++k) u.segment(4 * k, 4) = qp.u(k);
  const Eigen::VectorXd reference = SolveWithSlsqp(dense);
  const double cost = dense.CostWithPenalties(u);
  EXPECT_LE(cost, dense.CostWithPenalties(reference) + 1e-9 * std::abs(cost));
  EXPECT_LE((u - reference).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(qp.iterations(), 40);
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
