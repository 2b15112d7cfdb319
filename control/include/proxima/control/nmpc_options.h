#ifndef PROXIMA_CONTROL_NMPC_OPTIONS_H_
#define PROXIMA_CONTROL_NMPC_OPTIONS_H_

#include <string>

#include <Eigen/Core>

#include "proxima/control/structured_qp.h"
#include "proxima/models/integrator_options.h"

namespace proxima {

/// The input about which the input cost is centred.
enum class NominalInput {
  kHover,        ///< [m g, 0, 0, yaw_ref]: the paper's plain hover
  kEquilibrium,  ///< the input that balances gravity, the force estimate and the rotor drag
};

/// How Table II's R = diag(30, 30, 80, 0.04) maps to the inputs.
enum class InputWeightOrder {
  kPaper,      ///< as printed, on [thrust, roll, pitch, yaw]
  kSymmetric,  ///< on [roll, pitch, thrust, yaw]: equal roll and pitch weights
};

/// "hover"/"equilibrium", "paper"/"symmetric"; throw std::invalid_argument.
NominalInput ParseNominalInput(const std::string& name);
InputWeightOrder ParseInputWeightOrder(const std::string& name);

/// Options of the NMPC. Weights are cost weights on squared errors; the
/// thrust's weight and bounds are in units of m g (the reading of the
/// paper's "0.5 <= Fz <= 1.5 (mg)": in newtons R's 30 or 80 make a 0.4 s
/// horizon very sluggish).
struct NmpcOptions {
  int horizon = 40;  ///< shooting intervals N [-]
  double dt = 0.01;  ///< interval [s]
  IntegratorKind integrator = IntegratorKind::kGaussLegendre4;
  int integrator_steps = 2;
  Eigen::Matrix<double, 6, 1> state_weight;     ///< Q on [p, v]
  Eigen::Matrix<double, 6, 1> terminal_weight;  ///< S on [p, v]
  /// R, four entries in the order given by input_weight_order.
  Eigen::Vector4d input_weight = Eigen::Vector4d(30, 30, 80, 0.04);
  /// As printed (thrust 30): the symmetric reading puts 80 on the thrust,
  /// which overshoots the climb by 5 cm and is sucked up even at 16 cm.
  InputWeightOrder input_weight_order = InputWeightOrder::kPaper;
  double min_thrust = 0.5;  ///< [m g]
  double max_thrust = 1.5;  ///< [m g]
  double max_tilt = 0.5;    ///< bound on |roll| and |pitch| [rad]
  /// Bound on |yaw - yaw reference| [rad]: tight, because Table II weighs
  /// yaw by only 0.04 and the attitude loop turns yaw slowly.
  double max_yaw_error = 0.05;
  NominalInput nominal_input = NominalInput::kEquilibrium;
  /// Soft bounds on the predicted states [p, v] (world frame, z up) of
  /// nodes 1..N, e.g. z <= ceiling - clearance or a speed limit; +-infinity
  /// (the default) for none. A violation s costs state_bound_l1 s +
  /// 1/2 state_bound_l2 s^2 per component [per m or m/s, and squared]: soft,
  /// so a disturbance past a bound never makes the QP infeasible, and exact
  /// (no violation where one can be avoided) while state_bound_l1 exceeds
  /// the bound's multiplier.
  Eigen::Matrix<double, 6, 1> state_lower, state_upper;
  double state_bound_l1 = 1e3;
  double state_bound_l2 = 1e4;
  /// SQP iterations per control step: 1 is the real-time iteration; more
  /// iterate until the step is below sqp_tolerance.
  int max_sqp_iterations = 1;
  double sqp_tolerance = 1e-9;
  QpOptions qp;

  NmpcOptions();
  bool IsValid(std::string* error) const;
  /// R on [thrust, roll, pitch, yaw], thrust per (m g)^2.
  Eigen::Vector4d InputWeightInInputOrder() const;
};

/// Table II of the paper (Q, R, S, thrust bounds), R in the printed order,
/// nominal input the plain hover.
NmpcOptions PaperNmpcOptions();

}  // namespace proxima

#endif  // PROXIMA_CONTROL_NMPC_OPTIONS_H_
