#ifndef PROXIMA_CALIBRATION_CALIBRATION_H_
#define PROXIMA_CALIBRATION_CALIBRATION_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proxima/datasets/flight_log.h"
#include "proxima/models/proximity_effect.h"

namespace proxima {

/// The vehicle parameters calibration can fit (docs/design.md, "Throttle to
/// thrust"): F = T_max [(1 - f) u + f u^2] (V / V_ref)^2 k_c(d / R; alpha).
enum class CalibrationParameter {
  kMass,            ///< m [kg]
  kMaxThrust,       ///< T_max, collective thrust at full throttle [N]
  kThrustCurve,     ///< f, PX4's THR_MDL_FAC [-]
  kDragHorizontal,  ///< k_h, rotor drag along body x and y [N s/m] (RotorDrag)
  kDragVertical,    ///< k_v, rotor drag along body z [N s/m]
  kCeilingAlpha,    ///< alpha of the momentum ceiling model [-] (needs ceiling_distance)
};
inline constexpr int kNumCalibrationParameters = 6;

/// "mass", "max_thrust", "thrust_curve", "drag_horizontal", "drag_vertical",
/// "ceiling_alpha".
std::string CalibrationParameterName(CalibrationParameter parameter);
/// Parses a name as above; throws std::invalid_argument naming the choices.
CalibrationParameter ParseCalibrationParameter(const std::string& name);

/// How one parameter enters the fit.
struct ParameterSpec {
  bool fit = false;                 ///< estimated, else held at `value`
  double value = 0.0;               ///< the fixed value, or the initial guess when fitted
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
  /// Prediction error with a nuisance force: an external force the model
  /// does not explain (wind, a tether) is white noise plus a random walk
  /// plus an integrated random walk per axis, tracked by a Kalman filter on [p, v, F, dF]
  /// through each log; residuals are the
  /// filter's whitened innovations and the measurement noise and the
  /// force's random-walk level are fitted by maximum likelihood, in turns
  /// with the parameters. The thrust map is then identified from how the
  /// motion answers the throttle faster than the force can wander; the
  /// result says how much of each parameter's information that leaves.
  kPredictionError,
};

/// The noise levels of the prediction-error objective, for the horizontal
/// axes (index 0) and the vertical one (index 1).
struct NuisanceNoiseLevels {
  std::array<double, 2> position{};  ///< measurement noise [m]
  std::array<double, 2> velocity{};  ///< measurement noise [m/s]
  /// White noise on the force (thrust ripple, turbulence) [N sqrt(s)].
  std::array<double, 2> force_white_noise{};
  std::array<double, 2> force_random_walk{};  ///< the force's random walk [N/sqrt(s)]
  /// The random walk of the force's rate [N/s/sqrt(s)]: with it the force
  /// also drifts smoothly, as a gust does.
  std::array<double, 2> force_rate_random_walk{};
};

/// "output-error", "equation-error", "prediction-error"; the parser throws
/// std::invalid_argument naming the choices, which the list gives.
std::string CalibrationObjectiveName(CalibrationObjective objective);
CalibrationObjective ParseCalibrationObjective(const std::string& name);
std::vector<std::string> CalibrationObjectiveNames();

/// Local NLopt algorithms offered.
enum class CalibrationAlgorithm {
  kSlsqp,   ///< LD_SLSQP with exact gradients from the model's Jets (default)
  kLbfgs,   ///< LD_LBFGS, gradients as above
  kBobyqa,  ///< LN_BOBYQA, derivative-free
};
/// "slsqp", "lbfgs", "bobyqa"; as the objective's names.
std::string CalibrationAlgorithmName(CalibrationAlgorithm algorithm);
CalibrationAlgorithm ParseCalibrationAlgorithm(const std::string& name);
std::vector<std::string> CalibrationAlgorithmNames();

struct CalibrationOptions {
  /// Defaults: T_max and f fitted, mass, drag and alpha held. The ceiling
  /// effect is modelled only while alpha is fitted: fit logs away from a
  /// ceiling otherwise.
  std::array<ParameterSpec, kNumCalibrationParameters> parameters = DefaultParameters();
  CalibrationObjective objective = CalibrationObjective::kOutputError;
  double segment_duration = 1.0;  ///< output-error segment length [s]
  double max_gap = 0.1;           ///< a longer gap between samples starts a segment [s]
  /// Residual weights: measurement noise (the prediction-error objective's
  /// first guess of it) [m].
  double position_sigma = 0.005;
  double velocity_sigma = 0.05;  ///< [m/s]
  /// The prediction-error objective's first guess of the force's random
  /// walk [N/sqrt(s)]; 0 takes 5 % of the vehicle's weight.
  double force_random_walk = 0.0;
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
  /// Centre to rotor of the quad-X: the ceiling model puts each rotor at
  /// its own distance, as the tilt does [m].
  double arm_length = 0.225;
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
  double max_time = 60.0;             ///< [s]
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
  kConverged,        ///< NLopt met a tolerance
  kIterationLimit,   ///< max_evaluations reached (the values are usable)
  kTimeLimit,        ///< max_time reached (usable)
  kNotIdentifiable,  ///< the data cannot separate or determine the fitted parameters
  /// The fit converged but the model does not explain the logs (reduced
  /// chi-square above CalibrationOptions::max_reduced_chi_square): an
  /// unmodelled force (wind, contact) or a wrong fixed value; the values
  /// may be biased.
  kPoorFit,
  kFailure,  ///< NLopt failed (message says how); values unusable
};
std::string CalibrationStatusName(CalibrationStatus status);

/// Ceiling fits (output and equation error): the momentum form (alpha
/// fitted) against the inverted Cheeseman-Bennett form (no alpha; the other
/// fitted parameters refitted).
struct CeilingFormComparison {
  /// Evidence above this decides between the forms.
  static constexpr double kDecisive = 10.0;
  CeilingModel preferred = CeilingModel::kNone;               ///< kNone: not compared
  double momentum_chi_square = 0.0, stress_chi_square = 0.0;  ///< weighted sums of squares
  /// The chi-square difference in units of the better fit's reduced
  /// chi-square, less Akaike's penalty of 2 for alpha, in favour of
  /// `preferred`.
  double evidence = 0.0;
};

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
  /// RMS of the residuals (prediction error: of the filter's innovations)
  /// [m] (output and prediction error).
  double rms_position_error = 0.0;
  double rms_velocity_error = 0.0;  ///< [m/s]
  double reduced_chi_square = 0.0;
  double solve_time = 0.0;  ///< [s]
  /// Prediction error only: the fitted noise levels; per parameter (0 for
  /// held ones), the share of its information the nuisance force leaves
  /// (its variance with the force held at zero over its variance with the
  /// force free: 1 = the force costs nothing, near 0 = the force explains
  /// what the parameter would); the rounds of noise and parameter fits.
  NuisanceNoiseLevels noise_levels;
  std::array<double, kNumCalibrationParameters> information_retained{};
  int noise_rounds = 0;
  CeilingFormComparison ceiling_forms;

  bool IsUsable() const {
    return status == CalibrationStatus::kConverged ||
           status == CalibrationStatus::kIterationLimit || status == CalibrationStatus::kTimeLimit;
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

/// The hover-throttle shortcut's hover throttle: EstimateHoverThrottle
/// (proxima/datasets/hover_throttle.h) of the log at the throttle map's
/// curve f, leaving out where the log's `ceiling_distance` is under 0.4 m;
/// T_max = m g / ((1 - f) u + f u^2) from it. nullopt if the log has too
/// little flight.
std::optional<double> HoverThrottle(const FlightLog& log, double curve);
double MaxThrustFromHover(double hover_throttle, double mass, double curve);

}  // namespace proxima

#endif  // PROXIMA_CALIBRATION_CALIBRATION_H_
