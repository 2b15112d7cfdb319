#ifndef PROXIMA_MODELS_MODEL_OUTPUTS_H_
#define PROXIMA_MODELS_MODEL_OUTPUTS_H_

#include <type_traits>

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

}  // namespace proxima

#endif  // PROXIMA_MODELS_MODEL_OUTPUTS_H_
