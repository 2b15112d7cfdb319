#ifndef PROXIMA_MODELS_INTEGRATORS_H_
#define PROXIMA_MODELS_INTEGRATORS_H_

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include <Eigen/Dense>

#include "proxima/models/accelerometer_model.h"
#include "proxima/models/autodiff.h"
#include "proxima/models/integrator_options.h"
#include "proxima/models/small_solve.h"
#include "proxima/models/translational_model.h"

namespace proxima {

/// Models may declare `static constexpr bool kLinearInState = true` when
/// xdot = f(x, u, p) is affine in x for fixed u and p: GL4's stage equations
/// are then linear, and one Newton step solves them exactly.
template <class Model, class = void>
struct IsLinearInState : std::false_type {};
template <class Model>
struct IsLinearInState<Model, std::void_t<decltype(Model::kLinearInState)>>
    : std::bool_constant<Model::kLinearInState> {};

/// Models linear in the state may also declare `bool
/// StateJacobianFreeOfInput(const double* p) const`: true where df/dx at the
/// parameters p depends on neither the state nor the input. GL4's
/// sensitivities then take one model evaluation per interval.
template <class Model, class = void>
struct DeclaresStateJacobianFreeOfInput : std::false_type {};
template <class Model>
struct DeclaresStateJacobianFreeOfInput<
    Model, std::void_t<decltype(std::declval<const Model&>().StateJacobianFreeOfInput(
               static_cast<const double*>(nullptr)))>> : std::true_type {};
template <class Model>
bool StateJacobianFreeOfInput(const Model& model, const double* p) {
  if constexpr (DeclaresStateJacobianFreeOfInput<Model>::value) {
    return model.StateJacobianFreeOfInput(p);
  } else {
    return false;
  }
}

/// Models linear in the state whose state Jacobian turns with the input may
/// declare `template <typename T> void StateFrame(const T* u, T* rotation)
/// const`: a rotation Q(u) (3 x 3, row-major, frame to world) such that,
/// with every 3-vector of the state (kNumStates a multiple of 3) taken into
/// the frame, the state Jacobian there, T^T J(u) T with T = I kron Q,
/// depends on the parameters alone: a drag diagonal in the body axes.
/// GL4's interval matrices are then shared in the frame and rotated per
/// interval (GaussLegendre4::IntervalCache).
template <class Model, class = void>
struct DeclaresStateFrame : std::false_type {};
template <class Model>
struct DeclaresStateFrame<Model,
                          std::void_t<decltype(std::declval<const Model&>().StateFrame(
                              static_cast<const double*>(nullptr), static_cast<double*>(nullptr)))>>
    : std::true_type {};

/// Copies a step's result out; false (and nothing copied) if it is not finite.
template <int N, typename T>
bool CopyIfFinite(const T* from, T* to) {
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(ScalarPart(from[i]))) return false;
  }
  std::copy(from, from + N, to);
  return true;
}

/// Classic explicit Runge-Kutta of order 4 over a model functor.
///
/// Step() is templated on the scalar, so Jets pass straight through it.
template <class Model>
class ExplicitRk4 {
 public:
  static constexpr int kNumStates = Model::kNumStates;

  explicit ExplicitRk4(Model model = Model(), IntegratorOptions options = {})
      : model_(model), options_(options) {}

  /// x_next = F(x, u, p) over an interval of dt seconds. Returns false if a
  /// model evaluation fails or the result is not finite.
  template <typename T>
  bool Step(const T* x, const T* u, const T* p, double dt, T* x_next) const {
    constexpr int n = kNumStates;
    const T h = T(dt / options_.steps_per_interval);
    T xs[n], stage[n], k1[n], k2[n], k3[n], k4[n];
    for (int i = 0; i < n; ++i) xs[i] = x[i];
    for (int s = 0; s < options_.steps_per_interval; ++s) {
      if (!model_(xs, u, p, k1)) return false;
      for (int i = 0; i < n; ++i) stage[i] = xs[i] + 0.5 * h * k1[i];
      if (!model_(stage, u, p, k2)) return false;
      for (int i = 0; i < n; ++i) stage[i] = xs[i] + 0.5 * h * k2[i];
      if (!model_(stage, u, p, k3)) return false;
      for (int i = 0; i < n; ++i) stage[i] = xs[i] + h * k3[i];
      if (!model_(stage, u, p, k4)) return false;
      for (int i = 0; i < n; ++i) {
        xs[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      }
    }
    return CopyIfFinite<n>(xs, x_next);
  }

  const Model& model() const { return model_; }
  const IntegratorOptions& options() const { return options_; }

 private:
  Model model_;
  IntegratorOptions options_;
};

/// Implicit Gauss-Legendre collocation of order 4 (two stages).
///
/// The stage equations K = f(x + h A K) are solved by Newton's method in
/// double precision. For a Jet scalar the derivatives are not pushed through
/// the Newton iterations: one final Newton step is taken in the Jet type from
/// the converged stages, which by the implicit function theorem gives exactly
/// dK/d(x, u, p) = -(dG/dK)^-1 dG/d(x, u, p) (as ACADO's integrators do),
/// with the factorisation of dG/dK that Newton already has. For models that
/// declare kLinearInState the stage equations are linear: they are solved
/// directly from one Jacobian evaluation, and the factorisation serves every
/// step of the interval. Jets of Jets are not supported.
template <class Model>
class GaussLegendre4 {
 public:
  static constexpr int kNumStates = Model::kNumStates;

