#include "proxima/control/nmpc_options.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace proxima {

NominalInput ParseNominalInput(const std::string& name) {
  if (name == "hover") return NominalInput::kHover;
  if (name == "equilibrium") return NominalInput::kEquilibrium;
  throw std::invalid_argument("unknown nominal input '" + name +
                              "' (expected hover or equilibrium)");
}

InputWeightOrder ParseInputWeightOrder(const std::string& name) {
  if (name == "paper") return InputWeightOrder::kPaper;
  if (name == "symmetric") return InputWeightOrder::kSymmetric;
  throw std::invalid_argument("unknown R order '" + name + "' (expected paper or symmetric)");
}

NmpcOptions::NmpcOptions() {
  // Table II with the velocity and height weights raised (vx, vy 1 -> 5,
  // z 10 -> 30, vz 2.5 -> 10): with Table II's, Force-NMPC is sucked to the
  // ceiling at 1 cm and a 0.5 m lateral step overshoots by 23 cm (docs/deviations.md).
  state_weight << 30, 30, 30, 5, 5, 10;
  terminal_weight << 60, 60, 60, 10, 10, 20;
  state_lower.setConstant(-std::numeric_limits<double>::infinity());
  state_upper.setConstant(std::numeric_limits<double>::infinity());
}

Eigen::Vector4d NmpcOptions::InputWeightInInputOrder() const {
  const Eigen::Vector4d& r = input_weight;
  if (input_weight_order == InputWeightOrder::kPaper) return r;
  return Eigen::Vector4d(r[2], r[0], r[1], r[3]);
}

bool NmpcOptions::IsValid(std::string* error) const {
  if (horizon < 1 || !(dt > 0.0) || integrator_steps < 1) {
    *error = "NMPC needs horizon >= 1, dt > 0 and integrator_steps >= 1";
    return false;
  }
  if ((state_weight.array() < 0.0).any() || (terminal_weight.array() < 0.0).any() ||
      !state_weight.allFinite() || !terminal_weight.allFinite()) {
    *error = "NMPC state and terminal weights must be finite and >= 0";
    return false;
  }
  if ((input_weight.array() <= 0.0).any() || !input_weight.allFinite()) {
    *error = "NMPC input weights must be finite and > 0";
    return false;
  }
  if (!(min_thrust >= 0.0 && min_thrust < max_thrust)) {
    *error = "NMPC needs 0 <= min_thrust < max_thrust (units of m g), got " +
             std::to_string(min_thrust) + " and " + std::to_string(max_thrust);
    return false;
  }
  if (!(max_tilt > 0.0 && max_tilt < M_PI / 2) || !(max_yaw_error > 0.0)) {
    *error = "NMPC needs 0 < max_tilt < pi/2 and max_yaw_error > 0";
    return false;
  }
  for (int i = 0; i < 6; ++i) {
    if (std::isnan(state_lower[i]) || std::isnan(state_upper[i]) ||
        !(state_lower[i] < state_upper[i])) {
      *error = "NMPC state bound " + std::to_string(i) + " needs lower < upper, got [" +
               std::to_string(state_lower[i]) + ", " + std::to_string(state_upper[i]) + "]";
      return false;
    }
  }
  if (!(state_bound_l1 >= 0.0) || !(state_bound_l2 >= 0.0) || !std::isfinite(state_bound_l1) ||
      !std::isfinite(state_bound_l2) || state_bound_l1 + state_bound_l2 == 0.0) {
    *error = "NMPC state-bound penalties must be finite, >= 0 and not both 0 (the bounds are soft)";
    return false;
  }
  if (max_sqp_iterations < 1 || !(sqp_tolerance > 0.0)) {
    *error = "NMPC needs max_sqp_iterations >= 1 and sqp_tolerance > 0";
    return false;
  }
  return qp.IsValid(error);
}

NmpcOptions PaperNmpcOptions() {
  NmpcOptions o;
  o.state_weight << 30, 30, 10, 1, 1, 2.5;
  o.terminal_weight << 60, 60, 20, 2, 2, 5;
  o.nominal_input = NominalInput::kHover;
  return o;
}

}  // namespace proxima
