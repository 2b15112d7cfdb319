#ifndef PROXIMA_MODELS_AUTODIFF_H_
#define PROXIMA_MODELS_AUTODIFF_H_

#include <ceres/jet.h>

#include <Eigen/Core>

namespace proxima {

/// The value of a scalar with its derivatives stripped (identity on double).
inline double ScalarPart(double value) { return value; }
template <typename T, int N>
double ScalarPart(const ceres::Jet<T, N>& jet) {
  return ScalarPart(jet.a);
}

/// Evaluates xdot = f(x, u, p) and its Jacobian with respect to x by forward
/// mode automatic differentiation. Returns false if the model does.
template <class Model>
bool EvaluateWithStateJacobian(
    const Model& model, const double* x, const double* u, const double* p,
    double* xdot,
    Eigen::Matrix<double, Model::kNumStates, Model::kNumStates>* jacobian) {
  constexpr int nx = Model::kNumStates;
  using Jet = ceres::Jet<double, nx>;
  Jet xj[nx], uj[Model::kNumInputs], pj[Model::kNumParameters], fj[nx];
  for (int i = 0; i < nx; ++i) xj[i] = Jet(x[i], i);
  for (int i = 0; i < Model::kNumInputs; ++i) uj[i] = Jet(u[i]);
  for (int i = 0; i < Model::kNumParameters; ++i) pj[i] = Jet(p[i]);
  if (!model(xj, uj, pj, fj)) return false;
  for (int i = 0; i < nx; ++i) {
    xdot[i] = fj[i].a;
    jacobian->row(i) = fj[i].v.transpose();
  }
  return true;
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_AUTODIFF_H_