  /// What the intervals of a trajectory share, for models whose state
  /// Jacobian depends on the parameters alone (StateJacobianFreeOfInput):
  /// over an interval x_next = x + C f(x, u) and dx_next/dx = Phi^S, where
  /// Phi = I + h D^-1 J is one step's transition and C = h (I + Phi + ... +
  /// Phi^(S-1)) D^-1, both fixed by dt and p. For a model whose Jacobian
  /// does so only in its StateFrame, C and Phi^S are the frame's, T^T C T
  /// and T^T Phi^S T: matrix functions of J, they rotate with it. A caller
  /// that linearises many intervals passes one to LinearizeStateInput (one
  /// per thread); it is recomputed whenever dt or p differ from the ones it
  /// holds.
  struct IntervalCache {
    bool valid = false;
    double dt = 0.0;
    Eigen::Matrix<double, Model::kNumParameters, 1> parameters;
    Eigen::Matrix<double, kNumStates, kNumStates> weight;      ///< C
    Eigen::Matrix<double, kNumStates, kNumStates> transition;  ///< Phi^S
    bool Holds(const double* p, double interval) const {
      return valid && interval == dt && parameters == Eigen::Map<const decltype(parameters)>(p);
    }
  };

  explicit GaussLegendre4(Model model = Model(), IntegratorOptions options = {})
      : model_(model), options_(options) {}

  /// x_next = F(x, u, p) over an interval of dt seconds. Returns false if a
  /// model evaluation fails, Newton does not converge within the options'
  /// limit, or the result is not finite.
  template <typename T>
  bool Step(const T* x, const T* u, const T* p, double dt, T* x_next) const {
    if constexpr (IsLinearInState<Model>::value && std::is_same_v<T, double>) {
      return StepShared(x, u, p, dt, x_next, nullptr);
    }
    constexpr int n = kNumStates;
    const double h = dt / options_.steps_per_interval;
    double u0[Model::kNumInputs], p0[Model::kNumParameters];
    for (int i = 0; i < Model::kNumInputs; ++i) u0[i] = ScalarPart(u[i]);
    for (int i = 0; i < Model::kNumParameters; ++i) p0[i] = ScalarPart(p[i]);
    T xs[n];
    for (int i = 0; i < n; ++i) xs[i] = x[i];
    // For a model linear in the state, dG/dK depends on (u, p, h) only: its
    // inverse, computed once, serves every step of the interval.
    StageLu lu;           // dG/dK of a nonlinear model at the converged stages
    StageMatrix inverse;  // (dG/dK)^-1: linear models, or Jets of nonlinear ones
    bool factorised = false;
    for (int s = 0; s < options_.steps_per_interval; ++s) {
      double x0[n];
      for (int i = 0; i < n; ++i) x0[i] = ScalarPart(xs[i]);
      StageVector k;
      if constexpr (IsLinearInState<Model>::value) {
        if (factorised) {
          if (!LinearStages(x0, u0, p0, inverse, &k)) return false;
        } else {
          Eigen::Matrix<double, n, n> jac;
          if (!InvertLinearStages(x0, u0, p0, h, &k, &inverse, &jac)) return false;
        }
      } else if (!SolveStages(x0, u0, p0, h, &k, &lu)) {
        return false;
      }
      T kt[2 * n];
      if constexpr (std::is_same_v<T, double>) {
        for (int i = 0; i < 2 * n; ++i) kt[i] = k[i];
      } else {
        // An explicit inverse applied by small fixed-size products is
        // cheaper here than triangular solves with many right-hand sides.
        if (!IsLinearInState<Model>::value) inverse = lu.inverse();
        if (!ImplicitFunctionStep(xs, u, p, h, k, inverse, kt)) return false;
      }
      factorised = true;
      for (int i = 0; i < n; ++i) xs[i] += h * 0.5 * (kt[i] + kt[n + i]);
    }
    return CopyIfFinite<n>(xs, x_next);
  }

  /// x_next = x + C f(x, u) for a model linear in the state, C from
  /// `cache` (filled if it holds another (dt, p)) where the state Jacobian
  /// depends on p alone, or does in the model's StateFrame (then rotated by
  /// the interval's T(u)); without a cache, the steps are taken one by one.
  bool StepShared(const double* x, const double* u, const double* p, double dt, double* x_next,
                  IntervalCache* cache) const {
    static_assert(IsLinearInState<Model>::value, "for models linear in the state");
    if (cache != nullptr && StateJacobianFreeOfInput(model_, p)) {
      StateVector f;
      if (!Ready(x, u, p, dt, cache) || !model_(x, u, p, f.data())) return false;
      const StateVector next =
          Eigen::Map<const StateVector>(x) + TimesNonzeroRows(cache->weight, f);
      return CopyIfFinite<kNumStates>(next.data(), x_next);
    }
    if constexpr (DeclaresStateFrame<Model>::value) {
      if (cache != nullptr) return StepInFrame(x, u, p, dt, x_next, cache);
    }
    return StepUncached(x, u, p, dt, x_next);
  }

