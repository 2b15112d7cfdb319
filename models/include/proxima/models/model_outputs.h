#ifndef PROXIMA_MODELS_MODEL_OUTPUTS_H_
#define PROXIMA_MODELS_MODEL_OUTPUTS_H_

#include <type_traits>

#include <ceres/jet.h>
#include <Eigen/Core>

namespace proxima {

/// What an estimator measures of a model: y = h(x, u, p). A model with
/// kNumOutputs and a templated Output(x, u, p, y) (AccelerometerModel)
/// defines its own; any other measures its first kNumMeasuredStates states
/// directly. Outputs always begin with those states.
template <class Model, class = void>
struct ModelOutputs {
  static constexpr int kSize = Model::kNumMeasuredStates;
  static constexpr bool kIdentity = true;  ///< h(x) = x[0..kSize-1]
  template <typename T>
  static bool Evaluate(const Model&, const T* x, const T*, const T*, T* y) {
    for (int i = 0; i < kSize; ++i) y[i] = x[i];
    return true;
  }
};

template <class Model>
struct ModelOutputs<Model, std::void_t<decltype(Model::kNumOutputs)>> {
  static constexpr int kSize = Model::kNumOutputs;
  static constexpr bool kIdentity = false;
  template <typename T>
  static bool Evaluate(const Model& model, const T* x, const T* u, const T* p, T* y) {
    return model.Output(x, u, p, y);
  }
};

/// The outputs and their Jacobians with respect to x and u (exact, by
/// forward-mode automatic differentiation). Returns false if the model does.
template <class Model>
bool LinearizeOutputs(
    const Model& model, const double* x, const double* u, const double* p, double* y,
    Eigen::Matrix<double, ModelOutputs<Model>::kSize, Model::kNumStates>* state_jacobian,
    Eigen::Matrix<double, ModelOutputs<Model>::kSize, Model::kNumInputs>* input_jacobian) {
  constexpr int nx = Model::kNumStates, nu = Model::kNumInputs,
                ny = ModelOutputs<Model>::kSize;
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

}  // namespace proxima

#endif  // PROXIMA_MODELS_MODEL_OUTPUTS_H_
