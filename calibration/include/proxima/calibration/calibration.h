#ifndef PROXIMA_CALIBRATION_CALIBRATION_H_
#define PROXIMA_CALIBRATION_CALIBRATION_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proxima/datasets/flight_log.h"

namespace proxima {

/// The vehicle parameters calibration can fit (design.md, "Throttle to
/// thrust"): F = T_max [(1 - f) u + f u^2] (V / V_ref)^2 k_c(d / R; alpha).
enum class CalibrationParameter {
  kMass,          ///< m [kg]
  kMaxThrust,     ///< T_max, collective thrust at full throttle [N]
  kThrustCurve,   ///< f, PX4's THR_MDL_FAC [-]
  kLinearDrag,    ///< d, body drag force per speed [N s/m]
  kCeilingAlpha,  ///< alpha of the momentum ceiling model [-] (needs ceiling_distance)
};
inline constexpr int kNumCalibrationParameters = 5;

/// "mass", "max_thrust", "thrust_curve", "linear_drag", "ceiling_alpha".
std::string CalibrationParameterName(CalibrationParameter parameter);
/// Parses a name as above; throws std::invalid_argument naming the choices.
CalibrationParameter ParseCalibrationParameter(const std::string& name);

/// How one parameter enters the fit.
struct ParameterSpec {
  bool fit = false;     ///< estimated, else held at `value`
  double value = 0.0;   ///< the fixed value, or the initial guess when fitted
  double lower = 0.0, upper = 0.0;  ///< bounds when fitted
  /// A Gaussian prior (mean `value`, this standard deviation); 0 for none.
  double prior_sigma = 0.0;
};

/// Which residuals measure the fit.
enum class CalibrationObjective {
  /// Output error: each segment is integrated from its measured first state
  /// with the logged inputs; residuals are the predicted minus measured
  /// position and velocity at every sample (robust to noisy velocity).
  kOutputError,
  /// Equation error: one-step velocity predictions (cheaper, noisier).
  kEquationError,
};

/// Local NLopt algorithms offered.
enum class CalibrationAlgorithm {
  kSlsqp,   ///< LD_SLSQP with exact gradients from the model's Jets (default)
  kLbfgs,   ///< LD_LBFGS, gradients as above
  kBobyqa,  ///< LN_BOBYQA, derivative-free
};

struct CalibrationOptions {
  /// Defaults: T_max and f fitted, mass, drag and alpha held. The ceiling
  /// effect is modelled only while alpha is fitted: fit logs away from a
  /// ceiling otherwise.
  std::array<ParameterSpec, kNumCalibrationParameters> parameters = DefaultParameters();
  CalibrationObjective objective = CalibrationObjective::kOutputError;
  double segment_duration = 1.0;   ///< output-error segment length [s]
  double max_gap = 0.1;            ///< a longer gap between samples starts a segment [s]
  double position_sigma = 0.005;   ///< residual weights: measurement noise [m]
  double velocity_sigma = 0.05;    ///< [m/s]
  /// V_ref of the voltage compensation (V / V_ref)^2 [V]; 0 switches it off.
  double reference_voltage = 0.0;
  /// How long before its row's time `t` a state was measured, when the log
  /// has no `t_capture` column (which, if present, gives it per row) [s].
  double measurement_latency = 0.0;
  /// Time constant of the motors' first-order response to the logged
  /// (commanded) thrust; 0 applies the command directly [s].
  double motor_time_constant = 0.02;
  double rotor_radius = 0.12;  ///< for the ceiling model [m]
  double top_offset = 0.06;    ///< vehicle top above the rotor plane [m]
  /// Ceiling fits: samples whose top is closer to the ceiling than this are
  /// in contact, where an unmodelled contact force holds the vehicle; they
  /// cut the segments [m].
  double contact_distance = 0.002;
  /// A reduced chi-square above this is a poor fit (kPoorFit) [-].
  double max_reduced_chi_square = 10.0;
  CalibrationAlgorithm algorithm = CalibrationAlgorithm::kSlsqp;
  /// A global search (NLopt GN_DIRECT_L within the bounds) before the local fit.
  bool global_start = false;
  int max_evaluations = 1000;
  double max_time = 60.0;  ///< [s]
  double relative_tolerance = 1e-10;  ///< on the parameters (xtol_rel)