  /// For a model linear in the state: x_next = F(x, u, p) and its
  /// Jacobians with respect to x and u, without Jets over the state. Where
  /// the state Jacobian depends on p alone: x_next = x + C f(x, u),
  /// dx_next/dx = Phi^S and dx_next/du = C f_u, with C and Phi^S from
  /// `cache` (IntervalCache; without one, computed for this interval alone):
  /// one model evaluation with Jets over u. Where it depends on p alone in
  /// the model's StateFrame, with a cache: the same in the frame, rotated
  /// by the interval's T(u) (LinearizeInFrame). Otherwise each step's transition
  /// is x+ = x + (h/2) [I I] K with dK/dx = M^-1 [J; J] and dK/du =
  /// M^-1 [f_u(X_1); f_u(X_2)], M = dG/dK, and since M and J do not depend
  /// on x, one factorisation and one transition matrix serve every step of
  /// the interval. What Linearize() uses for such models.
  bool LinearizeStateInput(const double* x, const double* u, const double* p, double dt,
                           double* x_next,
                           Eigen::Matrix<double, kNumStates, kNumStates>* state_jacobian,
                           Eigen::Matrix<double, kNumStates, Model::kNumInputs>* input_jacobian,
                           IntervalCache* cache = nullptr) const {
    static_assert(IsLinearInState<Model>::value, "for models linear in the state");
    constexpr int n = kNumStates, nu = Model::kNumInputs;
    if (StateJacobianFreeOfInput(model_, p)) {
      IntervalCache local;  // without a cache, C and Phi^S for this interval alone
      IntervalCache* interval = cache != nullptr ? cache : &local;
      Eigen::Matrix<double, n, 1> f;
      Eigen::Matrix<double, n, nu> fu;
      if (!Ready(x, u, p, dt, interval) ||
          !EvaluateWithJacobian<1>(model_, x, u, p, f.data(), &fu)) {
        return false;
      }
      // Coefficient-based products: at these sizes Eigen's GEMM and GEMV
      // cost more than the arithmetic.
      const Eigen::Matrix<double, n, 1> next =
          Eigen::Map<const Eigen::Matrix<double, n, 1>>(x) + TimesNonzeroRows(interval->weight, f);
      *state_jacobian = interval->transition;
      *input_jacobian = TimesNonzeroRows(interval->weight, fu);
      return CopyIfFinite<n>(next.data(), x_next);
    }
    if constexpr (DeclaresStateFrame<Model>::value) {
      if (cache != nullptr) {
        return LinearizeInFrame(x, u, p, dt, x_next, state_jacobian, input_jacobian, cache);
      }
    }
    // One interval alone: cheaper than filling a cache.
    using StateMatrix = Eigen::Matrix<double, n, n>;
    // M^-1's blocks are polynomials in J over D (InvertLinearStages), and
    // the two commute: with r = a21 - a11 = a22 - a12, the stages are K_1,2
    // = D^-1 (I -+ r h J) f(x), (h/2) [I I] M^-1 = (h/2) [(I + r h J) D^-1,
    // (I - r h J) D^-1], so a step's transition is Phi = I + h D^-1 J and
    // its input Jacobian (h/2) D^-1 (f_u(X_1) + f_u(X_2) + r h J (f_u(X_1)
    // - f_u(X_2))): solves with D's one factorisation instead of forming
    // the 2n x 2n inverse.
    const double h = dt / options_.steps_per_interval;
    const double r = A(1, 0) - A(0, 0);
    StateVector f;
    StateMatrix jac;  // constant in the state
    if (!EvaluateWithStateJacobian(model_, x, u, p, f.data(), &jac)) return false;
    const StateMatrix hj = h * jac;
    SmallLu<n> d;
    if (!d.Compute(ReducedStageMatrix(hj))) return false;
    StateMatrix phi = hj;
    d.SolveInPlace(&phi);
    phi += StateMatrix::Identity();
    StateVector xs = Eigen::Map<const StateVector>(x);
    for (int s = 0; s < options_.steps_per_interval; ++s) {
      if (s > 0 && !model_(xs.data(), u, p, f.data())) return false;
      const StateVector skew = r * hj.lazyProduct(f);
      Eigen::Matrix<double, n, 2> stages;
      stages << f - skew, f + skew;
      d.SolveInPlace(&stages);
      const StageVector k = Eigen::Map<const StageVector>(stages.data());
      Eigen::Matrix<double, n, nu> fu[2];
      for (int i = 0; i < 2; ++i) {
        double stage[n], f_stage[n];
        StageState(xs.data(), k, h, i, stage);
        if (!EvaluateWithJacobian<1>(model_, stage, u, p, f_stage, &fu[i])) return false;
      }
      Eigen::Matrix<double, n, nu> gamma = fu[0] + fu[1] + r * hj.lazyProduct(fu[0] - fu[1]);
      d.SolveInPlace(&gamma);
      if (s == 0) {
        *state_jacobian = phi;
        *input_jacobian = 0.5 * h * gamma;
      } else {
        *state_jacobian = phi.lazyProduct(*state_jacobian).eval();
        *input_jacobian = (phi.lazyProduct(*input_jacobian) + 0.5 * h * gamma).eval();
      }
      xs += 0.5 * h * (stages.col(0) + stages.col(1));
    }
    return CopyIfFinite<n>(xs.data(), x_next);
  }

