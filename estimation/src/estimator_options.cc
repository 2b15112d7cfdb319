#include "proxima/estimation/estimator_options.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "proxima/models/state_layout.h"

namespace proxima {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool CheckVector(const char* name, const Eigen::VectorXd& v, int size,
                 bool allow_zero, std::string* error) {
  std::ostringstream message;
  if (v.size() != size) {
    message << name << " has " << v.size() << " entries, the model needs "
            << size;
  } else {
    for (int i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]) || v[i] < 0.0 || (!allow_zero && v[i] == 0.0)) {
        message << name << "[" << i << "] = " << v[i] << " must be "
                << (allow_zero ? ">= 0" : "> 0") << " and finite";
        break;
      }
    }
  }
  if (message.str().empty()) return true;
  *error = message.str();
  return false;
}

// Bounds of the paper: -6 <= Fz <= 2 N; the horizontal forces are bounded
// by the same magnitude so that a wall effect is not clipped by default.
void SetPaperBounds(EstimatorOptions* o) {
  o->state_lower = Eigen::VectorXd::Constant(state::kSize, -kInf);
  o->state_upper = Eigen::VectorXd::Constant(state::kSize, kInf);
  o->state_lower[state::kFz] = -6.0;
  o->state_upper[state::kFz] = 2.0;
}

Eigen::VectorXd PaperV() {
  Eigen::VectorXd v(10);
  v << 25, 25, 25, 25, 25, 25, 0.01, 25, 25, 25;
  return 1e-4 * v;
}

// Inverse variances from standard deviations.
Eigen::VectorXd Weights(std::initializer_list<double> sigmas) {
  Eigen::VectorXd w(static_cast<int>(sigmas.size()));
  int i = 0;
  for (double s : sigmas) w[i++] = 1.0 / (s * s);
  return w;
}

}  // namespace

ArrivalCostUpdate ParseArrivalCostUpdate(const std::string& name) {
  if (name == "ekf") return ArrivalCostUpdate::kEkf;
  if (name == "frozen") return ArrivalCostUpdate::kFrozen;
  throw std::invalid_argument("unknown arrival cost update '" + name +
                              "' (expected ekf or frozen)");
}

RobustLoss ParseRobustLoss(const std::string& name) {
  if (name == "none") return RobustLoss::kNone;
  if (name == "huber") return RobustLoss::kHuber;
  if (name == "cauchy") return RobustLoss::kCauchy;
  throw std::invalid_argument("unknown robust loss '" + name +
                              "' (expected none, huber or cauchy)");
}

WindowSolver ParseWindowSolver(const std::string& name) {
  if (name == "gauss-newton") return WindowSolver::kGaussNewton;
  if (name == "ceres") return WindowSolver::kCeres;
  throw std::invalid_argument("unknown window solver '" + name +
                              "' (expected gauss-newton or ceres)");
}

bool EstimatorOptions::IsValid(int nx, int ny, std::string* error) const {
  if (window < 2) {
    *error = "estimator window must be >= 2 nodes, got " + std::to_string(window);
    return false;
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    *error = "estimator dt must be > 0 s, got " + std::to_string(dt);
    return false;
  }
  if (integrator_steps < 1) {
    *error = "integrator_steps must be >= 1, got " + std::to_string(integrator_steps);
    return false;
  }
  if (!CheckVector("measurement_weight", measurement_weight, ny, true, error) ||
      !CheckVector("process_weight", process_weight, nx, false, error) ||
      !CheckVector("arrival_weight", arrival_weight, nx, false, error)) {
    return false;
  }
  if (state_lower.size() != nx || state_upper.size() != nx) {
    *error = "state_lower and state_upper need " + std::to_string(nx) + " entries";
    return false;
  }
  for (int i = 0; i < nx; ++i) {
    if (std::isnan(state_lower[i]) || std::isnan(state_upper[i]) ||
        !(state_lower[i] < state_upper[i])) {
      *error = "state bound " + std::to_string(i) + " needs lower < upper, got [" +
               std::to_string(state_lower[i]) + ", " +
               std::to_string(state_upper[i]) + "]";
      return false;
    }
  }
  if (max_iterations < 1) {
    *error = "max_iterations must be >= 1, got " + std::to_string(max_iterations);
    return false;
  }
  if (!(loss_scale > 0.0)) {
    *error = "loss_scale must be > 0, got " + std::to_string(loss_scale);
    return false;
  }
  if (!(max_gap > 0.0)) {
    *error = "max_gap must be > 0 s, got " + std::to_string(max_gap);
    return false;
  }
  return true;
}

IntegratorOptions EstimatorIntegratorOptions(const EstimatorOptions& options) {
  return IntegratorOptions::WithSteps(options.integrator_steps);
}

void CheckEstimatorSetup(const EstimatorOptions& options,
                         const Eigen::VectorXd& parameters, int nx, int ny, int np) {
  std::string error;
  if (!options.IsValid(nx, ny, &error)) throw std::invalid_argument(error);
  if (parameters.size() != np || !parameters.allFinite()) {
    throw std::invalid_argument("estimator needs " + std::to_string(np) +
                                " finite model parameters, got " +
                                std::to_string(parameters.size()));
  }
}

EstimatorOptions PaperEstimatorOptions() {
  EstimatorOptions o;
  o.measurement_weight = PaperV();
  o.process_weight = Eigen::VectorXd(9);
  o.process_weight << Eigen::VectorXd::Constant(6, 1.0 / 30.0),
      Eigen::VectorXd::Constant(3, 1.0 / 8.0);
  o.arrival_weight = Eigen::VectorXd(9);
  o.arrival_weight << Eigen::VectorXd::Constant(6, 0.01),
      Eigen::VectorXd::Constant(3, 0.001);
  SetPaperBounds(&o);
  return o;
}

EstimatorOptions PaperInverseEstimatorOptions() {
  EstimatorOptions o = PaperEstimatorOptions();
  o.measurement_weight = PaperV().cwiseInverse();
  return o;
}

EstimatorOptions DefaultEstimatorOptions() {
  EstimatorOptions o;
  // Measurement noise: position 2 mm, velocity 2 cm/s, thrust 0.02 N,
  // attitude 0.01 rad.
  o.measurement_weight =
      Weights({2e-3, 2e-3, 2e-3, 0.02, 0.02, 0.02, 0.02, 0.01, 0.01, 0.01});
  // Process noise per 10 ms: position 0.1 mm, velocity 5 mm/s, force 0.1 N.
  o.process_weight =
      Weights({1e-4, 1e-4, 1e-4, 5e-3, 5e-3, 5e-3, 0.1, 0.1, 0.1});
  // Initial uncertainty: 1 cm, 0.1 m/s, 2 N.
  o.arrival_weight = Weights({0.01, 0.01, 0.01, 0.1, 0.1, 0.1, 2.0, 2.0, 2.0});
  SetPaperBounds(&o);
  o.loss = RobustLoss::kHuber;
  return o;
}

EstimatorOptions FastEstimatorOptions() {
  EstimatorOptions o = DefaultEstimatorOptions();
  o.process_weight.tail<3>().setConstant(1.0 / (0.3 * 0.3));
  return o;
}

EstimatorOptions EstimatorPreset(const std::string& name) {
  if (name == "fast") return FastEstimatorOptions();
  if (name == "paper") return PaperEstimatorOptions();
  if (name == "paper-inverse") return PaperInverseEstimatorOptions();
  if (name == "default") return DefaultEstimatorOptions();
  throw std::invalid_argument("unknown estimator preset '" + name +
                              "' (expected default, fast, paper or paper-inverse)");
}

}  // namespace proxima
