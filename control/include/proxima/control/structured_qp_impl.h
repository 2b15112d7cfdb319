#ifndef PROXIMA_CONTROL_STRUCTURED_QP_IMPL_H_
#define PROXIMA_CONTROL_STRUCTURED_QP_IMPL_H_

// Implementation of StructuredQpSolver; include it to instantiate the solver
// for sizes other than the explicitly instantiated <6, 4>.

#include <algorithm>

#include "proxima/control/structured_qp.h"

namespace proxima {

template <int NX, int NU>
StructuredQpSolver<NX, NU>::StructuredQpSolver(int horizon, QpOptions options)
    : horizon_(horizon), options_(options) {
  std::string error;
  if (horizon < 1) throw std::invalid_argument("QP horizon must be >= 1");
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  const int n = horizon;
  stages_.resize(n);
  for (auto* v : {&x_, &nu_, &res_x_, &dx_, &dnu_, &p_}) v->assign(n + 1, StateVector::Zero());
  res_dyn_.assign(n, StateVector::Zero());
  for (auto* v : {&u_, &slack_lower_, &slack_upper_, &lambda_lower_, &lambda_upper_,
                  &has_lower_, &has_upper_, &res_u_, &res_u_mod_, &du_, &dll_, &dlu_,
                  &res_comp_lower_, &res_comp_upper_, &feedforward_}) {
    v->assign(n, InputVector::Zero());
  }
  P_.assign(n + 1, StateMatrix::Zero());
  gain_.assign(n, Eigen::Matrix<double, NU, NX>::Zero());
  input_hessian_.resize(n);
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::Factorize(bool with_barrier) {
  P_[horizon_] = terminal_Q_;
  for (int k = horizon_ - 1; k >= 0; --k) {
    const QpStage<NX, NU>& s = stages_[k];
    const StateMatrix& P = P_[k + 1];
    Eigen::Matrix<double, NU, NU> h = s.R + s.B.transpose() * P * s.B;
    if (with_barrier) {
      for (int i = 0; i < NU; ++i) {
        if (has_lower_[k][i] > 0) h(i, i) += lambda_lower_[k][i] / slack_lower_[k][i];
        if (has_upper_[k][i] > 0) h(i, i) += lambda_upper_[k][i] / slack_upper_[k][i];
      }
    }
    input_hessian_[k].compute(h);
    if (input_hessian_[k].info() != Eigen::Success) return false;
    const Eigen::Matrix<double, NU, NX> g = s.B.transpose() * P * s.A;
    gain_[k] = -input_hessian_[k].solve(g);
    StateMatrix next = s.Q + s.A.transpose() * P * s.A + g.transpose() * gain_[k];
    P_[k] = 0.5 * (next + next.transpose());
  }
  return P_[0].allFinite();
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::RiccatiSolve(
    const std::vector<StateVector>& lin_x, const std::vector<InputVector>& lin_u,
    const std::vector<StateVector>& offset, const StateVector& x_init,
    std::vector<StateVector>* xs, std::vector<InputVector>* us,
    std::vector<StateVector>* costates) {
  BackwardPass(lin_x, lin_u, offset);
  ForwardSweep(offset, x_init, xs, us, costates);
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::BackwardPass(const std::vector<StateVector>& lin_x,
                                              const std::vector<InputVector>& lin_u,
                                              const std::vector<StateVector>& offset) {
  p_[horizon_] = lin_x[horizon_];
  for (int k = horizon_ - 1; k >= 0; --k) {
    const QpStage<NX, NU>& s = stages_[k];
    const StateVector carried = P_[k + 1] * offset[k] + p_[k + 1];
    const InputVector g = lin_u[k] + s.B.transpose() * carried;
    feedforward_[k] = -input_hessian_[k].solve(g);
    p_[k] = lin_x[k] + s.A.transpose() * carried + gain_[k].transpose() * g;
  }
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::ForwardSweep(const std::vector<StateVector>& offset,
                                              const StateVector& x_init,
                                              std::vector<StateVector>* xs,
                                              std::vector<InputVector>* us,
                                              std::vector<StateVector>* costates) {
  (*xs)[0] = x_init;
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    (*us)[k] = gain_[k] * (*xs)[k] + feedforward_[k];
    (*xs)[k + 1] = s.A * (*xs)[k] + s.B * (*us)[k] + offset[k];
    (*costates)[k + 1] = P_[k + 1] * (*xs)[k + 1] + p_[k + 1];
  }
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::PrepareUnconstrained() {
  iterations_ = 1;
  if (!Factorize(false)) return QpStatus::kNumericalFailure;
  for (int k = 1; k < horizon_; ++k) res_x_[k] = stages_[k].q;
  res_x_[horizon_] = terminal_q_;
  for (int k = 0; k < horizon_; ++k) {
    res_u_[k] = stages_[k].r;
    res_dyn_[k] = stages_[k].b;
    lambda_lower_[k].setZero();
    lambda_upper_[k].setZero();
  }
  BackwardPass(res_x_, res_u_, res_dyn_);
  return p_[0].allFinite() ? QpStatus::kSolved : QpStatus::kNumericalFailure;
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::FeedbackUnconstrained(const StateVector& x0) {
  ForwardSweep(res_dyn_, x0, &x_, &u_, &nu_);
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::SolveUnconstrained(const StateVector& x0) {
  const QpStatus status = PrepareUnconstrained();
  if (status != QpStatus::kSolved) return status;
  FeedbackUnconstrained(x0);
  return x_[horizon_].allFinite() ? QpStatus::kSolved : QpStatus::kNumericalFailure;
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::InputsWithinBounds() const {
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    if ((u_[k].array() < s.lower.array()).any() || (u_[k].array() > s.upper.array()).any()) {
      return false;
    }
  }
  return true;
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::ComputeResiduals() {
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    res_dyn_[k] = s.A * x_[k] + s.B * u_[k] + s.b - x_[k + 1];
    res_u_[k] = s.R * u_[k] + s.r + s.B.transpose() * nu_[k + 1] - lambda_lower_[k] +
                lambda_upper_[k];
    if (k > 0) res_x_[k] = s.Q * x_[k] + s.q + s.A.transpose() * nu_[k + 1] - nu_[k];
  }
  res_x_[horizon_] = terminal_Q_ * x_[horizon_] + terminal_q_ - nu_[horizon_];
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::DualSteps() {
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < NU; ++i) {
      dll_[k][i] = has_lower_[k][i] > 0
                       ? (-res_comp_lower_[k][i] - lambda_lower_[k][i] * du_[k][i]) /
                             slack_lower_[k][i]
                       : 0.0;
      dlu_[k][i] = has_upper_[k][i] > 0
                       ? (-res_comp_upper_[k][i] + lambda_upper_[k][i] * du_[k][i]) /
                             slack_upper_[k][i]
                       : 0.0;
    }
  }
}

template <int NX, int NU>
double StructuredQpSolver<NX, NU>::StepLength() const {
  double alpha = 1.0;
  auto limit = [&](double value, double step) {
    if (step < 0.0) alpha = std::min(alpha, -value / step);
  };
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < NU; ++i) {
      if (has_lower_[k][i] > 0) {
        limit(slack_lower_[k][i], du_[k][i]);
        limit(lambda_lower_[k][i], dll_[k][i]);
      }
      if (has_upper_[k][i] > 0) {
        limit(slack_upper_[k][i], -du_[k][i]);
        limit(lambda_upper_[k][i], dlu_[k][i]);
      }
    }
  }
  return alpha;
}

template <int NX, int NU>
double StructuredQpSolver<NX, NU>::DualityMeasure(double alpha) const {
  double sum = 0.0;
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < NU; ++i) {
      if (has_lower_[k][i] > 0) {
        sum += (slack_lower_[k][i] + alpha * du_[k][i]) *
               (lambda_lower_[k][i] + alpha * dll_[k][i]);
      }
      if (has_upper_[k][i] > 0) {
        sum += (slack_upper_[k][i] - alpha * du_[k][i]) *
               (lambda_upper_[k][i] + alpha * dlu_[k][i]);
      }
    }
  }
  return sum / num_inequalities_;
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::Solve(const StateVector& x0) {
  num_inequalities_ = 0;
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    for (int i = 0; i < NU; ++i) {
      if (std::isnan(s.lower[i]) || std::isnan(s.upper[i]) || s.lower[i] > s.upper[i]) {
        return QpStatus::kInfeasible;
      }
      has_lower_[k][i] = std::isfinite(s.lower[i]) ? 1.0 : 0.0;
      has_upper_[k][i] = std::isfinite(s.upper[i]) ? 1.0 : 0.0;
      num_inequalities_ += static_cast<int>(has_lower_[k][i] + has_upper_[k][i]);
    }
  }
  if (num_inequalities_ == 0) return SolveUnconstrained(x0);

  // Start strictly inside the bounds from the previous inputs, on the
  // dynamics, with unit multipliers.
  x_[0] = x0;
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    for (int i = 0; i < NU; ++i) {
      const double width = s.upper[i] - s.lower[i];
      const double margin = std::isfinite(width) ? std::min(1.0, 0.1 * width) : 1.0;
      double v = std::isfinite(u_[k][i]) ? u_[k][i] : 0.0;
      if (has_lower_[k][i] > 0) v = std::max(v, s.lower[i] + margin);
      if (has_upper_[k][i] > 0) v = std::min(v, s.upper[i] - margin);
      if (has_lower_[k][i] > 0 && has_upper_[k][i] > 0 && width <= 2.0 * margin) {
        v = 0.5 * (s.lower[i] + s.upper[i]);
      }
      u_[k][i] = v;
      slack_lower_[k][i] = has_lower_[k][i] > 0 ? v - s.lower[i] : 0.0;
      slack_upper_[k][i] = has_upper_[k][i] > 0 ? s.upper[i] - v : 0.0;
      lambda_lower_[k][i] = has_lower_[k][i];
      lambda_upper_[k][i] = has_upper_[k][i];
    }
    x_[k + 1] = s.A * x_[k] + s.B * u_[k] + s.b;
  }
  for (auto& v : nu_) v.setZero();
  // The tolerance is relative to the size of the problem's linear terms.
  double scale = terminal_q_.template lpNorm<Eigen::Infinity>();
  for (const QpStage<NX, NU>& s : stages_) {
    scale = std::max({scale, s.q.template lpNorm<Eigen::Infinity>(),
                      s.r.template lpNorm<Eigen::Infinity>(),
                      s.b.template lpNorm<Eigen::Infinity>()});
  }
  const double tolerance = options_.tolerance * (1.0 + scale);

  const StateVector zero = StateVector::Zero();
  // Mehrotra's corrector can stall (mu cycling at a degenerate bound, e.g.
  // a yaw with almost no weight); once mu fails to fall by 10 %, the solve
  // continues with plain centred steps (sigma = 0.1), which always reduce it.
  double previous_mu = std::numeric_limits<double>::infinity();
  bool stalled = false;
  for (iterations_ = 0; iterations_ < options_.max_iterations; ++iterations_) {
    ComputeResiduals();
    const double mu = DualityMeasure(0.0);
    double residual = 0.0;
    for (int k = 0; k < horizon_; ++k) {
      residual = std::max({residual, res_dyn_[k].template lpNorm<Eigen::Infinity>(),
                           res_u_[k].template lpNorm<Eigen::Infinity>(),
                           res_x_[k + 1].template lpNorm<Eigen::Infinity>()});
    }
    if (!std::isfinite(residual) || !std::isfinite(mu)) return QpStatus::kNumericalFailure;
    if (residual <= tolerance && mu <= tolerance) return QpStatus::kSolved;
    if (!Factorize(true)) return QpStatus::kNumericalFailure;
    stalled = stalled || mu > 0.9 * previous_mu;
    previous_mu = mu;

    // Predictor (affine scaling), then Mehrotra's corrector on the same
    // factorisation; or one centred step with sigma = 0.1 when stalled.
    for (int pass = stalled ? 1 : 0; pass < 2; ++pass) {
      double sigma_mu = 0.1 * mu;
      if (pass == 0) sigma_mu = 0.0;
      if (pass == 1 && !stalled) {
        const double mu_affine = DualityMeasure(StepLength());
        sigma_mu = std::min(1.0, std::pow(mu_affine / mu, 3)) * mu;
      }
      const bool corrector = pass == 1 && !stalled;
      for (int k = 0; k < horizon_; ++k) {
        for (int i = 0; i < NU; ++i) {
          const double cross_lower = corrector ? du_[k][i] * dll_[k][i] : 0.0;
          const double cross_upper = corrector ? -du_[k][i] * dlu_[k][i] : 0.0;
          res_comp_lower_[k][i] =
              slack_lower_[k][i] * lambda_lower_[k][i] + cross_lower - sigma_mu;
          res_comp_upper_[k][i] =
              slack_upper_[k][i] * lambda_upper_[k][i] + cross_upper - sigma_mu;
          double modified = res_u_[k][i];
          if (has_lower_[k][i] > 0) modified += res_comp_lower_[k][i] / slack_lower_[k][i];
          if (has_upper_[k][i] > 0) modified -= res_comp_upper_[k][i] / slack_upper_[k][i];
          res_u_mod_[k][i] = modified;
        }
      }
      RiccatiSolve(res_x_, res_u_mod_, res_dyn_, zero, &dx_, &du_, &dnu_);
      DualSteps();
    }
    const double alpha = std::min(1.0, 0.995 * StepLength());
    for (int k = 0; k < horizon_; ++k) {
      x_[k + 1] += alpha * dx_[k + 1];
      nu_[k + 1] += alpha * dnu_[k + 1];
      u_[k] += alpha * du_[k];
      for (int i = 0; i < NU; ++i) {
        if (has_lower_[k][i] > 0) {
          slack_lower_[k][i] += alpha * du_[k][i];
          lambda_lower_[k][i] += alpha * dll_[k][i];
        }
        if (has_upper_[k][i] > 0) {
          slack_upper_[k][i] -= alpha * du_[k][i];
          lambda_upper_[k][i] += alpha * dlu_[k][i];
        }
      }
    }
  }
  return QpStatus::kIterationLimit;
}

}  // namespace proxima

#endif  // PROXIMA_CONTROL_STRUCTURED_QP_IMPL_H_