  const Model& model() const { return model_; }
  const IntegratorOptions& options() const { return options_; }

 private:
  static constexpr int n_ = Model::kNumStates;
  using StageVector = Eigen::Matrix<double, 2 * n_, 1>;
  using StageMatrix = Eigen::Matrix<double, 2 * n_, 2 * n_>;
  using StageLu = Eigen::PartialPivLU<StageMatrix>;

  // The derivative vector type of a Jet (its size fixes the solve's width).
  template <typename J>
  static auto ScalarDerivatives(const J& jet) -> decltype(jet.v);

  // W B over the rows of B that are not zero: a model's derivative and
  // input Jacobian have zero rows (a random-walk force's, the positions'
  // in u), a third to two thirds of the product.
  template <int M>
  static Eigen::Matrix<double, n_, M> TimesNonzeroRows(const Eigen::Matrix<double, n_, n_>& w,
                                                       const Eigen::Matrix<double, n_, M>& b) {
    Eigen::Matrix<double, n_, M> product = Eigen::Matrix<double, n_, M>::Zero();
    for (int k = 0; k < n_; ++k) {
      if ((b.row(k).array() == 0.0).all()) continue;
      product.noalias() += w.col(k) * b.row(k);
    }
    return product;
  }

  // Butcher tableau of the two-stage Gauss-Legendre method.
  static double A(int i, int j) {
    static const double r = std::sqrt(3.0) / 6.0;
    static const double a[2][2] = {{0.25, 0.25 - r}, {0.25 + r, 0.25}};
    return a[i][j];
  }

  // Stage states X_i = x + h sum_j A(i, j) K_j.
  template <typename T, typename K>
  static void StageState(const T* x, const K& k, double h, int i, T* out) {
    for (int r = 0; r < n_; ++r) {
      out[r] = x[r] + h * (A(i, 0) * k[r] + A(i, 1) * k[n_ + r]);
    }
  }

  // D = I - h tr(A) J + h^2 det(A) J^2 from h J, for a model linear in the
  // state: dG/dK = I - h (A kron J) is invertible exactly when D is.
  static Eigen::Matrix<double, n_, n_> ReducedStageMatrix(const Eigen::Matrix<double, n_, n_>& hj) {
    const double trace = A(0, 0) + A(1, 1);
    const double det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
    return Eigen::Matrix<double, n_, n_>::Identity() - trace * hj + det * hj.lazyProduct(hj);
  }

  // Whether `cache` holds the C and Phi^S of (dt, p), filling it at
  // (x, u) if it holds another's. False if the model fails.
  bool Ready(const double* x, const double* u, const double* p, double dt,
             IntervalCache* cache) const {
    return cache->Holds(p, dt) || FillIntervalCache(x, u, p, dt, cache);
  }

  using Rotation = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  using StateVector = Eigen::Matrix<double, n_, 1>;

  // The model's StateFrame at u (for models that declare one).
  Rotation FrameOf(const double* u) const {
    Rotation q;
    model_.StateFrame(u, q.data());
    return q;
  }

  // T B, T = I kron q: each 3-vector of the state in B's columns rotated
  // by q (with the frame's rotation, back to the world; with its
  // transpose, into the frame).
  template <int M>
  static Eigen::Matrix<double, n_, M> Rotated(const Rotation& q,
                                              const Eigen::Matrix<double, n_, M>& b) {
    static_assert(n_ % 3 == 0, "a StateFrame rotates a state of 3-vectors");
    Eigen::Matrix<double, n_, M> out;
    for (int i = 0; i < n_; i += 3) out.template middleRows<3>(i) = q * b.template middleRows<3>(i);
    return out;
  }

  // T M T^T, T = I kron q, block by block: with q the frame's rotation, a
  // matrix of the frame in the world; with its transpose, one of the world
  // in the frame. A block that is a multiple of I (zero included) is the
  // same in every frame: kept exactly, so that the Jacobians keep their
  // zeros (the estimator's normal equations skip them).
  static Eigen::Matrix<double, n_, n_> Conjugated(const Rotation& q,
                                                  const Eigen::Matrix<double, n_, n_>& m) {
    Eigen::Matrix<double, n_, n_> out;
    for (int i = 0; i < n_; i += 3) {
      for (int j = 0; j < n_; j += 3) {
        const Eigen::Matrix3d block = m.template block<3, 3>(i, j);
        const bool scalar =
            ((block - block(0, 0) * Eigen::Matrix3d::Identity()).array() == 0.0).all();
        out.template block<3, 3>(i, j) = scalar ? block : (q * block * q.transpose()).eval();
      }
    }
    return out;
  }

