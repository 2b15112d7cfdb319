#ifndef PROXIMA_CONTROL_INTERNAL_STRUCTURED_QP_IMPL_H_
#define PROXIMA_CONTROL_INTERNAL_STRUCTURED_QP_IMPL_H_

// Implementation of StructuredQpSolver; include it to instantiate the solver
// for sizes other than the explicitly instantiated <6, 4>.

#include <algorithm>

#include "proxima/control/internal/stage_transition.h"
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
  transitions_.resize(n);
  active_set_.assign(n, Eigen::Matrix<int, NU, 1>::Zero());
  fixed_hessian_.assign(n, Eigen::Matrix<double, NU, NU>::Zero());
  fixed_cross_.assign(n, Eigen::Matrix<double, NU, NX>::Zero());
  held_state_.assign(n + 1, Eigen::Matrix<int, NX, 1>::Zero());
  violation_peak_.assign(n + 1, Eigen::Matrix<int, NX, 1>::Zero());
  state_active_set_.assign(n + 1, Eigen::Matrix<int, NX, 1>::Zero());
  held_count_.assign(n, 0);
  previous_input_iterate_.resize(n);
  previous_state_iterate_.resize(n + 1);
  held_components_.assign(n, Eigen::Matrix<int, NX, 1>::Zero());
  held_direction_.assign(n, Eigen::Matrix<double, NU, NX>::Zero());
  held_inverse_.assign(n, StateMatrix::Zero());
  held_multiplier_gain_.assign(n, StateMatrix::Zero());
  held_multiplier_offset_.assign(n, StateVector::Zero());
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::Factorize(bool with_barrier) {
  P_[horizon_] = terminal_Q_;
  if (with_barrier) P_[horizon_].diagonal() += state_diagonal_[horizon_];
  for (int k = horizon_ - 1; k >= 0; --k) {
    const QpStage<NX, NU>& s = stages_[k];
    const internal::StageTransition<NX>& a = transitions_[k];
    const StateMatrix& P = P_[k + 1];
    const Eigen::Matrix<double, NU, NX> bp = s.B.transpose() * P;
    Eigen::Matrix<double, NU, NU> h = s.R + bp * s.B;
    if (with_barrier) h.diagonal() += input_diagonal_[k];
    const Eigen::Matrix<double, NU, NX> g = a.RightOf(s.A, bp);
    if (!InvertSpdSmall(h, &input_hessian_inverse_[k])) return false;
    gain_[k] = -input_hessian_inverse_[k] * g;
    StateMatrix next = s.Q + a.TransposeTimes(s.A, a.RightOf(s.A, P)) + g.transpose() * gain_[k];
    if (with_barrier && k > 0) next.diagonal() += state_diagonal_[k];
    P_[k] = 0.5 * (next + next.transpose());
  }
  return P_[0].allFinite();
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::FactorizeHeld(int last_stale) {
  if (last_stale >= horizon_) {
    P_[horizon_] = terminal_Q_;
    if (state_bounded_) P_[horizon_].diagonal() += HeldPenaltyCurvature(horizon_);
  }
  for (int k = std::min(last_stale, horizon_ - 1); k >= 0; --k) {
    const QpStage<NX, NU>& s = stages_[k];
    const internal::StageTransition<NX>& a = transitions_[k];
    const StateMatrix& P = P_[k + 1];
    const Eigen::Matrix<double, NU, NX> bp = s.B.transpose() * P;
    fixed_hessian_[k] = s.R + bp * s.B;
    fixed_cross_[k] = a.RightOf(s.A, bp);
    // A held input leaves the Hessian and the gain (its row of the system
    // becomes u_i = value).
    Eigen::Matrix<double, NU, NU> h = fixed_hessian_[k];
    Eigen::Matrix<double, NU, NX> gain_rhs = fixed_cross_[k];
    for (int i = 0; i < NU; ++i) {
      if (std::isnan(fixed_[k][i])) continue;
      h.row(i).setZero();
      h.col(i).setZero();
      h(i, i) = 1.0;
      gain_rhs.row(i).setZero();
    }
    if (!InvertSpdSmall(h, &input_hessian_inverse_[k])) return false;
    gain_[k] = -input_hessian_inverse_[k] * gain_rhs;
    CollectHeldStates(k);
    StateMatrix next = s.Q + a.TransposeTimes(s.A, a.RightOf(s.A, P));
    if (held_count_[k] == 0) {
      // The gain minimises over the free inputs: the cost-to-go's form as
      // without holds (the held rows of the gain are zero).
      next += fixed_cross_[k].transpose() * gain_[k];
    } else {
      if (!EliminateHeldStates(k)) return false;
      // The constrained gain is no minimiser of the stage alone: the
      // cost-to-go of the policy u = K x + k in full.
      const Eigen::Matrix<double, NU, NX> hk = fixed_hessian_[k] * gain_[k] + fixed_cross_[k];
      next += gain_[k].transpose() * hk + fixed_cross_[k].transpose() * gain_[k];
    }
    if (state_bounded_ && k > 0) next.diagonal() += HeldPenaltyCurvature(k);
    P_[k] = 0.5 * (next + next.transpose());
  }
  return P_[0].allFinite();
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::CollectHeldStates(int k) {
  const QpStage<NX, NU>& s = stages_[k];
  held_count_[k] = 0;
  if (!state_bounded_) return;
  int count = 0;
  for (int i = 0; i < NX; ++i) {
    if (std::abs(held_state_[k + 1][i]) != 1) continue;
    // The stage's free inputs must carry the equality: where they leave
    // its row of B almost empty (a height held with the thrust on its
    // bound), the hold is released, and the sweep's check decides.
    double full = 0.0, free = 0.0;
    for (int j = 0; j < NU; ++j) {
      full = std::max(full, std::abs(s.B(i, j)));
      if (std::isnan(fixed_[k][j])) free = std::max(free, std::abs(s.B(i, j)));
    }
    if (free > 1e-6 * full) {
      held_components_[k][count++] = i;
    } else {
      held_state_[k + 1][i] = kFree;
    }
  }
  held_count_[k] = count;
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::EliminateHeldStates(int k) {
  // x_{k+1,j} = d_j is E u + F x + f = 0; with the inputs' stationarity
  // H u + G x + g + E' lambda = 0, lambda = (E W)^-1 ((F + E K0) x + f + E
  // k0) and u = K0 x + k0 - W lambda, W = H^-1 E'_free (K0, k0 the
  // minimiser over the free inputs alone, held inputs in k0).
  // In fixed sizes: the equalities' rows first, the rest zero, and the
  // Schur complement E W padded with a unit diagonal.
  const QpStage<NX, NU>& s = stages_[k];
  const int m = held_count_[k];
  Eigen::Matrix<double, NX, NU> e = Eigen::Matrix<double, NX, NU>::Zero();
  StateMatrix f = StateMatrix::Zero();
  for (int r = 0; r < m; ++r) {
    e.row(r) = s.B.row(held_components_[k][r]);
    f.row(r) = s.A.row(held_components_[k][r]);
  }
  Eigen::Matrix<double, NX, NU> e_free = e;
  for (int i = 0; i < NU; ++i) {
    if (!std::isnan(fixed_[k][i])) e_free.col(i).setZero();
  }
  Eigen::Matrix<double, NU, NX>& w = held_direction_[k];
  if (m == 1) {
    // One equality (the common case: the height alone): a scalar Schur
    // complement, and the products over its row alone.
    w.setZero();
    w.col(0) = input_hessian_inverse_[k] * e_free.row(0).transpose();
    const double schur = e.row(0).dot(w.col(0));
    if (!(schur > 0.0) || !std::isfinite(schur)) return false;
    held_inverse_[k].setIdentity();
    held_inverse_[k](0, 0) = 1.0 / schur;
    held_multiplier_gain_[k].setZero();
    held_multiplier_gain_[k].row(0) = (f.row(0) + e.row(0) * gain_[k]) / schur;
    gain_[k] -= w.col(0) * held_multiplier_gain_[k].row(0);
    return gain_[k].allFinite();
  }
  w = input_hessian_inverse_[k] * e_free.transpose();
  StateMatrix schur = e * w;
  for (int r = m; r < NX; ++r) schur(r, r) = 1.0;
  if (!InvertSpdSmall(schur, &held_inverse_[k])) return false;
  // Dependent equalities as well: S_rr (S^-1)_rr >= 1 grows without bound
  // as a pivot cancels.
  for (int r = 0; r < m; ++r) {
    if (!(schur(r, r) * held_inverse_[k](r, r) < 1e12)) return false;
  }
  held_multiplier_gain_[k] = held_inverse_[k] * (f + e * gain_[k]);
  gain_[k] -= w * held_multiplier_gain_[k];
  return gain_[k].allFinite();
}

template <int NX, int NU>
typename StructuredQpSolver<NX, NU>::StateVector StructuredQpSolver<NX, NU>::HeldPenaltyCurvature(
    int k) const {
  StateVector curvature = StateVector::Zero();
  for (int i = 0; i < NX; ++i) {
    if (std::abs(held_state_[k][i]) == 2) curvature[i] = state_boxes_[k].soft_l2[i];
  }
  return curvature;
}

template <int NX, int NU>
typename StructuredQpSolver<NX, NU>::StateVector StructuredQpSolver<NX, NU>::HeldPenaltySlope(
    int k) const {
  // Beyond the upper bound b: l1 (x - b) + 1/2 l2 (x - b)^2, gradient
  // l2 x + l1 - l2 b; beyond the lower: l1 (b - x) + 1/2 l2 (b - x)^2,
  // gradient l2 x - l1 - l2 b.
  StateVector slope = StateVector::Zero();
  const Box<NX>& box = state_boxes_[k];
  for (int i = 0; i < NX; ++i) {
    if (held_state_[k][i] == kBeyondUpper) {
      slope[i] = box.soft_l1[i] - box.soft_l2[i] * box.upper[i];
    } else if (held_state_[k][i] == kBeyondLower) {
      slope[i] = -box.soft_l1[i] - box.soft_l2[i] * box.lower[i];
    }
  }
  return slope;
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
    p_[k] = lin_x[k] + transitions_[k].TransposeTimes(s.A, carried) + gain_[k].transpose() * g;
  }
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::BackwardPassHeld(const std::vector<StateVector>& offset,
                                                  int last_stale) {
  if (last_stale >= horizon_) {
    p_[horizon_] = terminal_q_;
    if (state_bounded_) p_[horizon_] += HeldPenaltySlope(horizon_);
  }
  for (int k = std::min(last_stale, horizon_ - 1); k >= 0; --k) {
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
    const int m = held_count_[k];
    if (m > 0) {
      // The held states' equalities: f + E k0, their multipliers' offset.
      StateVector residual = StateVector::Zero();
      for (int r = 0; r < m; ++r) {
        const int i = held_components_[k][r];
        const double bound =
            held_state_[k + 1][i] > 0 ? state_boxes_[k + 1].upper[i] : state_boxes_[k + 1].lower[i];
        residual[r] = offset[k][i] - bound + s.B.row(i).dot(feedforward_[k]);
      }
      held_multiplier_offset_[k] = held_inverse_[k] * residual;
      feedforward_[k] -= held_direction_[k] * held_multiplier_offset_[k];
    }
    StateVector q = k > 0 ? s.q : StateVector::Zero();
    if (state_bounded_ && k > 0) q += HeldPenaltySlope(k);
    // With some inputs held the feed-forward no longer cancels the gain's
    // term: p = q + A' carried + (B'PA)' k + K'(H k + g) in general, the
    // last term zero where the gain minimises over the free inputs (no
    // state held at this stage).
    p_[k] = q + transitions_[k].TransposeTimes(s.A, carried) +
            fixed_cross_[k].transpose() * feedforward_[k];
    if (m > 0) p_[k] += gain_[k].transpose() * (fixed_hessian_[k] * feedforward_[k] + g);
  }
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::Polish() {
  for (int k = 0; k < horizon_; ++k) {
    for (int i = 0; i < NU; ++i) fixed_[k][i] = HeldBound(k, i, input_barriers_[k].BindingSide(i));
    if (!state_bounded_) continue;
    for (int i = 0; i < NX; ++i) held_state_[k + 1][i] = IterateStateMode(k + 1, i);
  }
  return SolveActiveSet();
}

template <int NX, int NU>
int StructuredQpSolver<NX, NU>::IterateStateMode(int k, int i) const {
  const int side = state_barriers_[k].BindingSide(i);
  return state_barriers_[k].PassedSide(i) == side && side != 0 ? 2 * side : side;
}

template <int NX, int NU>
int StructuredQpSolver<NX, NU>::HeldStateMode(int k, int i, int mode) const {
  const Box<NX>& box = state_boxes_[k];
  if (mode == kFree || !std::isfinite(mode < 0 ? box.lower[i] : box.upper[i])) return kFree;
  const bool soft = box.soft_l1[i] > 0 || box.soft_l2[i] > 0;
  return soft ? mode : (mode > 0 ? kOnUpper : kOnLower);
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
    if (!state_bounded_) continue;
    for (int i = 0; i < NX; ++i) {
      state_active_set_[k + 1][i] = polished_ ? held_state_[k + 1][i] : IterateStateMode(k + 1, i);
    }
  }
  has_active_set_ = true;
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::ShiftActiveSet(int stages) {
  if (stages <= 0) return;
  // The saved iterates are looked up with the accumulated shift instead of
  // copied (RunInteriorPoint): shifting twice by one is shifting by two,
  // the last stages repeating the last.
  iterate_shift_ = std::min(iterate_shift_ + stages, horizon_);
  // The last stages keep their modes: they follow the horizon's end (the
  // terminal cost bends the plan there), not the time that passed.
  for (int k = 0; k < horizon_ - kEndAlignedStages; ++k) {
    active_set_[k] = active_set_[std::min(k + stages, horizon_ - 1)];
    state_active_set_[k + 1] = state_active_set_[std::min(k + 1 + stages, horizon_)];
  }
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::PrepareHeld(int last_stale) {
  if (!FactorizeHeld(last_stale)) return false;
  for (int k = 0; k < horizon_; ++k) res_dyn_[k] = stages_[k].b;
  BackwardPassHeld(res_dyn_, last_stale);
  return p_[0].allFinite();
}

template <int NX, int NU>
typename StructuredQpSolver<NX, NU>::HeldOutcome StructuredQpSolver<NX, NU>::SweepHeld() {
  // Into the Newton-step storage, so that a rejected set leaves the
  // interior point's iterate as it was; the held states' multipliers into
  // the costates (nu_{k+1} = P x + p + E' lambda: the equality on x_{k+1}
  // is stage k's, not part of the cost-to-go).
  ForwardSweep(res_dyn_, x_[0], &dx_, &du_, &dnu_);
  for (int k = 0; k < horizon_ && state_bounded_; ++k) {
    res_x_mod_[k + 1].setZero();  // the interior point's scratch, free now
    res_x_[k + 1].setZero();
    for (int r = 0; r < held_count_[k]; ++r) {
      const int i = held_components_[k][r];
      const double lambda =
          held_multiplier_gain_[k].row(r).dot(dx_[k]) + held_multiplier_offset_[k][r];
      dnu_[k + 1][i] += lambda;
      // The bound's multiplier: lambda on the upper, -lambda on the lower.
      if (held_state_[k + 1][i] > 0) {
        res_x_[k + 1][i] = lambda;
      } else {
        res_x_mod_[k + 1][i] = -lambda;
      }
    }
  }
  // Feasible, and the held bounds' multipliers (from stationarity) >= 0?
  // Where not, the set changes as a primal-dual active-set method's does:
  // a free variable beyond a bound is held on it, a held one with a
  // negative multiplier is freed, a soft bound's multiplier beyond its l1
  // passes it, a passed one the variable no longer exceeds is held on it.
  bool optimal = true;
  last_stale_ = -1;
  if (state_bounded_) MarkViolationPeaks();
  for (int k = 0; k < horizon_; ++k) {
    const QpStage<NX, NU>& s = stages_[k];
    const InputVector gradient = s.R * du_[k] + s.r + s.B.transpose() * dnu_[k + 1];
    InputVector lower = InputVector::Zero(), upper = InputVector::Zero();
    bool inputs_changed = false;
    for (int i = 0; i < NU; ++i) {
      if (!std::isfinite(du_[k][i])) return HeldOutcome::kFailed;
      const double scale = kHeldSlack * (1.0 + std::abs(du_[k][i]));
      double& held = fixed_[k][i];
      if (std::isnan(held)) {
        if (du_[k][i] < s.lower[i] - scale) held = s.lower[i];
        if (du_[k][i] > s.upper[i] + scale) held = s.upper[i];
        inputs_changed = inputs_changed || !std::isnan(held);
      } else if (held == s.lower[i]) {
        lower[i] = gradient[i];
      } else {
        upper[i] = -gradient[i];
      }
      if (lower[i] < 0.0 || upper[i] < 0.0) {
        held = std::numeric_limits<double>::quiet_NaN();
        inputs_changed = true;
      }
    }
    res_u_mod_[k] = lower;  // the interior point's scratch, free now
    res_u_[k] = upper;
    if (inputs_changed) {
      optimal = false;
      last_stale_ = std::max(last_stale_, k);
    }
    if (!dx_[k + 1].allFinite()) return HeldOutcome::kFailed;
    if (state_bounded_ && !CheckHeldStates(k + 1)) {
      optimal = false;
      last_stale_ = std::max(last_stale_, k + 1);
    }
  }
  if (!optimal) return HeldOutcome::kChanged;
  for (int k = 0; k < horizon_; ++k) {
    x_[k + 1] = dx_[k + 1];
    u_[k] = du_[k];
    nu_[k + 1] = dnu_[k + 1];
    input_barriers_[k].SetSolution(u_[k], res_u_mod_[k], res_u_[k]);
    if (state_bounded_) {
      state_barriers_[k + 1].SetSolution(x_[k + 1], res_x_mod_[k + 1], res_x_[k + 1]);
    }
  }
  return HeldOutcome::kOptimal;
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::MarkViolationPeaks() {
  for (int i = 0; i < NX; ++i) {
    int run_side = 0, peak = 0, run_start = 0;
    double worst = -1.0;
    // Node horizon_ + 1 ends the last run.
    for (int k = 1; k <= horizon_ + 1; ++k) {
      int side = 0;
      double past = 0.0;
      if (k <= horizon_) {
        violation_peak_[k][i] = 0;
        const double x = dx_[k][i];
        const double scale = kStateHeldTolerance * (1.0 + std::abs(x));
        const Box<NX>& box = state_boxes_[k];
        const double above = x - box.upper[i], below = box.lower[i] - x;
        if (held_state_[k][i] == kFree && std::max(above, below) > scale) {
          side = above > scale ? 1 : -1;
          past = std::max(above, below);
        }
      }
      if (side != run_side) {
        if (run_side != 0) {
          const int on_bound = run_side > 0 ? kOnUpper : kOnLower;
          int hold = peak;
          if (k <= horizon_ && held_state_[k][i] == on_bound) {
            hold = (peak + k) / 2;  // between the peak and the held node after the run
          } else if (run_start > 1 && held_state_[run_start - 1][i] == on_bound) {
            hold = (run_start + peak) / 2;  // between the held node before it and the peak
          }
          violation_peak_[hold][i] = run_side;
        }
        run_side = side;
        run_start = k;
        worst = -1.0;
      }
      if (side != 0 && past > worst) {
        worst = past;
        peak = k;
      }
    }
  }
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::CheckHeldStates(int k) {
  // x_k in dx_, the held bounds' multipliers in res_x_mod_ (lower) and
  // res_x_ (upper); a passed soft bound's multiplier l1 + l2 s is set here.
  const Box<NX>& box = state_boxes_[k];
  const StateVector& x = dx_[k];
  bool optimal = true;
  for (int i = 0; i < NX; ++i) {
    const double scale = kStateHeldTolerance * (1.0 + std::abs(x[i]));
    int& mode = held_state_[k][i];
    const int before = mode;
    const double l1 = box.soft_l1[i], l2 = box.soft_l2[i];
    const bool soft = l1 > 0 || l2 > 0;
    switch (mode) {
      case kFree:  // held where most past a bound of its run (MarkViolationPeaks)
        if (violation_peak_[k][i] < 0) mode = kOnLower;
        if (violation_peak_[k][i] > 0) mode = kOnUpper;
        break;
      case kOnLower:
      case kOnUpper: {
        const double multiplier = (mode > 0 ? res_x_ : res_x_mod_)[k][i];
        if (multiplier < 0.0) mode = kFree;
        if (soft && multiplier > l1) mode = 2 * mode;
        break;
      }
      case kBeyondLower:
      case kBeyondUpper: {
        const double passed = mode > 0 ? x[i] - box.upper[i] : box.lower[i] - x[i];
        (mode > 0 ? res_x_ : res_x_mod_)[k][i] = l1 + l2 * std::max(passed, 0.0);
        if (passed < -scale) mode = mode / 2;
        break;
      }
    }
    optimal = optimal && mode == before;
  }
  return optimal;
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::ContinueActiveSet(HeldOutcome outcome) {
  // A change costs the stages it refactorises plus a sweep (about a
  // quarter of a full recursion, in stages).
  const int sweep = std::max(horizon_ / 4, 1);
  int budget = options_.active_set_budget * (horizon_ + sweep);
  while (outcome == HeldOutcome::kChanged) {
    budget -= std::min(last_stale_, horizon_ - 1) + 1 + sweep;
    if (budget < 0) break;
    ++active_set_changes_;
    outcome = PrepareHeld(last_stale_) ? SweepHeld() : HeldOutcome::kFailed;
  }
  return outcome == HeldOutcome::kOptimal;
}

template <int NX, int NU>
bool StructuredQpSolver<NX, NU>::SolveActiveSet() {
  return PrepareHeld(horizon_) && ContinueActiveSet(SweepHeld());
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::HoldNothing() {
  for (int k = 0; k < horizon_; ++k) {
    fixed_[k].setConstant(std::numeric_limits<double>::quiet_NaN());
    held_state_[k + 1].setConstant(kFree);
  }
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
    if (!state_bounded_) continue;
    for (int i = 0; i < NX; ++i) {
      held_state_[k + 1][i] = HeldStateMode(k + 1, i, state_active_set_[k + 1][i]);
      any = any || held_state_[k + 1][i] != kFree;
    }
  }
  return any;
}

template <int NX, int NU>
void StructuredQpSolver<NX, NU>::ClassifyTransitions() {
  for (int k = 0; k < horizon_; ++k) transitions_[k].Classify(stages_[k].A);
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::Prepare() {
  // The barriers only where a remembered set is held (the unconstrained
  // preparation needs none).
  held_prepared_ = options_.warm_start && has_active_set_ && SetupBarriers() &&
                   num_inequalities_ > 0 && HoldRememberedActiveSet();
  if (held_prepared_) {
    ClassifyTransitions();
    held_prepared_ = PrepareHeld(horizon_);
  }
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
  active_set_changes_ = 0;
  const bool held_tried = held_prepared_;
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
    has_active_set_ = has_previous_iterate_ = false;
    return QpStatus::kSolved;
  }
  constraints_active_ = true;
  if (!SetupBarriers()) return QpStatus::kInfeasible;
  // A remembered set that did not settle has spent the budget; without
  // one the changes start from the empty set, at the solution just swept.
  if (options_.warm_start && !held_tried) {
    HoldNothing();
    if (SolveActiveSet()) return AcceptActiveSet();
  }
  return SolveInteriorPoint(x0);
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
    (*xs)[k + 1] = transitions_[k].Times(s.A, (*xs)[k]) + s.B * (*us)[k] + offset[k];
    (*costates)[k + 1] = P_[k + 1] * (*xs)[k + 1] + p_[k + 1];
  }
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::PrepareUnconstrained() {
  iterations_ = 1;
  ClassifyTransitions();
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
    const internal::StageTransition<NX>& a = transitions_[k];
    res_dyn_[k] = a.Times(s.A, x_[k]) + s.B * u_[k] + s.b - x_[k + 1];
    res_u_[k] = s.R * u_[k] + s.r + s.B.transpose() * nu_[k + 1];
    box_residual = std::max(box_residual, input_barriers_[k].AddResiduals(u_[k], &res_u_[k]));
    if (k > 0) res_x_[k] = s.Q * x_[k] + s.q + a.TransposeTimes(s.A, nu_[k + 1]) - nu_[k];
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
  state_bounded_ = false;
  for (int k = 0; k < horizon_; ++k) {
    Box<NU> input_box;
    input_box.lower = stages_[k].lower;
    input_box.upper = stages_[k].upper;
    if (!input_barriers_[k].Setup(input_box) ||
        !state_barriers_[k + 1].Setup(state_boxes_[k + 1])) {
      return false;
    }
    num_inequalities_ += input_barriers_[k].count() + state_barriers_[k + 1].count();
    state_bounded_ = state_bounded_ || state_barriers_[k + 1].count() > 0;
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
  active_set_changes_ = 0;
  if (!SetupBarriers()) return QpStatus::kInfeasible;
  if (num_inequalities_ == 0) return SolveUnconstrained(x0);
  ClassifyTransitions();
  if (options_.warm_start) {
    if (!HoldRememberedActiveSet()) HoldNothing();
    x_[0] = x0;
    if (SolveActiveSet()) return AcceptActiveSet();
  }
  return SolveInteriorPoint(x0);
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::SolveInteriorPoint(const StateVector& x0) {
  if (options_.warm_start && has_previous_iterate_) {
    const QpStatus status = RunInteriorPoint(x0, true);
    if (status == QpStatus::kSolved) return status;
  }
  return RunInteriorPoint(x0, false);
}

template <int NX, int NU>
QpStatus StructuredQpSolver<NX, NU>::RunInteriorPoint(const StateVector& x0, bool from_previous) {
  Initialize(x0);
  if (from_previous) {
    // The last solution's slacks and multipliers, at least 0.1 each: off
    // the boundary where that solution held a bound (slack 0) or left one
    // (multiplier 0). On the soft height bound's benchmark, Mehrotra's
    // steps then take 12 iterations instead of 20; a floor of 0.01 to 1
    // does as well.
    constexpr double kFloor = 0.1;
    for (int k = 0; k < horizon_; ++k) {
      input_barriers_[k].InitializeFrom(
          u_[k], previous_input_iterate_[std::min(k + iterate_shift_, horizon_ - 1)], kFloor);
      state_barriers_[k + 1].InitializeFrom(
          x_[k + 1], previous_state_iterate_[std::min(k + 1 + iterate_shift_, horizon_)], kFloor);
    }
  }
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
      for (int k = 0; k < horizon_; ++k) {
        input_barriers_[k].SaveIterate(&previous_input_iterate_[k]);
        state_barriers_[k + 1].SaveIterate(&previous_state_iterate_[k + 1]);
      }
      has_previous_iterate_ = true;
      iterate_shift_ = 0;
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
