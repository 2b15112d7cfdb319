#ifndef PROXIMA_CONTROL_INTERNAL_BOX_BARRIER_H_
#define PROXIMA_CONTROL_INTERNAL_BOX_BARRIER_H_

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace proxima {

/// A box lower <= v <= upper on one vector variable of a QP stage. A side
/// is hard unless it has a penalty: with soft_l1 or soft_l2 > 0 a violation
/// s >= 0 is allowed at a cost soft_l1 s + 1/2 soft_l2 s^2 (an exact penalty
/// once soft_l1 exceeds the bound's multiplier). Infinite bounds are absent.
template <int N>
struct Box {
  using Vector = Eigen::Matrix<double, N, 1>;
  Vector lower = Vector::Constant(-std::numeric_limits<double>::infinity());
  Vector upper = Vector::Constant(std::numeric_limits<double>::infinity());
  Vector soft_l1 = Vector::Zero();
  Vector soft_l2 = Vector::Zero();
};

/// The primal-dual interior-point quantities of a Box, condensed onto its
/// variable v. Per side (sign +1 for lower, -1 for upper) the constraint is
/// sign (v - bound) + s - t = 0 with slack t >= 0, multiplier lambda >= 0
/// (t lambda = mu), and for a soft side the violation s >= 0 with
/// multiplier kappa (s kappa = mu). Eliminating t, lambda, s and kappa from
/// the Newton system leaves a diagonal added to v's Hessian and a term added
/// to its gradient, so a Riccati recursion over the stages still solves it;
/// the eliminated steps are then recovered from the step in v. The start
/// may violate a hard bound (the primal residual is then carried).
template <int N>
class BoxBarrier {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  /// Reads the box; false if a lower bound exceeds its upper bound or a
  /// value is NaN or a penalty is negative.
  bool Setup(const Box<N>& box) {
    for (int i = 0; i < N; ++i) {
      if (std::isnan(box.lower[i]) || std::isnan(box.upper[i]) || box.lower[i] > box.upper[i] ||
          !(box.soft_l1[i] >= 0.0) || !(box.soft_l2[i] >= 0.0)) {
        return false;
      }
    }
    for (int side = 0; side < 2; ++side) {
      const Vector& bound = side == 0 ? box.lower : box.upper;
      Side& s = sides_[side];
      s.bound = bound;
      s.active = bound.array().isFinite().template cast<double>();
      s.soft = (s.active.array() > 0 && (box.soft_l1.array() > 0 || box.soft_l2.array() > 0))
                   .template cast<double>();
      s.l1 = box.soft_l1;
      s.l2 = box.soft_l2;
    }
    count_ = static_cast<int>(sides_[0].active.sum() + sides_[1].active.sum() +
                              sides_[0].soft.sum() + sides_[1].soft.sum());
    if (count_ == 0) Clear();
    return true;
  }

  /// Complementarity pairs (t lambda and s kappa); with none, every other
  /// method returns at once.
  int count() const { return count_; }

  /// Starts from v with unit slacks at least, unit multipliers, and soft
  /// violations that make the soft sides feasible.
  void Initialize(const Vector& v) {
    StartFrom(v, 1.0, [](int, int, double gap, double* s, double* kappa, double* lambda) {
      *s = std::max(1.0, 1.0 - gap);
      *kappa = *lambda = 1.0;
    });
  }

  /// Adds the multipliers' term -sign lambda to the stationarity residual
  /// of v and computes the box's own residuals at v; returns their largest
  /// magnitude (primal feasibility and the soft violations' stationarity).
  double AddResiduals(const Vector& v, Vector* stationarity) {
    double largest = 0.0;
    if (count_ == 0) return largest;
    for (int side = 0; side < 2; ++side) {
      Side& s = sides_[side];
      for (int i = 0; i < N; ++i) {
        if (s.active[i] == 0) continue;
        (*stationarity)[i] -= Sign(side) * s.lambda[i];
        s.r_primal[i] = Sign(side) * (v[i] - s.bound[i]) + s.s[i] - s.t[i];
        s.r_soft[i] = s.soft[i] > 0 ? s.l1[i] + s.l2[i] * s.s[i] - s.lambda[i] - s.kappa[i] : 0.0;
        largest = std::max({largest, std::abs(s.r_primal[i]), std::abs(s.r_soft[i])});
      }
    }
    return largest;
  }

  /// Sum of t lambda + s kappa after a step of length alpha along the
  /// current steps.
  double Complementarity(double alpha) const {
    double sum = 0.0;
    if (count_ == 0) return sum;
    for (const Side& s : sides_) {
      for (int i = 0; i < N; ++i) {
        if (s.active[i] == 0) continue;
        sum += (s.t[i] + alpha * s.dt[i]) * (s.lambda[i] + alpha * s.dlambda[i]);
        if (s.soft[i] > 0) sum += (s.s[i] + alpha * s.ds[i]) * (s.kappa[i] + alpha * s.dkappa[i]);
      }
    }
    return sum;
  }

  /// Adds the condensed barrier's diagonal to v's Hessian (it does not
  /// depend on the centring target).
  void AddHessianDiagonal(Vector* diagonal) const {
    if (count_ == 0) return;
    for (const Side& s : sides_) {
      for (int i = 0; i < N; ++i) {
        if (s.active[i] == 0) continue;
        const double d = SlackRatio(s, i);
        if (s.soft[i] > 0) {
          const double own = ViolationCurvature(s, i);
          (*diagonal)[i] += d * own / (d + own);
        } else {
          (*diagonal)[i] += d;
        }
      }
    }
  }

  /// Adds the condensed term to v's gradient for the centring target
  /// sigma_mu, with Mehrotra's second-order term from the current steps if
  /// `corrector`.
  void AddGradient(double sigma_mu, bool corrector, Vector* gradient) {
    if (count_ == 0) return;
    for (int side = 0; side < 2; ++side) {
      Side& s = sides_[side];
      for (int i = 0; i < N; ++i) {
        if (s.active[i] == 0) continue;
        s.r_comp[i] = s.t[i] * s.lambda[i] - sigma_mu + (corrector ? s.dt[i] * s.dlambda[i] : 0.0);
        const double d = SlackRatio(s, i);
        double term = s.r_comp[i] / s.t[i] + d * s.r_primal[i];
        if (s.soft[i] > 0) {
          s.r_comp_soft[i] =
              s.s[i] * s.kappa[i] - sigma_mu + (corrector ? s.ds[i] * s.dkappa[i] : 0.0);
          const double own = ViolationCurvature(s, i);
          s.soft_rhs[i] =
              -s.r_soft[i] - s.r_comp[i] / s.t[i] - d * s.r_primal[i] - s.r_comp_soft[i] / s.s[i];
          term += d * s.soft_rhs[i] / (d + own);
        }
        (*gradient)[i] += Sign(side) * term;
      }
    }
  }

  /// The eliminated steps from the step dv of the variable.
  void RecoverSteps(const Vector& dv) {
    if (count_ == 0) return;
    for (int side = 0; side < 2; ++side) {
      Side& s = sides_[side];
      for (int i = 0; i < N; ++i) {
        if (s.active[i] == 0) {
          s.dt[i] = s.dlambda[i] = s.ds[i] = s.dkappa[i] = 0.0;
          continue;
        }
        const double d = SlackRatio(s, i);
        const double sdv = Sign(side) * dv[i];
        s.ds[i] = 0.0;
        if (s.soft[i] > 0) {
          const double own = ViolationCurvature(s, i);
          s.ds[i] = (s.soft_rhs[i] - d * sdv) / (d + own);
          s.dkappa[i] = -(s.r_comp_soft[i] + s.kappa[i] * s.ds[i]) / s.s[i];
        }
        s.dt[i] = sdv + s.ds[i] + s.r_primal[i];
        s.dlambda[i] = -(s.r_comp[i] + s.lambda[i] * s.dt[i]) / s.t[i];
      }
    }
  }

  /// The largest alpha <= limit that keeps t, lambda, s, kappa >= 0.
  double StepLength(double limit) const {
    double alpha = limit;
    if (count_ == 0) return alpha;
    auto bound = [&alpha](double value, double step) {
      if (step < 0.0) alpha = std::min(alpha, -value / step);
    };
    for (const Side& s : sides_) {
      for (int i = 0; i < N; ++i) {
        if (s.active[i] == 0) continue;
        bound(s.t[i], s.dt[i]);
        bound(s.lambda[i], s.dlambda[i]);
        if (s.soft[i] > 0) {
          bound(s.s[i], s.ds[i]);
          bound(s.kappa[i], s.dkappa[i]);
        }
      }
    }
    return alpha;
  }

  void Step(double alpha) {
    last_alpha_ = alpha;
    if (count_ == 0) return;
    for (Side& s : sides_) {
      s.t += alpha * s.dt;
      s.lambda += alpha * s.dlambda;
      s.s += alpha * s.ds;
      s.kappa += alpha * s.dkappa;
    }
  }

  /// Zero multipliers and violations (the unconstrained solution's).
  void Clear() {
    last_alpha_ = 0.0;
    for (Side& s : sides_) {
      s.lambda.setZero();
      s.s.setZero();
    }
  }

  /// The side of component i that the iterate treats as binding: -1 the
  /// lower, +1 the upper, 0 neither. A side binds when its multiplier, not
  /// its slack, tends to a positive limit (Outlasts).
  int BindingSide(int i) const {
    for (int side = 0; side < 2; ++side) {
      const Side& s = sides_[side];
      if (s.active[i] > 0 && Outlasts(s.lambda[i], s.dlambda[i], s.t[i], s.dt[i])) {
        return side == 0 ? -1 : 1;
      }
    }
    return 0;
  }

  /// The soft side of component i that the iterate treats as passed (its
  /// violation, not the violation's multiplier, tends to a positive limit):
  /// -1 the lower, +1 the upper, 0 neither.
  int PassedSide(int i) const {
    for (int side = 0; side < 2; ++side) {
      const Side& s = sides_[side];
      if (s.soft[i] > 0 && Outlasts(s.s[i], s.ds[i], s.kappa[i], s.dkappa[i])) {
        return side == 0 ? -1 : 1;
      }
    }
    return 0;
  }

  /// Takes an exact solution v with its bounds' multipliers; a soft side's
  /// violation, the slacks and the violations' multipliers follow from v.
  /// A soft side is violated only where its multiplier has reached l1 (the
  /// violation priced): where a free v grazes past the bound within the
  /// solver's primal tolerance the violation is zero and the slack that
  /// small amount negative.
  void SetSolution(const Vector& v, const Vector& lower_multiplier,
                   const Vector& upper_multiplier) {
    last_alpha_ = 0.0;  // no step led here
    if (count_ == 0) return;
    for (int side = 0; side < 2; ++side) {
      Side& s = sides_[side];
      const Vector& lambda = side == 0 ? lower_multiplier : upper_multiplier;
      for (int i = 0; i < N; ++i) {
        if (s.active[i] == 0) continue;
        const double gap = Sign(side) * (v[i] - s.bound[i]);
        s.s[i] = s.soft[i] > 0 && lambda[i] >= s.l1[i] ? std::max(0.0, -gap) : 0.0;
        s.t[i] = gap + s.s[i];
        s.lambda[i] = lambda[i];
        s.kappa[i] = s.soft[i] > 0 ? s.l1[i] + s.l2[i] * s.s[i] - lambda[i] : 0.0;
      }
    }
  }

  /// The slacks, multipliers and violations of an iterate, to start a
  /// later solve from (InitializeFrom).
  struct Iterate {
    Vector t[2], lambda[2], s[2], kappa[2];
  };
  void SaveIterate(Iterate* iterate) const {
    for (int side = 0; side < 2; ++side) {
      iterate->t[side] = sides_[side].t;
      iterate->lambda[side] = sides_[side].lambda;
      iterate->s[side] = sides_[side].s;
      iterate->kappa[side] = sides_[side].kappa;
    }
  }

  /// Starts from v with an earlier iterate's multipliers and violations,
  /// each at least `floor` (strictly inside, off the boundary the earlier
  /// solution may sit on), and the slacks that v leaves, at least `floor`
  /// too (the primal residual carries the rest).
  void InitializeFrom(const Vector& v, const Iterate& previous, double floor) {
    StartFrom(
        v, floor,
        [&previous, floor](int side, int i, double, double* s, double* kappa, double* lambda) {
          *s = std::max(previous.s[side][i], floor);
          *kappa = std::max(previous.kappa[side][i], floor);
          *lambda = std::max(previous.lambda[side][i], floor);
        });
  }

  /// Multiplier of the lower (side 0) or upper (side 1) bound.
  const Vector& multiplier(int side) const { return sides_[side].lambda; }
  /// Violation of a soft lower (0) or upper (1) bound, zero for hard ones.
  const Vector& violation(int side) const { return sides_[side].s; }

 private:
  static double Sign(int side) { return side == 0 ? 1.0 : -1.0; }

  // A start: per bounded component, start(side, i, gap, &s, &kappa,
  // &lambda) gives the violation, its multiplier (both zero on a hard side)
  // and the bound's multiplier; the slack is gap + s, at least `floor`.
  template <class Start>
  void StartFrom(const Vector& v, double floor, Start start) {
    last_alpha_ = 0.0;
    if (count_ == 0) return;
    for (int side = 0; side < 2; ++side) {
      Side& s = sides_[side];
      for (int i = 0; i < N; ++i) {
        if (s.active[i] == 0) {
          s.t[i] = s.lambda[i] = s.s[i] = s.kappa[i] = 0.0;
          continue;
        }
        const double gap = Sign(side) * (v[i] - s.bound[i]);
        start(side, i, gap, &s.s[i], &s.kappa[i], &s.lambda[i]);
        if (s.soft[i] == 0) s.s[i] = s.kappa[i] = 0.0;
        s.t[i] = std::max(gap + s.s[i], floor);
      }
    }
  }

  struct Side {
    Vector bound = Vector::Zero(), active = Vector::Zero(), soft = Vector::Zero();
    Vector l1 = Vector::Zero(), l2 = Vector::Zero();
    Vector t = Vector::Zero(), lambda = Vector::Zero(), s = Vector::Zero(), kappa = Vector::Zero();
    Vector dt = Vector::Zero(), dlambda = Vector::Zero(), ds = Vector::Zero(),
           dkappa = Vector::Zero();
    Vector r_primal = Vector::Zero(), r_soft = Vector::Zero(), r_comp = Vector::Zero(),
           r_comp_soft = Vector::Zero(), soft_rhs = Vector::Zero();
  };
  // Of a complementary pair a b -> 0 (a and b positive, da and db the last
  // steps), whether a is the one tending to a positive limit. After a long
  // step, by their ratios to their values before it: the vanishing one's
  // tends to 0, the other's to 1, whatever the two's units. Comparing a
  // with b instead calls a bound binding wherever its slack is below
  // sqrt(mu): on a height approaching a soft bound (slacks 1e-5 m, mu
  // 4e-10) the polish then held seven nodes too many and failed, where the
  // ratios name the nodes of the exact solution (the proximity loop's
  // polished interior-point steps 86 -> 486 of about 1,000).
  bool Outlasts(double a, double da, double b, double db) const {
    if (last_alpha_ < kIndicatorStep) return a > b;
    return a * (b - last_alpha_ * db) > b * (a - last_alpha_ * da);
  }
  // The shortest last step whose ratios Outlasts reads: a short one leaves
  // both ratios near 1.
  static constexpr double kIndicatorStep = 0.5;
  // lambda / t: the barrier's curvature on the constraint.
  static double SlackRatio(const Side& s, int i) { return s.lambda[i] / s.t[i]; }
  // l2 + kappa / s: a soft violation's own curvature (penalty and barrier).
  static double ViolationCurvature(const Side& s, int i) { return s.l2[i] + s.kappa[i] / s.s[i]; }

  Side sides_[2];
  int count_ = 0;
  double last_alpha_ = 0.0;  // the last Step's length (0 after a start)
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_INTERNAL_BOX_BARRIER_H_