  // x_next = x + T C T^T f(x, u) with the frame's C from `cache`.
  bool StepInFrame(const double* x, const double* u, const double* p, double dt, double* x_next,
                   IntervalCache* cache) const {
    if (!Ready(x, u, p, dt, cache)) return false;
    StateVector f;
    if (!model_(x, u, p, f.data())) return false;
    const Rotation q = FrameOf(u);
    const StateVector next = Eigen::Map<const StateVector>(x) +
                             Rotated(q, TimesNonzeroRows(cache->weight, Rotated(q.transpose(), f)));
    return CopyIfFinite<n_>(next.data(), x_next);
  }

  // LinearizeStateInput with the frame's C and Phi^S from `cache`: x_next =
  // x + T(u) C T(u)^T f(x, u), with Jets over u through f and the rotation
  // (C is fixed by dt and p), and dx_next/dx = T Phi^S T^T.
  bool LinearizeInFrame(const double* x, const double* u, const double* p, double dt,
                        double* x_next, Eigen::Matrix<double, n_, n_>* state_jacobian,
                        Eigen::Matrix<double, n_, Model::kNumInputs>* input_jacobian,
                        IntervalCache* cache) const {
    constexpr int nu = Model::kNumInputs;
    if (!Ready(x, u, p, dt, cache)) return false;
    using Jet = ceres::Jet<double, nu>;
    Jet xj[n_], uj[nu], pj[Model::kNumParameters], f[n_], q[9];
    for (int i = 0; i < n_; ++i) xj[i] = Jet(x[i]);
    for (int i = 0; i < nu; ++i) uj[i] = Jet(u[i], i);
    for (int i = 0; i < Model::kNumParameters; ++i) pj[i] = Jet(p[i]);
    if (!model_(xj, uj, pj, f)) return false;
    model_.StateFrame(uj, q);
    // T^T f, its value and derivatives as columns, then C on all of them.
    Eigen::Matrix<double, n_, 1 + nu> in_frame;
    for (int b = 0; b < n_; b += 3) {
      for (int i = 0; i < 3; ++i) {
        const Jet g = q[i] * f[b] + q[3 + i] * f[b + 1] + q[6 + i] * f[b + 2];
        in_frame(b + i, 0) = g.a;
        in_frame.row(b + i).template tail<nu>() = g.v.transpose();
      }
    }
    const Eigen::Matrix<double, n_, 1 + nu> step = TimesNonzeroRows(cache->weight, in_frame);
    StateVector next;
    for (int b = 0; b < n_; b += 3) {
      for (int i = 0; i < 3; ++i) {
        Jet world(0.0);
        for (int c = 0; c < 3; ++c) {
          world += q[3 * i + c] * Jet(step(b + c, 0), step.row(b + c).template tail<nu>());
        }
        next[b + i] = x[b + i] + world.a;
        input_jacobian->row(b + i) = world.v.transpose();
      }
    }
    Rotation rotation;
    for (int i = 0; i < 9; ++i) rotation.data()[i] = q[i].a;
    *state_jacobian = Conjugated(rotation, cache->transition);
    return CopyIfFinite<n_>(next.data(), x_next);
  }

  // C and Phi^S from J at (x, u), for a model linear in the state, f(X) =
  // f(x) + J (X - x) with J fixed over the interval: summing the stages,
  // each step is x+ = x + h D^-1 f(x) (M^-1's blocks in InvertLinearStages
  // add up to (h/2) [I I] M^-1 [I; I] = h D^-1), so x_s - x = Phi (x_(s-1)
  // - x) + h D^-1 f(x) with Phi = I + h D^-1 J, and over S steps
  // x_S = x + C f(x) with C = (sum_s Phi^s) D^-1 h.
  bool FillIntervalCache(const double* x, const double* u, const double* p, double dt,
                         IntervalCache* cache) const {
    using StateMatrix = Eigen::Matrix<double, n_, n_>;
    const double h = dt / options_.steps_per_interval;
    double f[n_];
    StateMatrix jac;
    if (!EvaluateWithStateJacobian(model_, x, u, p, f, &jac)) return false;
    if constexpr (DeclaresStateFrame<Model>::value) {
      // J in the frame, T^T J T, the same at every u.
      if (!StateJacobianFreeOfInput(model_, p)) jac = Conjugated(FrameOf(u).transpose(), jac);
    }
    const StateMatrix hj = h * jac;
    Eigen::Matrix<double, n_, 2 * n_> solved;  // D^-1 [h J, h I]
    solved << hj, h * StateMatrix::Identity();
    if (!SolveSmallInPlace(ReducedStageMatrix(hj), &solved)) return false;
    const StateMatrix phi = StateMatrix::Identity() + solved.template leftCols<n_>();
    StateMatrix power = StateMatrix::Identity(), sum = StateMatrix::Zero();
    for (int s = 0; s < options_.steps_per_interval; ++s) {
      sum += power;
      power = phi.lazyProduct(power).eval();
    }
    cache->weight = sum.lazyProduct(solved.template rightCols<n_>());
    cache->transition = power;
    cache->dt = dt;
    cache->parameters = Eigen::Map<const decltype(cache->parameters)>(p);
    cache->valid = cache->weight.allFinite() && cache->transition.allFinite();
    return cache->valid;
  }