  static std::array<ParameterSpec, kNumCalibrationParameters> DefaultParameters();
  bool IsValid(std::string* error) const;
  ParameterSpec& operator[](CalibrationParameter p) { return parameters[static_cast<int>(p)]; }
  const ParameterSpec& operator[](CalibrationParameter p) const {
    return parameters[static_cast<int>(p)];
  }
};

/// One flight to fit: a v1 log with `throttle` (and `voltage` for the
/// voltage compensation, `ceiling_distance` for alpha), and the payload it
/// carried on top of the vehicle's mass (a known payload change between
/// logs makes the mass identifiable).
struct CalibrationLog {
  const FlightLog* log = nullptr;
  std::string name;
  double payload = 0.0;  ///< [kg]
};

enum class CalibrationStatus {
  kConverged,         ///< NLopt met a tolerance
  kIterationLimit,    ///< max_evaluations reached (the values are usable)
  kTimeLimit,         ///< max_time reached (usable)
  kNotIdentifiable,   ///< the data cannot separate or determine the fitted parameters
  /// The fit converged but the model does not explain the logs (reduced
  /// chi-square above CalibrationOptions::max_reduced_chi_square): an
  /// unmodelled force (wind, contact) or a wrong fixed value; the values
  /// may be biased.
  kPoorFit,
  kFailure,           ///< NLopt failed (message says how); values unusable
};
std::string CalibrationStatusName(CalibrationStatus status);

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::kFailure;
  std::string message;  ///< NLopt's result and, when not identifiable, what to do
  std::array<double, kNumCalibrationParameters> values{};
  /// Standard deviations of the fitted parameters (0 for held ones): the
  /// cluster-robust (sandwich) covariance over segments, since residuals
  /// along one integrated segment are correlated.
  std::array<double, kNumCalibrationParameters> sigmas{};
  std::vector<CalibrationParameter> fitted;  ///< in the order of `correlation`
  Eigen::MatrixXd correlation;
  /// The identifiable ratio T_max / m and its standard deviation [N/kg]
  /// (from a fit with the mass held, when mass and T_max are not separable).
  double max_thrust_per_mass = 0.0, max_thrust_per_mass_sigma = 0.0;
  std::vector<std::string> at_bounds;  ///< fitted parameters that ended on a bound
  int residuals = 0, segments = 0, evaluations = 0;
  double rms_position_error = 0.0;  ///< [m] (output error)
  double rms_velocity_error = 0.0;  ///< [m/s]
  double reduced_chi_square = 0.0;
  double solve_time = 0.0;  ///< [s]

  bool IsUsable() const {
    return status == CalibrationStatus::kConverged ||
           status == CalibrationStatus::kIterationLimit ||
           status == CalibrationStatus::kTimeLimit;
  }
  double value(CalibrationParameter p) const { return values[static_cast<int>(p)]; }
  double sigma(CalibrationParameter p) const { return sigmas[static_cast<int>(p)]; }
};

/// Fits the options' parameters to the logs jointly. Throws
/// std::invalid_argument for invalid options (impossible bounds, no
/// parameter to fit) and LogFormatError naming a log that lacks what the fit
/// needs (throttle, voltage, ceiling_distance, two usable samples).
CalibrationResult Calibrate(const std::vector<CalibrationLog>& logs,
                            const CalibrationOptions& options);

/// The hover-throttle shortcut: the median throttle over the samples of a
/// log where the vehicle hovers (vertical speed and acceleration small,
/// nearly level), and T_max = m g / ((1 - f) u + f u^2) from it. nullopt if
/// the log never hovers.
std::optional<double> HoverThrottle(const FlightLog& log);
double MaxThrustFromHover(double hover_throttle, double mass, double curve);

}  // namespace proxima

#endif  // PROXIMA_CALIBRATION_CALIBRATION_H_
