#ifndef PROXIMA_ESTIMATION_ESTIMATOR_SUMMARY_H_
#define PROXIMA_ESTIMATION_ESTIMATOR_SUMMARY_H_

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ostream>
#include <string>

#include <Eigen/Core>

namespace proxima {

/// Outcome of one estimator update.
enum class EstimatorStatus {
  kConverged,       ///< the solver met its tolerances
  kIterationLimit,  ///< stopped by the iteration cap (normal in real-time mode)
  kReset,           ///< (re)initialised from this sample: first one, or a gap
  kSolverFailure,   ///< the solve failed; the estimate is the model prediction
};

/// "converged", "iteration_limit", "reset" or "solver_failure".
std::string EstimatorStatusName(EstimatorStatus status);

/// Leaves out (clears in `mask`) the present entries of y whose weighted
/// value sqrt_weight_i * y_i is not finite: NaN, infinite, or so large that
/// its residual would overflow. Returns them as a bitmask (bit i: entry i).
template <class Vector, class Mask>
unsigned MaskNonFiniteEntries(const Vector& sqrt_weight, const Vector& y, Mask* mask) {
  static_assert(Vector::RowsAtCompileTime <= 32, "a bitmask of 32 entries");
  unsigned skipped = 0;
  for (int i = 0; i < y.size(); ++i) {
    if ((*mask)[i] && !std::isfinite(sqrt_weight[i] * y[i])) {
      (*mask)[i] = false;
      skipped |= 1u << i;
    }
  }
  return skipped;
}

/// The most states and inputs an estimator's model has (the force-rate
/// model's 12 states): a summary holds its vectors in place.
inline constexpr int kMaxEstimatorStates = 12;
inline constexpr int kMaxEstimatorInputs = 4;
using EstimatorStateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEstimatorStates, 1>;
using EstimatorInputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEstimatorInputs, 1>;
using EstimatorCovariance = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                          kMaxEstimatorStates, kMaxEstimatorStates>;
using EstimatorBoundFlags = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxEstimatorStates, 1>;

/// A short text held in place (longer text is cut at kCapacity - 1
/// characters), so that a summary allocates nothing.
class SummaryText {
 public:
  static constexpr std::size_t kCapacity = 160;
  SummaryText() = default;
  SummaryText(const char* text) { Assign(text, std::strlen(text)); }          // NOLINT: implicit
  SummaryText(const std::string& text) { Assign(text.data(), text.size()); }  // NOLINT
  const char* c_str() const { return text_; }
  std::string str() const { return text_; }
  bool empty() const { return text_[0] == '\0'; }

 private:
  void Assign(const char* text, std::size_t size) {
    size = std::min(size, kCapacity - 1);
    std::memcpy(text_, text, size);
    text_[size] = '\0';
  }
  char text_[kCapacity] = {};
};
inline std::ostream& operator<<(std::ostream& out, const SummaryText& text) {
  return out << text.c_str();
}

/// What an update returns: the newest estimate and how it was obtained. Its
/// vectors and text are held in place: an update allocates nothing for it.
struct EstimatorSummary {
  EstimatorStatus status = EstimatorStatus::kReset;
  SummaryText message;         ///< solver report or the reason for a reset/failure
  double time = 0.0;           ///< time of the newest sample [s]
  EstimatorStateVector state;  ///< newest state estimate (nx)
  EstimatorInputVector input;  ///< newest input estimate (nu; the EKF's is the measured one)
  /// Covariance of the newest state (nx x nx), empty unless requested. For
  /// the MHE it is the Gauss-Newton (Laplace) covariance of the window's
  /// least-squares problem, ignoring active bounds.
  EstimatorCovariance covariance;
  /// Per state: -1 on its lower bound, +1 on its upper bound, 0 inside.
  EstimatorBoundFlags active_bounds;
  bool on_bound = false;  ///< any state of the newest node on a bound
  /// Entries of the newest sample left out because they were not finite
  /// once weighted (e.g. 1e308 overflowing): a bitmask over the measurement
  /// vector (bit i: entry i), 0 when the sample was used whole. The rest of
  /// the sample is used; a sample left out whole leaves the node to the model.
  unsigned skipped_entries = 0;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int window_size = 0;      ///< nodes in the window
  double solve_time = 0.0;  ///< wall time of the update [s]
};

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_ESTIMATOR_SUMMARY_H_