  // x_next for a model linear in the state where no cache serves: each
  // step x+ = x + h D^-1 f(x+'s start), f affine in the state with J fixed
  // over the interval (FillIntervalCache's algebra): D factorised once, one
  // small solve per step instead of forming C.
  bool StepUncached(const double* x, const double* u, const double* p, double dt,
                    double* x_next) const {
    const double h = dt / options_.steps_per_interval;
    StateVector f;
    Eigen::Matrix<double, n_, n_> jac;
    if (!EvaluateWithStateJacobian(model_, x, u, p, f.data(), &jac)) return false;
    SmallLu<n_> d;
    if (!d.Compute(ReducedStageMatrix(h * jac))) return false;
    const Eigen::Map<const StateVector> start(x);
    StateVector xs = start;
    for (int s = 0; s < options_.steps_per_interval; ++s) {
      StateVector increment = h * (f + jac.lazyProduct(xs - start));
      d.SolveInPlace(&increment);
      xs += increment;
    }
    return CopyIfFinite<n_>(xs.data(), x_next);
  }

  // Newton on G(K) = K - f(x + h A K) = 0 (models not linear in the state).
  // On success *lu factorises dG/dK at the converged stages (needed for the
  // sensitivities).
  bool SolveStages(const double* x, const double* u, const double* p, double h, StageVector* k,
                   StageLu* lu) const {
    double f0[n_];
    if (!model_(x, u, p, f0)) return false;
    for (int r = 0; r < n_; ++r) (*k)[r] = (*k)[n_ + r] = f0[r];
    StageMatrix newton_matrix;
    for (int iter = 0;; ++iter) {
      StageVector residual;
      if (!StageResidual(x, u, p, h, *k, &residual, &newton_matrix)) {
        return false;
      }
      const bool converged =
          residual.template lpNorm<Eigen::Infinity>() <=
          options_.newton_tolerance * (1.0 + k->template lpNorm<Eigen::Infinity>());
      lu->compute(newton_matrix);
      if (converged) return true;
      if (iter == options_.max_newton_iterations) return false;
      const StageVector delta = -lu->solve(residual);
      if (!delta.allFinite()) return false;
      *k += delta;
    }
  }

  // For a model linear in the state: its Jacobian J (constant in x), the
  // inverse of dG/dK = M = I - h (A kron J), and the exact stages, from one
  // model evaluation with Jets. M's blocks are polynomials in J, so they
  // commute and M^-1 = [I - h a22 J, h a12 J; h a21 J, I - h a11 J] D^-1 with
  // D the ReducedStageMatrix: one n x n inverse instead of a 2n x 2n
  // factorisation.
  bool InvertLinearStages(const double* x, const double* u, const double* p, double h,
                          StageVector* k, StageMatrix* inverse,
                          Eigen::Matrix<double, n_, n_>* jac) const {
    using Block = Eigen::Matrix<double, n_, n_>;
    double f0[n_];
    if (!EvaluateWithStateJacobian(model_, x, u, p, f0, jac)) return false;
    const Block hj = h * *jac;
    const Block d = ReducedStageMatrix(hj);
    Block d_inverse = Block::Identity();
    if (!SolveSmallInPlace(d, &d_inverse)) return false;
    const Block hj_d_inverse = hj.lazyProduct(d_inverse);
    inverse->template block<n_, n_>(0, 0) = d_inverse - A(1, 1) * hj_d_inverse;
    inverse->template block<n_, n_>(0, n_) = A(0, 1) * hj_d_inverse;
    inverse->template block<n_, n_>(n_, 0) = A(1, 0) * hj_d_inverse;
    inverse->template block<n_, n_>(n_, n_) = d_inverse - A(0, 0) * hj_d_inverse;
    return LinearStagesFromDerivative(f0, *inverse, k);
  }

  // The exact stages of a model linear in the state, from the inverse of
  // dG/dK: with f(X) = f(x) + J (X - x), G(K) = M K - [f(x); f(x)], so
  // K = M^-1 [f(x); f(x)] from one model evaluation.
  bool LinearStages(const double* x, const double* u, const double* p, const StageMatrix& inverse,
                    StageVector* k) const {
    double f0[n_];
    if (!model_(x, u, p, f0)) return false;
    return LinearStagesFromDerivative(f0, inverse, k);
  }
  static bool LinearStagesFromDerivative(const double* f0, const StageMatrix& inverse,
                                         StageVector* k) {
    const Eigen::Map<const Eigen::Matrix<double, n_, 1>> f(f0);
    *k = (inverse.template leftCols<n_>() + inverse.template rightCols<n_>()).lazyProduct(f);
    return k->allFinite();
  }

