// Checks of a solved optimal-control QP (StructuredQpSolver<6, 4>): its KKT
// conditions, and the same QP condensed to the inputs for independent dense
// solvers (NLopt's SLSQP; an exact active-set solve of the input box).
#ifndef PROXIMA_TEST_SUPPORT_QP_CHECKS_H_
#define PROXIMA_TEST_SUPPORT_QP_CHECKS_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <nlopt.hpp>

#include "proxima/control/structured_qp.h"

namespace proxima::testing {

using Qp = StructuredQpSolver<6, 4>;

// KKT of the state box of x_k (hard or soft) at the solver's solution: the
// multipliers' term is added to the state's stationarity residual.
inline void ExpectStateBoxKkt(const Qp& qp, int k, double tolerance,
                              Eigen::Matrix<double, 6, 1>* rx) {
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
inline void ExpectKkt(const Qp& qp, const Eigen::Matrix<double, 6, 1>& x0, double tolerance) {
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
inline Eigen::VectorXd SolveWithSlsqp(const DenseQp& dense) {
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
  try {
    opt.optimize(z, value);
  } catch (const nlopt::roundoff_limited&) {
    // Converged as far as roundoff allows: z holds that point, and the
    // callers compare costs, not iterates.
  }
  return Eigen::Map<Eigen::VectorXd>(z.data(), m);
}

inline DenseQp Condense(const Qp& qp, const Eigen::Matrix<double, 6, 1>& x0) {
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

/// The exact solution of a condensed QP whose only constraints are the
/// input box (no state rows): a primal-dual active-set iteration
/// (Hintermueller, Ito and Kunisch's rule) from the active set of `*u`, each
/// step one dense solve on the free inputs. True only if it settles on a
/// point that meets the KKT conditions to roundoff: free inputs inside the
/// box with a zero gradient, bound ones with the gradient pointing out.
inline bool SolveInputBoxExactly(const DenseQp& dense, Eigen::VectorXd* u) {
  const int m = static_cast<int>(dense.g.size());
  if (dense.offsets.size() != 0) return false;
  const double scale = 1.0 + dense.g.cwiseAbs().maxCoeff();
  auto near = [](double a, double b) { return std::abs(a - b) <= 1e-7 * (1.0 + std::abs(b)); };
  std::vector<int> side(m, 0);  // -1 on the lower bound, +1 on the upper, 0 free
  for (int i = 0; i < m; ++i) {
    if (near((*u)[i], dense.lower[i])) side[i] = -1;
    if (near((*u)[i], dense.upper[i])) side[i] = 1;
  }
  for (int iteration = 0; iteration < 50; ++iteration) {
    std::vector<int> free;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < m; ++i) {
      if (side[i] == 0) free.push_back(i);
      if (side[i] < 0) x[i] = dense.lower[i];
      if (side[i] > 0) x[i] = dense.upper[i];
    }
    const int nf = static_cast<int>(free.size());
    Eigen::MatrixXd h_ff(nf, nf);
    Eigen::VectorXd rhs(nf);
    const Eigen::VectorXd fixed_gradient = dense.h * x + dense.g;
    for (int a = 0; a < nf; ++a) {
      rhs[a] = -fixed_gradient[free[a]];
      for (int b = 0; b < nf; ++b) h_ff(a, b) = dense.h(free[a], free[b]);
    }
    const Eigen::VectorXd x_free = h_ff.ldlt().solve(rhs);
    for (int a = 0; a < nf; ++a) x[free[a]] = x_free[a];
    const Eigen::VectorXd gradient = dense.h * x + dense.g;
    bool changed = false;
    for (int i = 0; i < m; ++i) {
      int next = 0;
      if (std::isfinite(dense.lower[i]) && gradient[i] / scale + dense.lower[i] - x[i] > 0.0) {
        next = -1;
      }
      if (std::isfinite(dense.upper[i]) && -gradient[i] / scale + x[i] - dense.upper[i] > 0.0) {
        next = 1;
      }
      changed = changed || next != side[i];
      side[i] = next;
    }
    if (changed) continue;
    for (int i = 0; i < m; ++i) {
      const double slack = 1e-12 * (1.0 + std::abs(x[i]));
      if (side[i] == 0 && (x[i] < dense.lower[i] - slack || x[i] > dense.upper[i] + slack ||
                           std::abs(gradient[i]) > 1e-9 * scale)) {
        return false;
      }
      if (side[i] * gradient[i] > 1e-12 * scale) return false;
    }
    *u = x;
    return true;
  }
  return false;
}

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_SUPPORT_QP_CHECKS_H_
