#ifndef PROXIMA_MODELS_INTEGRATORS_H_
#define PROXIMA_MODELS_INTEGRATORS_H_

#include <cmath>
#include <string>
#include <type_traits>

#include <Eigen/Dense>

#include "proxima/models/autodiff.h"

namespace proxima {

/// Options shared by the integrators.
struct IntegratorOptions {
  /// Integration steps per call (per shooting interval); paper: 2.
  int steps_per_interval = 2;
  /// Newton iterations allowed on the implicit stage equations (GL4 only).
  int max_newton_iterations = 10;
  /// Newton stops when the stage residual max |K - f(x + h A K)| is at most
  /// tolerance * (1 + max |K|) (GL4 only).
  double newton_tolerance = 1e-12;

  bool IsValid(std::string* error) const;
};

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
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(ScalarPart(xs[i]))) return false;
      x_next[i] = xs[i];
    }
    return true;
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
/// dK/d(x, u, p) = -(dG/dK)^-1 dG/d(x, u, p) (as ACADO's integrators do).
/// For models that are linear in the state, one Newton iteration is exact.
template <class Model>
class GaussLegendre4 {
 public:
  static constexpr int kNumStates = Model::kNumStates;

  explicit GaussLegendre4(Model model = Model(),
                          IntegratorOptions options = {})
      : model_(model), options_(options) {}

  /// x_next = F(x, u, p) over an interval of dt seconds. Returns false if a
  /// model evaluation fails, Newton does not converge within the options'
  /// limit, or the result is not finite.
  template <typename T>
  bool Step(const T* x, const T* u, const T* p, double dt, T* x_next) const {
    constexpr int n = kNumStates;
    const double h = dt / options_.steps_per_interval;
    double u0[Model::kNumInputs], p0[Model::kNumParameters];
    for (int i = 0; i < Model::kNumInputs; ++i) u0[i] = ScalarPart(u[i]);
    for (int i = 0; i < Model::kNumParameters; ++i) p0[i] = ScalarPart(p[i]);
    T xs[n];
    for (int i = 0; i < n; ++i) xs[i] = x[i];
    for (int s = 0; s < options_.steps_per_interval; ++s) {
      double x0[n];
      for (int i = 0; i < n; ++i) x0[i] = ScalarPart(xs[i]);
      StageVector k;
      StageMatrix newton_matrix;
      if (!SolveStages(x0, u0, p0, h, &k, &newton_matrix)) return false;
      T kt[2 * n];
      if constexpr (std::is_same_v<T, double>) {
        for (int i = 0; i < 2 * n; ++i) kt[i] = k[i];
      } else {
        if (!ImplicitFunctionStep(xs, u, p, h, k, newton_matrix, kt)) {
          return false;
        }
      }
      for (int i = 0; i < n; ++i) xs[i] += h * 0.5 * (kt[i] + kt[n + i]);
    }
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(ScalarPart(xs[i]))) return false;
      x_next[i] = xs[i];
    }
    return true;
  }

  const Model& model() const { return model_; }
  const IntegratorOptions& options() const { return options_; }

 private:
  static constexpr int n_ = Model::kNumStates;
  using StageVector = Eigen::Matrix<double, 2 * n_, 1>;
  using StageMatrix = Eigen::Matrix<double, 2 * n_, 2 * n_>;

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

  // Newton on G(K) = K - f(x + h A K) = 0. On success *newton_matrix holds
  // dG/dK at the converged stages (needed for the sensitivities).
  bool SolveStages(const double* x, const double* u, const double* p,
                   double h, StageVector* k, StageMatrix* newton_matrix) const {
    double f0[n_];
    if (!model_(x, u, p, f0)) return false;
    for (int r = 0; r < n_; ++r) (*k)[r] = (*k)[n_ + r] = f0[r];
    for (int iter = 0;; ++iter) {
      StageVector residual;
      if (!StageResidual(x, u, p, h, *k, &residual, newton_matrix)) {
        return false;
      }
      if (residual.template lpNorm<Eigen::Infinity>() <=
          options_.newton_tolerance *
              (1.0 + k->template lpNorm<Eigen::Infinity>())) {
        return true;
      }
      if (iter == options_.max_newton_iterations) return false;
      const StageVector delta = -newton_matrix->partialPivLu().solve(residual);
      if (!delta.allFinite()) return false;
      *k += delta;
    }
  }

  // G(K) and dG/dK = I - h (A kron J(X_i)) row block by row block.
  bool StageResidual(const double* x, const double* u, const double* p,
                     double h, const StageVector& k, StageVector* residual,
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
        newton_matrix->template block<n_, n_>(i * n_, j * n_) =
            -h * A(i, j) * jac;
      }
    }
    newton_matrix->diagonal().array() += 1.0;
    return true;
  }

  // K_T = K* - (dG/dK)^-1 G(K*, x_T, u_T, p_T): exact first derivatives.
  template <typename T>
  bool ImplicitFunctionStep(const T* x, const T* u, const T* p, double h,
                            const StageVector& k,
                            const StageMatrix& newton_matrix, T* kt) const {
    T residual[2 * n_];
    for (int i = 0; i < 2; ++i) {
      T stage[n_], f[n_];
      StageState(x, k, h, i, stage);
      if (!model_(stage, u, p, f)) return false;
      for (int r = 0; r < n_; ++r) residual[i * n_ + r] = T(k[i * n_ + r]) - f[r];
    }
    const StageMatrix inverse = newton_matrix.inverse();
    for (int r = 0; r < 2 * n_; ++r) {
      T correction(0.0);
      for (int c = 0; c < 2 * n_; ++c) correction += inverse(r, c) * residual[c];
      kt[r] = T(k[r]) - correction;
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
/// the state, the input and the parameters (forward-mode Jets through Step).
template <class Integrator, class Model = typename std::decay_t<
                                decltype(std::declval<Integrator>().model())>>
bool Linearize(const Integrator& integrator, const double* x, const double* u,
               const double* p, double dt, double* x_next,
               DiscreteJacobians<Model::kNumStates, Model::kNumInputs,
                                 Model::kNumParameters>* jacobians) {
  constexpr int nx = Model::kNumStates, nu = Model::kNumInputs,
                np = Model::kNumParameters;
  using Jet = ceres::Jet<double, nx + nu + np>;
  Jet xj[nx], uj[nu], pj[np], yj[nx];
  for (int i = 0; i < nx; ++i) xj[i] = Jet(x[i], i);
  for (int i = 0; i < nu; ++i) uj[i] = Jet(u[i], nx + i);
  for (int i = 0; i < np; ++i) pj[i] = Jet(p[i], nx + nu + i);
  if (!integrator.Step(xj, uj, pj, dt, yj)) return false;
  for (int i = 0; i < nx; ++i) {
    x_next[i] = yj[i].a;
    jacobians->state.row(i) = yj[i].v.template head<nx>().transpose();
    jacobians->input.row(i) = yj[i].v.template segment<nu>(nx).transpose();
    jacobians->parameter.row(i) = yj[i].v.template tail<np>().transpose();
  }
  return true;
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_INTEGRATORS_H_