  // G(K) and dG/dK = I - h (A kron J(X_i)) row block by row block.
  bool StageResidual(const double* x, const double* u, const double* p, double h,
                     const StageVector& k, StageVector* residual,
                     StageMatrix* newton_matrix) const {
    Eigen::Matrix<double, n_, n_> jac;
    for (int i = 0; i < 2; ++i) {
      double stage[n_], f[n_];
      StageState(x, k, h, i, stage);
      if (!EvaluateWithStateJacobian(model_, stage, u, p, f, &jac)) {
        return false;
      }
      for (int r = 0; r < n_; ++r) (*residual)[i * n_ + r] = k[i * n_ + r] - f[r];
      for (int j = 0; j < 2; ++j) {
        newton_matrix->template block<n_, n_>(i * n_, j * n_) = -h * A(i, j) * jac;
      }
    }
    newton_matrix->diagonal().array() += 1.0;
    return true;
  }

  // K_T = K* - (dG/dK)^-1 G(K*, x_T, u_T, p_T): exact first derivatives.
  template <typename T>
  bool ImplicitFunctionStep(const T* x, const T* u, const T* p, double h, const StageVector& k,
                            const StageMatrix& inverse, T* kt) const {
    constexpr int nd = decltype(ScalarDerivatives(std::declval<T>()))::RowsAtCompileTime;
    StageVector value;
    Eigen::Matrix<double, 2 * n_, nd> derivative;
    for (int i = 0; i < 2; ++i) {
      T stage[n_], f[n_];
      StageState(x, k, h, i, stage);
      if (!model_(stage, u, p, f)) return false;
      for (int r = 0; r < n_; ++r) {
        const T g = T(k[i * n_ + r]) - f[r];
        value[i * n_ + r] = g.a;
        derivative.row(i * n_ + r) = g.v.transpose();
      }
    }
    const StageVector value_step = inverse.lazyProduct(value);
    const Eigen::Matrix<double, 2 * n_, nd> derivative_step = inverse.lazyProduct(derivative);
    for (int r = 0; r < 2 * n_; ++r) {
      kt[r].a = k[r] - value_step[r];
      kt[r].v = -derivative_step.row(r).transpose();
    }
    return true;
  }

  Model model_;
  IntegratorOptions options_;
};

/// Jacobians of a discrete map x_next = F(x, u, p).
template <int NX, int NU, int NP>
struct DiscreteJacobians {
  Eigen::Matrix<double, NX, NX> state;      ///< dF/dx
  Eigen::Matrix<double, NX, NU> input;      ///< dF/du
  Eigen::Matrix<double, NX, NP> parameter;  ///< dF/dp
};

/// Evaluates an integrator's discrete map and its Jacobians with respect to
/// the state, the input and (when kWithParameters) the parameters, by
/// forward-mode Jets through Step. Without parameters the Jets are smaller
/// and jacobians->parameter is left as it was: what the estimators and the
/// controller need.
template <bool kWithParameters = true, class Integrator,
          class Model = typename std::decay_t<decltype(std::declval<Integrator>().model())>>
bool Linearize(
    const Integrator& integrator, const double* x, const double* u, const double* p, double dt,
    double* x_next,
    DiscreteJacobians<Model::kNumStates, Model::kNumInputs, Model::kNumParameters>* jacobians) {
  constexpr int nx = Model::kNumStates, nu = Model::kNumInputs, np = Model::kNumParameters;
  if constexpr (!kWithParameters && IsLinearInState<Model>::value &&
                std::is_same_v<Integrator, GaussLegendre4<Model>>) {
    // No Jets over the state for GL4 on such models (several times cheaper).
    return integrator.LinearizeStateInput(x, u, p, dt, x_next, &jacobians->state,
                                          &jacobians->input);
  }
  constexpr int nd = nx + nu + (kWithParameters ? np : 0);
  using Jet = ceres::Jet<double, nd>;
  Jet xj[nx], uj[nu], pj[np], yj[nx];
  for (int i = 0; i < nx; ++i) xj[i] = Jet(x[i], i);
  for (int i = 0; i < nu; ++i) uj[i] = Jet(u[i], nx + i);
  for (int i = 0; i < np; ++i) pj[i] = kWithParameters ? Jet(p[i], (nx + nu + i) % nd) : Jet(p[i]);
  if (!integrator.Step(xj, uj, pj, dt, yj)) return false;
  for (int i = 0; i < nx; ++i) {
    x_next[i] = yj[i].a;
    jacobians->state.row(i) = yj[i].v.template head<nx>().transpose();
    jacobians->input.row(i) = yj[i].v.template segment<nu>(nx).transpose();
    if constexpr (kWithParameters) {
      jacobians->parameter.row(i) = yj[i].v.template tail<np>().transpose();
    }
  }
  return true;
}

/// The discrete map x_next = F(x, u, p; dt) of a model with an integrator
/// chosen at run time, and its Jacobians. What the estimators and the
/// controller hold.
template <class Model>
class DiscreteDynamics {
 public:
  using Jacobians = DiscreteJacobians<Model::kNumStates, Model::kNumInputs, Model::kNumParameters>;
  /// Shared by the intervals of a trajectory (GaussLegendre4::IntervalCache).
  using IntervalCache = typename GaussLegendre4<Model>::IntervalCache;

