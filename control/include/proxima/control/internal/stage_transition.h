#ifndef PROXIMA_CONTROL_INTERNAL_STAGE_TRANSITION_H_
#define PROXIMA_CONTROL_INTERNAL_STAGE_TRANSITION_H_

#include <Eigen/Core>

namespace proxima {
namespace internal {

/// The structure of a QP stage's state transition A, for the products of
/// the Riccati recursion and the sweeps (M A, A M, A' M). Where A is a
/// discrete double integrator [I hI; 0 I] (positions and velocities,
/// NX = 2m: the translational models of this project, whose state Jacobian
/// does not depend on the state) a product is one scaled addition of half
/// the columns or rows, O(NX^2) instead of O(NX^3); any other A is
/// multiplied densely. The values are the dense products' bit for bit
/// (finite inputs): the structure only skips exact zeros and unit factors.
/// The products take A itself, which must be the one classified.
template <int NX>
class StageTransition {
 public:
  using StateMatrix = Eigen::Matrix<double, NX, NX>;

  /// Dense, until Classify().
  StageTransition() = default;

  void Classify(const StateMatrix& a) {
    double_integrator_ = false;
    if constexpr (NX % 2 == 0) {
      constexpr int m = NX / 2;
      step_ = a(0, m);
      StateMatrix pattern = StateMatrix::Identity();
      pattern.template topRightCorner<m, m>().diagonal().setConstant(step_);
      double_integrator_ = a == pattern;
    }
  }

  /// Whether the last Classify() found a double integrator.
  bool double_integrator() const { return double_integrator_; }

  // Inlined: called per stage, where a call and a copy of the result would
  // cost as much as the structure saves.

  /// M A.
  template <int Rows>
  [[gnu::always_inline]] Eigen::Matrix<double, Rows, NX> RightOf(
      const StateMatrix& a, const Eigen::Matrix<double, Rows, NX>& m) const {
    if (!double_integrator_) return m * a;
    Eigen::Matrix<double, Rows, NX> product = m;
    product.template rightCols<NX / 2>() += step_ * m.template leftCols<NX / 2>();
    return product;
  }

  /// A M.
  template <int Cols>
  [[gnu::always_inline]] Eigen::Matrix<double, NX, Cols> Times(
      const StateMatrix& a, const Eigen::Matrix<double, NX, Cols>& m) const {
    if (!double_integrator_) return a * m;
    Eigen::Matrix<double, NX, Cols> product = m;
    product.template topRows<NX / 2>() += step_ * m.template bottomRows<NX / 2>();
    return product;
  }

  /// A' M.
  template <int Cols>
  [[gnu::always_inline]] Eigen::Matrix<double, NX, Cols> TransposeTimes(
      const StateMatrix& a, const Eigen::Matrix<double, NX, Cols>& m) const {
    if (!double_integrator_) return a.transpose() * m;
    Eigen::Matrix<double, NX, Cols> product = m;
    product.template bottomRows<NX / 2>() += step_ * m.template topRows<NX / 2>();
    return product;
  }

 private:
  bool double_integrator_ = false;
  double step_ = 0.0;
};

}  // namespace internal
}  // namespace proxima

#endif  // PROXIMA_CONTROL_INTERNAL_STAGE_TRANSITION_H_
