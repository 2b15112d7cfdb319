#ifndef PROXIMA_CONTROL_INTERNAL_STRUCTURED_QP_IMPL_H_
#define PROXIMA_CONTROL_INTERNAL_STRUCTURED_QP_IMPL_H_

// Implementation of StructuredQpSolver; include it to instantiate the solver
// for sizes other than the explicitly instantiated <6, 4>.

#include <algorithm>

#include "proxima/control/structured_qp.h"
#include "proxima/models/small_solve.h"

namespace proxima {

template <int NX, int NU>
StructuredQpSolver<NX, NU>::StructuredQpSolver(int horizon, QpOptions options)
    : horizon_(horizon), options_(options) {
  std::string error;
  if (horizon < 1) throw std::invalid_argument("QP horizon must be >= 1");
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  const int n = horizon;
  stages_.resize(n);
  for (auto* v : {&x_, &nu_, &res_x_, &res_x_mod_, &dx_, &dnu_, &p_, &state_diagonal_}) {
    v->assign(n + 1, StateVector::Zero());
  }
  res_dyn_.assign(n, StateVector::Zero());
  for (auto* v : {&u_, &res_u_, &res_u_mod_, &du_, &feedforward_, &input_diagonal_}) {
    v->assign(n, InputVector::Zero());
  }
  state_boxes_.resize(n + 1);
  input_barriers_.resize(n);
  state_barriers_.resize(n + 1);
  P_.assign(n + 1, StateMatrix::Zero());
  gain_.assign(n, Eigen::Matrix<double, NU, NX>::Zero());
  input_hessian_inverse_.assign(n, Eigen::Matrix<double, NU, NU>::Zero());
  fixed_.assign(n, InputVector::Zero());
  active_set_.assign(n, Eigen::Matrix<int, NU, 1>::Zero());
  fixed_hessian_.assign(n, Eigen::Matrix<double, NU, NU>::Zero());
  fixed_cross_.assign(n, Eigen::Matrix<double, NU, NX>::Zero());
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::Factorize(bool with_barrier, bool with_fixed) {
  P_[horizon_] = terminal_Q_;
  if (with_barrier) P_[horizon_].diagonal() += state_diagonal_[horizon_];
  for (int k = horizon_ - 1; k >= 0; --k) {
    const QpStage<NX, NU>& s = stages_[k];
    const StateMatrix& P = P_[k + 1];
    const Eigen::Matrix<double, NU, NX> bp = s.B.transpose() * P;
    Eigen::Matrix<double, NU, NU> h = s.R + bp * s.B;
    if (with_barrier) h.diagonal() += input_diagonal_[k];
    const Eigen::Matrix<double, NU, NX> g = bp * s.A;
    Eigen::Matrix<double, NU, NX> gain_rhs = g;
    if (with_fixed) {
      // A held input leaves the Hessian and the gain (its row of the
      // system becomes u_i = value); the cost-to-go below is unchanged in
      // form, since the gain's held rows are zero.
      fixed_hessian_[k] = h;
      fixed_cross_[k] = g;
      for (int i = 0; i < NU; ++i) {
        if (std::isnan(fixed_[k][i])) continue;
        h.row(i).setZero();
        h.col(i).setZero();
        h(i, i) = 1.0;
        gain_rhs.row(i).setZero();
      }
    }
    if (!InvertSpdSmall(h, &input_hessian_inverse_[k])) return false;
    gain_[k] = -input_hessian_inverse_[k] * gain_rhs;
    const StateMatrix pa = P * s.A;
    StateMatrix next = s.Q + s.A.transpose() * pa + g.transpose() * gain_[k];
    if (with_barrier && k > 0) next.diagonal() += state_diagonal_[k];
    P_[k] = 0.5 * (next + next.transpose());
  }
  return P_[0].allFinite();
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::RiccatiSolve(
    const std::vector<StateVector>& lin_x, const std::vector<InputVector>& lin_u,
    const std::vector<StateVector>& offset, const StateVector& x_init, std::vector<StateVector>* xs,
    std::vector<InputVector>* us, std::vector<StateVector>* costates) {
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
    feedforward_[k] = -input_hessian_inverse_[k] * g;
    p_[k] = lin_x[k] + s.A.transpose() * carried + gain_[k].transpose() * g;
  }
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::BackwardPassFixed(const std::vector<StateVector>& offset) {
  p_[horizon_] = terminal_q_;
  for (int k = horizon_ - 1; k >= 0; --k) {
    const QpStage<NX, NU>& s = stages_[k];
    const StateVector carried = P_[k + 1] * offset[k] + p_[k + 1];
    const InputVector g = s.r + s.B.transpose() * carried;
    // Free inputs: H_ff k_f = -(g_f + H_fc value_c); held ones: k_c = value_c.
    InputVector rhs = g, held = InputVector::Zero();
    for (int i = 0; i < NU; ++i) {
      if (!std::isnan(fixed_[k][i])) held[i] = fixed_[k][i];
    }
    rhs += fixed_hessian_[k] * held;
    for (int i = 0; i < NU; ++i) {
      if (!std::isnan(fixed_[k][i])) rhs[i] = -held[i];
    }
    feedforward_[k] = -input_hessian_inverse_[k] * rhs;
    // With some inputs held the feed-forward no longer cancels the gain's
    // term: p = q + A' carried + (B'PA)' k in general.
    const StateVector q = k > 0 ? s.q : StateVector::Zero();
    p_[k] = q + s.A.transpose() * carried + fixed_cross_[k].transpose() * feedforward_[k];
  }
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::Polish() {
  // Input bounds only: with a state bound binding the equality QP of the
  // inputs' would not be the QP's.
  for (int k = 1; k <= horizon_; ++k) {
    for (int i = 0; i < NX; ++i) {
      if (state_barriers_[k].BindingSide(i) != 0) return false;
    }
  }
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < NU; ++i) fixed_[k][i] = HeldBound(k, i, input_barriers_[k].BindingSide(i));
  }
  return SolveActiveSet();
}

template <int NX, int NU>
double StructuredQpSolver<NX, NU>::HeldBound(int k, int i, int side) const {
  const double bound = side < 0 ? stages_[k].lower[i] : stages_[k].upper[i];
  return side != 0 && std::isfinite(bound) ? bound : std::numeric_limits<double>::quiet_NaN();
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::AcceptActiveSet() {
  iterations_ = 0;
  polished_ = true;
  RecordActiveSet();
  return QpStatus::kSolved;
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::RecordActiveSet() {
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < NU; ++i) {
      if (polished_) {
        active_set_[k][i] = std::isnan(fixed_[k][i])              ? 0
                            : fixed_[k][i] == stages_[k].lower[i] ? -1
                                                                  : 1;
      } else {
        active_set_[k][i] = input_barriers_[k].BindingSide(i);
      }
    }
  }
  has_active_set_ = true;
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::ShiftActiveSet(int stages) {
  if (stages <= 0) return;
  for (int k = 0; k < horizon_; ++k) {
    active_set_[k] = active_set_[std::min(k + stages, horizon_ - 1)];
  }
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::PrepareHeld() {
  if (!Factorize(false, true)) return false;
  for (int k = 0; k < horizon_; ++k) res_dyn_[k] = stages_[k].b;
  BackwardPassFixed(res_dyn_);
  return p_[0].allFinite();
}

template <int NX, int NU>
typename StructuredQpSolver<NX, NU>::HeldOutcome StructuredQpSolver<NX, NU>::SweepHeld() {
  // Into the Newton-step storage, so that a rejected set leaves the
  // interior point's iterate as it was.
  ForwardSweep(res_dyn_, x_[0], &dx_, &du_, &dnu_);
  // Feasible, and the held inputs' multipliers (from stationarity) >= 0?
  // Where not, the set changes as a primal-dual active-set method's does:
  // a free input beyond a bound is held on it, a held one with a negative
  // multiplier is freed.
  const double slack = 1e-12;
  bool optimal = true;
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    const InputVector gradient = s.R * du_[k] + s.r + s.B.transpose() * dnu_[k + 1];
    InputVector lower = InputVector::Zero(), upper = InputVector::Zero();
    for (int i = 0; i < NU; ++i) {
      if (!std::isfinite(du_[k][i])) return HeldOutcome::kFailed;
      const double scale = slack * (1.0 + std::abs(du_[k][i]));
      double& held = fixed_[k][i];
      if (std::isnan(held)) {
        if (du_[k][i] < s.lower[i] - scale) held = s.lower[i];
        if (du_[k][i] > s.upper[i] + scale) held = s.upper[i];
        optimal = optimal && std::isnan(held);
      } else if (held == s.lower[i]) {
        lower[i] = gradient[i];
      } else {
        upper[i] = -gradient[i];
      }
      if (lower[i] < 0.0 || upper[i] < 0.0) {
        held = std::numeric_limits<double>::quiet_NaN();
        optimal = false;
      }
    }
    res_u_mod_[k] = lower;  // the interior point's scratch, free now
    res_u_[k] = upper;
    // A state bound that binds is beyond what holding inputs can meet.
    const Box<NX>& box = state_boxes_[k + 1];
    const StateVector& x = dx_[k + 1];
    if (!x.allFinite() || (x.array() < box.lower.array() - slack).any() ||
        (x.array() > box.upper.array() + slack).any()) {
      return HeldOutcome::kFailed;
    }
  }
  if (!optimal) return HeldOutcome::kChanged;
  for (int k = 0; k < horizon_; ++k) {
    x_[k + 1] = dx_[k + 1];
    u_[k] = du_[k];
    nu_[k + 1] = dnu_[k + 1];
    input_barriers_[k].SetSolution(u_[k], res_u_mod_[k], res_u_[k]);
    state_barriers_[k + 1].SetSolution(x_[k + 1], StateVector::Zero(), StateVector::Zero());
  }
  return HeldOutcome::kOptimal;
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::ContinueActiveSet(HeldOutcome outcome) {
  for (int change = 0; outcome == HeldOutcome::kChanged && change < kMaxActiveSetChanges;
       ++change) {
    outcome = PrepareHeld() ? SweepHeld() : HeldOutcome::kFailed;
  }
  return outcome == HeldOutcome::kOptimal;
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::SolveActiveSet() {
  return PrepareHeld() && ContinueActiveSet(SweepHeld());
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::HoldRememberedActiveSet() {
  if (!options_.warm_start || !has_active_set_) return false;
  bool any = false;
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < NU; ++i) {
      fixed_[k][i] = HeldBound(k, i, active_set_[k][i]);
      any = any || !std::isnan(fixed_[k][i]);
    }
  }
  return any;
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::Prepare() {
  // The barriers only where a remembered set is held (the unconstrained
  // preparation needs none).
  held_prepared_ =
      HoldRememberedActiveSet() && SetupBarriers() && num_inequalities_ > 0 && PrepareHeld();
  if (held_prepared_) {
    iterations_ = 0;
    return QpStatus::kSolved;
  }
  return PrepareUnconstrained();
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::Feedback(const StateVector& x0) {
  constraints_active_ = false;
  polished_ = false;
  if (held_prepared_) {
    held_prepared_ = false;
    x_[0] = x0;
    if (ContinueActiveSet(SweepHeld())) {
      constraints_active_ = true;
      return AcceptActiveSet();
    }
    // The remembered set no longer holds: as without one.
    const QpStatus prepared = PrepareUnconstrained();
    if (prepared != QpStatus::kSolved) return prepared;
  }
  FeedbackUnconstrained(x0);
  if (!x_[horizon_].allFinite()) return QpStatus::kNumericalFailure;
  if (WithinBounds()) {
    has_active_set_ = false;
    return QpStatus::kSolved;
  }
  constraints_active_ = true;
  return SetupBarriers() ? SolveInteriorPoint(x0) : QpStatus::kInfeasible;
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
    input_barriers_[k].Clear();
    state_barriers_[k + 1].Clear();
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
bool StructuredQpSolver<NX, NU>::WithinBounds() const {
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    const Box<NX>& box = state_boxes_[k + 1];
    if ((u_[k].array() < s.lower.array()).any() || (u_[k].array() > s.upper.array()).any() ||
        (x_[k + 1].array() < box.lower.array()).any() ||
        (x_[k + 1].array() > box.upper.array()).any()) {
      return false;
    }
  }
  return true;
}

template <int NX, int NU>
double StructuredQpSolver<NX, NU>::ComputeResiduals() {
  double box_residual = 0.0;
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    res_dyn_[k] = s.A * x_[k] + s.B * u_[k] + s.b - x_[k + 1];
    res_u_[k] = s.R * u_[k] + s.r + s.B.transpose() * nu_[k + 1];
    box_residual = std::max(box_residual, input_barriers_[k].AddResiduals(u_[k], &res_u_[k]));
    if (k > 0) res_x_[k] = s.Q * x_[k] + s.q + s.A.transpose() * nu_[k + 1] - nu_[k];
  }
  res_x_[horizon_] = terminal_Q_ * x_[horizon_] + terminal_q_ - nu_[horizon_];
  for (int k = 1; k <= horizon_; ++k) {
    box_residual = std::max(box_residual, state_barriers_[k].AddResiduals(x_[k], &res_x_[k]));
  }
  return box_residual;
}

template <int NX, int NU>
double StructuredQpSolver<NX, NU>::StepLength() const {
  double alpha = 1.0;
  for (int k = 0; k < horizon_; ++k) {
    alpha = state_barriers_[k + 1].StepLength(input_barriers_[k].StepLength(alpha));
  }
  return alpha;
}

template <int NX, int NU>
double StructuredQpSolver<NX, NU>::DualityMeasure(double alpha) const {
  double sum = 0.0;
  for (int k = 0; k < horizon_; ++k) {
    sum +=
        input_barriers_[k].Complementarity(alpha) + state_barriers_[k + 1].Complementarity(alpha);
  }
  return sum / num_inequalities_;
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::SetupBarriers() {
  num_inequalities_ = 0;
  for (int k = 0; k < horizon_; ++k) {
    Box<NU> input_box;
    input_box.lower = stages_[k].lower;
    input_box.upper = stages_[k].upper;
    if (!input_barriers_[k].Setup(input_box) ||
        !state_barriers_[k + 1].Setup(state_boxes_[k + 1])) {
      return false;
    }
    num_inequalities_ += input_barriers_[k].count() + state_barriers_[k + 1].count();
  }
  return true;
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::Initialize(const StateVector& x0) {
  // Inputs strictly inside their bounds, from the previous ones.
  x_[0] = x0;
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    for (int i = 0; i < NU; ++i) {
      const bool has_lower = std::isfinite(s.lower[i]), has_upper = std::isfinite(s.upper[i]);
      const double width = s.upper[i] - s.lower[i];
      const double margin = std::isfinite(width) ? std::min(1.0, 0.1 * width) : 1.0;
      double v = std::isfinite(u_[k][i]) ? u_[k][i] : 0.0;
      if (has_lower) v = std::max(v, s.lower[i] + margin);
      if (has_upper) v = std::min(v, s.upper[i] - margin);
      if (has_lower && has_upper && width <= 2.0 * margin) v = 0.5 * (s.lower[i] + s.upper[i]);
      u_[k][i] = v;
    }
    x_[k + 1] = s.A * x_[k] + s.B * u_[k] + s.b;
    input_barriers_[k].Initialize(u_[k]);
    state_barriers_[k + 1].Initialize(x_[k + 1]);
  }
  for (auto& v : nu_) v.setZero();
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::NewtonDirection(double sigma_mu, bool corrector) {
  for (int k = 0; k < horizon_; ++k) {
    res_u_mod_[k] = res_u_[k];
    input_barriers_[k].AddGradient(sigma_mu, corrector, &res_u_mod_[k]);
    res_x_mod_[k + 1] = res_x_[k + 1];
    state_barriers_[k + 1].AddGradient(sigma_mu, corrector, &res_x_mod_[k + 1]);
  }
  RiccatiSolve(res_x_mod_, res_u_mod_, res_dyn_, StateVector::Zero(), &dx_, &du_, &dnu_);
  for (int k = 0; k < horizon_; ++k) {
    input_barriers_[k].RecoverSteps(du_[k]);
    state_barriers_[k + 1].RecoverSteps(dx_[k + 1]);
  }
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::Solve(const StateVector& x0) {
  polished_ = false;
  if (!SetupBarriers()) return QpStatus::kInfeasible;
  if (num_inequalities_ == 0) return SolveUnconstrained(x0);
  if (HoldRememberedActiveSet()) {
    x_[0] = x0;
    if (SolveActiveSet()) return AcceptActiveSet();
  }
  return SolveInteriorPoint(x0);
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::SolveInteriorPoint(const StateVector& x0) {
  Initialize(x0);
  // The tolerance is relative to the size of the problem's linear terms.
  double scale = terminal_q_.template lpNorm<Eigen::Infinity>();
  for (const QpStage<NX, NU>& s : stages_) {
    scale =
        std::max({scale, s.q.template lpNorm<Eigen::Infinity>(),
                  s.r.template lpNorm<Eigen::Infinity>(), s.b.template lpNorm<Eigen::Infinity>()});
  }
  const double tolerance = options_.tolerance * (1.0 + scale);

  // Mehrotra's corrector can stall (mu cycling at a degenerate bound, e.g.
  // a yaw with almost no weight); once mu fails to fall by 10 %, the solve
  // continues with plain centred steps (sigma = 0.1), which always reduce it.
  double previous_mu = std::numeric_limits<double>::infinity();
  bool stalled = false;
  for (iterations_ = 0; iterations_ < options_.max_iterations; ++iterations_) {
    double residual = ComputeResiduals();
    const double mu = DualityMeasure(0.0);
    for (int k = 0; k < horizon_; ++k) {
      residual = std::max({residual, res_dyn_[k].template lpNorm<Eigen::Infinity>(),
                           res_u_[k].template lpNorm<Eigen::Infinity>(),
                           res_x_[k + 1].template lpNorm<Eigen::Infinity>()});
    }
    if (!std::isfinite(residual) || !std::isfinite(mu)) return QpStatus::kNumericalFailure;
    if (residual <= tolerance && mu <= tolerance) {
      polished_ = options_.polish && Polish();
      RecordActiveSet();
      return QpStatus::kSolved;
    }
    for (int k = 0; k < horizon_; ++k) {
      input_diagonal_[k].setZero();
      input_barriers_[k].AddHessianDiagonal(&input_diagonal_[k]);
      state_diagonal_[k + 1].setZero();
      state_barriers_[k + 1].AddHessianDiagonal(&state_diagonal_[k + 1]);
    }
    if (!Factorize(true)) return QpStatus::kNumericalFailure;
    stalled = stalled || mu > 0.9 * previous_mu;
    previous_mu = mu;
    if (stalled) {
      NewtonDirection(0.1 * mu, false);
    } else {
      // Predictor (affine scaling), then Mehrotra's corrector on the same
      // factorisation.
      NewtonDirection(0.0, false);
      const double mu_affine = DualityMeasure(StepLength());
      NewtonDirection(std::min(1.0, std::pow(mu_affine / mu, 3)) * mu, true);
    }
    const double alpha = std::min(1.0, 0.995 * StepLength());
    for (int k = 0; k < horizon_; ++k) {
      x_[k + 1] += alpha * dx_[k + 1];
      nu_[k + 1] += alpha * dnu_[k + 1];
      u_[k] += alpha * du_[k];
      input_barriers_[k].Step(alpha);
      state_barriers_[k + 1].Step(alpha);
    }
  }
  return QpStatus::kIterationLimit;
}

}  // namespace proxima

#endif  // PROXIMA_CONTROL_INTERNAL_STRUCTURED_QP_IMPL_H_