  explicit DiscreteDynamics(IntegratorKind kind = IntegratorKind::kGaussLegendre4,
                            IntegratorOptions options = {}, Model model = Model())
      : kind_(kind), rk4_(model, options), gl4_(model, options) {}

  /// x_next after dt; `cache` as LinearizeStateInput's.
  bool Step(const double* x, const double* u, const double* p, double dt, double* x_next,
            IntervalCache* cache = nullptr) const;

  /// x_next and its Jacobians with respect to x, u and p.
  bool Linearize(const double* x, const double* u, const double* p, double dt, double* x_next,
                 Jacobians* jacobians) const;

  /// x_next and its Jacobians with respect to x and u only (cheaper). A
  /// caller linearising many intervals at one dt and p passes a cache.
  bool LinearizeStateInput(const double* x, const double* u, const double* p, double dt,
                           double* x_next, Jacobians* jacobians,
                           IntervalCache* cache = nullptr) const;

  IntegratorKind kind() const { return kind_; }
  const Model& model() const { return gl4_.model(); }

 private:
  IntegratorKind kind_;
  ExplicitRk4<Model> rk4_;
  GaussLegendre4<Model> gl4_;
};

// Defined out of the class, so that the declarations below keep every unit
// that names the library's models from compiling their Jets again.
template <class Model>
bool DiscreteDynamics<Model>::Step(const double* x, const double* u, const double* p, double dt,
                                   double* x_next, IntervalCache* cache) const {
  if (kind_ == IntegratorKind::kRk4) return rk4_.Step(x, u, p, dt, x_next);
  if constexpr (IsLinearInState<Model>::value) {
    return gl4_.StepShared(x, u, p, dt, x_next, cache);
  } else {
    return gl4_.Step(x, u, p, dt, x_next);
  }
}

template <class Model>
bool DiscreteDynamics<Model>::Linearize(const double* x, const double* u, const double* p,
                                        double dt, double* x_next, Jacobians* jacobians) const {
  return kind_ == IntegratorKind::kRk4
             ? proxima::Linearize<true>(rk4_, x, u, p, dt, x_next, jacobians)
             : proxima::Linearize<true>(gl4_, x, u, p, dt, x_next, jacobians);
}

template <class Model>
bool DiscreteDynamics<Model>::LinearizeStateInput(const double* x, const double* u, const double* p,
                                                  double dt, double* x_next, Jacobians* jacobians,
                                                  IntervalCache* cache) const {
  if (kind_ == IntegratorKind::kRk4) {
    return proxima::Linearize<false>(rk4_, x, u, p, dt, x_next, jacobians);
  }
  if constexpr (IsLinearInState<Model>::value) {
    return gl4_.LinearizeStateInput(x, u, p, dt, x_next, &jacobians->state, &jacobians->input,
                                    cache);
  } else {
    return proxima::Linearize<false>(gl4_, x, u, p, dt, x_next, jacobians);
  }
}

// Declares (`kind` extern) or defines (`kind` empty) the instances of the
// members that the estimators and the controller use: Step and
// LinearizeStateInput. Linearize, with dF/dp, which no library unit needs,
// is compiled where it is called.
#define PROXIMA_DISCRETE_DYNAMICS_INSTANCE(kind, Model)                                            \
  kind template bool DiscreteDynamics<Model>::Step(const double*, const double*, const double*,    \
                                                   double, double*,                                \
                                                   DiscreteDynamics<Model>::IntervalCache*) const; \
  kind template bool DiscreteDynamics<Model>::LinearizeStateInput(                                 \
      const double*, const double*, const double*, double, double*,                                \
      DiscreteDynamics<Model>::Jacobians*, DiscreteDynamics<Model>::IntervalCache*) const

// The library's models are discretised once, in models/src (one unit each).
PROXIMA_DISCRETE_DYNAMICS_INSTANCE(extern, TranslationalModel);
PROXIMA_DISCRETE_DYNAMICS_INSTANCE(extern, ForceRateModel);
PROXIMA_DISCRETE_DYNAMICS_INSTANCE(extern, GaussMarkovForceModel);
PROXIMA_DISCRETE_DYNAMICS_INSTANCE(extern, AccelerometerModel);

}  // namespace proxima

#endif  // PROXIMA_MODELS_INTEGRATORS_H_
