#ifndef PROXIMA_TEST_ESTIMATION_LINEAR_TEST_MODEL_H_
#define PROXIMA_TEST_ESTIMATION_LINEAR_TEST_MODEL_H_

namespace proxima::testing {

/// A 1-D vehicle with a constant unknown force, linear in state and input:
/// x = [p, v, F], u = [thrust], p = [mass]: p' = v, v' = (u + F) / m, F' = 0.
struct LinearForceModel {
  static constexpr int kNumStates = 3;
  static constexpr int kNumInputs = 1;
  static constexpr int kNumParameters = 1;
  static constexpr int kNumMeasuredStates = 2;
  template <typename T>
  bool operator()(const T* x, const T* u, const T* p, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = (u[0] + x[2]) / p[0];
    xdot[2] = T(0.0);
    return true;
  }
};

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_ESTIMATION_LINEAR_TEST_MODEL_H_
