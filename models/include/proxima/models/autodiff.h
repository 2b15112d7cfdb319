#ifndef PROXIMA_MODELS_AUTODIFF_H_
#define PROXIMA_MODELS_AUTODIFF_H_

#include <ceres/jet.h>

#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "proxima/models/model_outputs.h"

namespace proxima {

/// The value of a scalar with its derivatives stripped (identity on double).
inline double ScalarPart(double value) { return value; }
template <typename T, int N>
double ScalarPart(const ceres::Jet<T, N>& jet) {
  return ScalarPart(jet.a);
}

/// Evaluates xdot = f(x, u, p) and its Jacobian with respect to x
/// (kArgument 0) or u (kArgument 1) by forward-mode automatic
/// differentiation. Returns false if the model does.
template <int kArgument, class Model,
          int kCols = kArgument == 0 ? Model::kNumStates : Model::kNumInputs>
bool EvaluateWithJacobian(const Model& model, const double* x, const double* u, const double* p,
                          double* xdot, Eigen::Matrix<double, Model::kNumStates, kCols>* jacobian) {
  static_assert(kArgument == 0 || kArgument == 1, "x (0) or u (1)");
  constexpr int nx = Model::kNumStates, nu = Model::kNumInputs;
  using Jet = ceres::Jet<double, kCols>;
  Jet xj[nx], uj[nu], pj[Model::kNumParameters], fj[nx];
  for (int i = 0; i < nx; ++i) xj[i] = kArgument == 0 ? Jet(x[i], i) : Jet(x[i]);
  for (int i = 0; i < nu; ++i) uj[i] = kArgument == 1 ? Jet(u[i], i) : Jet(u[i]);
  for (int i = 0; i < Model::kNumParameters; ++i) pj[i] = Jet(p[i]);
  if (!model(xj, uj, pj, fj)) return false;
  for (int i = 0; i < nx; ++i) {
    xdot[i] = fj[i].a;
    jacobian->row(i) = fj[i].v.transpose();
  }
  return true;
}

/// The Jacobian of f with respect to x.
template <class Model>
bool EvaluateWithStateJacobian(
    const Model& model, const double* x, const double* u, const double* p, double* xdot,
    Eigen::Matrix<double, Model::kNumStates, Model::kNumStates>* jacobian) {
  return EvaluateWithJacobian<0>(model, x, u, p, xdot, jacobian);
}

/// Models with outputs may also declare `bool LinearizeOutput(x, u, p, y,
/// state_jacobian, input_jacobian) const`, the outputs' Jacobians in
/// closed form, which LinearizeOutputs then uses instead of Jets.
template <class Model, class = void>
struct DeclaresOutputJacobians : std::false_type {};
template <class Model>
struct DeclaresOutputJacobians<
    Model,
    std::void_t<decltype(std::declval<const Model&>().LinearizeOutput(
        static_cast<const double*>(nullptr), static_cast<const double*>(nullptr),
        static_cast<const double*>(nullptr), static_cast<double*>(nullptr),
        static_cast<Eigen::Matrix<double, ModelOutputs<Model>::kSize, Model::kNumStates>*>(nullptr),
        static_cast<Eigen::Matrix<double, ModelOutputs<Model>::kSize, Model::kNumInputs>*>(
            nullptr)))>> : std::true_type {};

/// The outputs and their Jacobians with respect to x and u (exact: the
/// model's closed form where it declares one, else forward-mode automatic
/// differentiation). Returns false if the model does.
template <class Model>
bool LinearizeOutputs(
    const Model& model, const double* x, const double* u, const double* p, double* y,
    Eigen::Matrix<double, ModelOutputs<Model>::kSize, Model::kNumStates>* state_jacobian,
    Eigen::Matrix<double, ModelOutputs<Model>::kSize, Model::kNumInputs>* input_jacobian) {
  if constexpr (DeclaresOutputJacobians<Model>::value) {
    return model.LinearizeOutput(x, u, p, y, state_jacobian, input_jacobian);
  } else {
    constexpr int nx = Model::kNumStates, nu = Model::kNumInputs, ny = ModelOutputs<Model>::kSize;
    using Jet = ceres::Jet<double, nx + nu>;
    Jet xj[nx], uj[nu], pj[Model::kNumParameters], yj[ny];
    for (int i = 0; i < nx; ++i) xj[i] = Jet(x[i], i);
    for (int i = 0; i < nu; ++i) uj[i] = Jet(u[i], nx + i);
    for (int i = 0; i < Model::kNumParameters; ++i) pj[i] = Jet(p[i]);
    if (!ModelOutputs<Model>::Evaluate(model, xj, uj, pj, yj)) return false;
    for (int i = 0; i < ny; ++i) {
      y[i] = yj[i].a;
      state_jacobian->row(i) = yj[i].v.template head<nx>().transpose();
      input_jacobian->row(i) = yj[i].v.template tail<nu>().transpose();
    }
    return true;
  }
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_AUTODIFF_H_
