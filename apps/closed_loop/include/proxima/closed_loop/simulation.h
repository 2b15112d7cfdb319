#ifndef PROXIMA_CLOSED_LOOP_SIMULATION_H_
#define PROXIMA_CLOSED_LOOP_SIMULATION_H_

#include <memory>
#include <string>
#include <vector>

#include "proxima/closed_loop/ceiling_approach.h"
#include "proxima/control/attitude_controller.h"
#include "proxima/control/nmpc_options.h"
#include "proxima/control/outer_loop.h"
#include "proxima/control/position_pid.h"
#include "proxima/datasets/flight_log.h"
#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/force_estimator.h"
#include "proxima/models/motion_capture.h"
#include "proxima/models/multirotor_plant.h"
#include "proxima/models/statistics.h"

namespace proxima {

/// Which outer-loop controller flies the vehicle.
enum class ControllerKind {
  kPid,        ///< the PX4-like cascade
  kNmpc,       ///< nominal NMPC (no force)
  kForceNmpc,  ///< NMPC with the NMHE's force from force_switch_time on
};

/// Parses "pid", "nmpc" or "force-nmpc"; throws std::invalid_argument.
ControllerKind ParseControllerKind(const std::string& name);
std::string ControllerKindName(ControllerKind kind);
std::vector<std::string> ControllerKindNames();

/// What the NMPCs predict of the external force over their horizon.
enum class NmpcForcePrediction {
  kConstant,   ///< the force estimate held (the paper's)
  kProximity,  ///< the ceiling's pull at each node's predicted height, plus the estimate of the
               ///< rest
};

/// Parses "constant" or "proximity"; throws std::invalid_argument.
NmpcForcePrediction ParseNmpcForcePrediction(const std::string& name);
std::string NmpcForcePredictionName(NmpcForcePrediction prediction);
std::vector<std::string> NmpcForcePredictionNames();

/// Which force estimator runs on the motion-capture stream and the
/// commands: the controller's default (none for the PID, the MHE for the
/// NMPCs, as in the paper), none, the MHE or the EKF.
enum class FlightEstimator { kDefault, kNone, kMhe, kEkf };
/// "default", "none", "mhe", "ekf"; the parser throws std::invalid_argument.
FlightEstimator ParseFlightEstimator(const std::string& name);
std::string FlightEstimatorName(FlightEstimator estimator);
std::vector<std::string> FlightEstimatorNames();

/// A closed-loop flight under a ceiling (docs/design.md, "Physics of the simulator").
struct SimulationOptions {
  PlantOptions plant;
  MotionCaptureOptions mocap;
  AttitudeControllerOptions attitude;
  PositionPidOptions pid;
  NmpcOptions nmpc;
  /// The force estimator and its options. The Force-NMPC and a PID with an
  /// estimator use its estimate; the nominal NMPC only logs it.
  FlightEstimator force_estimator = FlightEstimator::kDefault;
  EstimatorOptions estimator = FastEstimatorOptions();
  /// The force estimate is used from this time on [s] (the paper's switch
  /// from the nominal NMPC); 0 uses it throughout.
  double force_switch_time = 0.0;
  CeilingApproach approach;
  ControllerKind controller = ControllerKind::kPid;
  double duration = 14.0;          ///< [s]
  double plant_rate = 1000.0;      ///< plant and attitude loop [Hz]
  double controller_rate = 100.0;  ///< outer loop and log rows [Hz]
  /// A step of external force (world frame) applied from force_step_time
  /// on, on top of plant.disturbance; for testing estimators [N, s].
  Eigen::Vector3d force_step = Eigen::Vector3d::Zero();
  double force_step_time = 0.0;
  /// A sinusoidal external force (world frame) of these amplitudes at
  /// force_sine_frequency, on top of the rest, from t = 0 [N, Hz].
  Eigen::Vector3d force_sine_amplitude = Eigen::Vector3d::Zero();
  double force_sine_frequency = 0.0;
  /// Log `throttle` (through the inverse of plant.vehicle.thrust_model,
  /// with the battery voltage) instead of `thrust`, as a PX4 log holds it.
  bool log_throttle = false;
  /// Log the rotors' free-air thrust k_f sum(w^2) (as from measured motor
  /// speeds) plus white noise of rotor_thrust_noise, instead of the
  /// commanded thrust [-, N].
  bool log_rotor_thrust = false;
  double rotor_thrust_noise = 0.0;
  /// Model errors, for flying under mismatch: the mass the controller and
  /// the estimator assume (0: the vehicle's) [kg], and the collective thrust
  /// the rotors deliver per newton commanded (a thrust-map error) [-].
  double model_mass = 0.0;
  double delivered_thrust_scale = 1.0;
  /// Compensate the motion capture's latency, known from its time stamps:
  /// the outer loop sees each frame predicted to the tick
  /// (DelayCompensatedOuterLoop), and the force estimator gets it at its
  /// capture time with the thrust then commanded. Off: the paper's loop,
  /// which uses the frame as it arrives.
  bool delay_compensation = false;
  /// What the NMPCs predict of the force. kProximity: they know the ceiling
  /// (its height, the plant's model form, alpha nmpc_alpha, the vehicle's
  /// rotors: NonlinearMpc::SetCeiling), and the force estimator estimates
  /// what the ceiling does not explain, its thrust measurement the command
  /// times CeilingThrustGain at the measured height and attitude (the log's
  /// fx_est, fy_est, fz_est are then that rest).
  NmpcForcePrediction nmpc_force = NmpcForcePrediction::kConstant;
  /// The alpha the NMPC believes (kProximity): 0 for the plant's [-].
  double nmpc_alpha = 0.0;
  /// The flight ended stuck if the top stayed within this of the ceiling
  /// for 90 % of the last second: a vehicle pressed against it bounces by
  /// micrometres, so contact alone is too strict [m].
  double stuck_distance = 1e-3;
  /// Control is lost when the tilt (angle of the body z axis from the
  /// vertical) exceeds this at any time [rad].
  double lost_control_tilt = 1.0;

  bool IsValid(std::string* error) const;
};

/// What follows from the vehicle and the rates, set in the options: the
/// force estimator the fast preset for the vehicle's mass (the Force-NMPC's
/// default) and the NMPC's interval the control period. Call after setting
/// the vehicle and controller_rate, before adjusting the estimator.
void ApplyVehicleDefaults(SimulationOptions* options);

/// The NMPC's soft height bound: the vehicle's top at least `clearance`
/// below the ceiling [m].
void SetNmpcClearance(SimulationOptions* options, double clearance);

/// Outcome of a flight; errors are of the true distance while holding.
struct SimulationSummary {
  double hold_start = 0.0;           ///< [s]
  double mean_distance_error = 0.0;  ///< true minus commanded distance [m]
  double std_distance_error = 0.0;   ///< [m]
  double mean_position_error = 0.0;  ///< Euclidean, as the paper's Fig. 6 [m]
  double std_position_error = 0.0;   ///< [m]
  double contact_time = 0.0;         ///< total time touching the ceiling [s]
  /// Within stuck_distance of the ceiling during at least 90 % of the last
  /// second of the flight.
  bool ended_stuck = false;
  double max_tilt = 0.0;           ///< over the flight [rad]
  bool lost_control = false;       ///< max_tilt beyond lost_control_tilt
  double mean_hold_power = 0.0;    ///< electrical, while holding [W]
  double mean_hold_current = 0.0;  ///< [A]
  double mean_hover_power = 0.0;   ///< during the initial hover [W]
  int mocap_frames = 0;
  int mocap_dropped = 0;
  int saturated_steps = 0;       ///< plant steps whose allocation saturated
  Percentiles nmpc_time;         ///< the outer loop's per tick (NMPC feedback + preparation) [s]
  Percentiles mhe_time;          ///< the force estimator's per tick (MHE or EKF) [s]
  int controller_fallbacks = 0;  ///< NMPC steps that applied the fallback input
  int estimator_failures = 0;    ///< estimator updates that failed (the last estimate kept)
};

struct SimulationResult {
  /// v1 log at the controller rate, with the truth columns and extras:
  /// x_ref,y_ref,z_ref, x_true,y_true,z_true, power, contact, t_capture,
  /// fx_est,fy_est,fz_est (NaN without an estimator), and thrust_true (the
  /// rotors' free-air thrust k_f sum(w^2), what the logged thrust stands
  /// for); `# thrust_source:` says whether `thrust` is the set-point or
  /// measured (log_rotor_thrust).
  FlightLog log;
  SimulationSummary summary;
  SimulationOptions options;  ///< what it flew with

  /// The report `proxima simulate` prints: distance and position errors,
  /// contact, tilt, power, motion capture, solver times.
  std::string FullReport() const;
};

/// Whether the flight runs a force estimator (force_estimator, or by
/// default the NMPCs' MHE; a PID has none by default).
bool HasForceEstimator(const SimulationOptions& options);

/// For studies that fly several controllers under one set of options (the
/// experiments, the Monte Carlo): delay compensation, which predicts with
/// the force estimate, stays on for the flights that have one; a flight
/// without one (the PID by default) flies the paper's loop, where
/// Simulate would refuse it.
void KeepDelayCompensationWhereEstimated(SimulationOptions* options);

/// Runs one flight. Throws std::invalid_argument for invalid options.
SimulationResult Simulate(const SimulationOptions& options);

/// The stages of a flight a caller supplies: sensor -> force estimator
/// (may be null) -> outer loop -> attitude loop and mixer -> plant.
struct FlightStages {
  OuterLoopController* controller = nullptr;
  ForceEstimator* estimator = nullptr;
  /// The reference the outer loop tracks; empty for the options' approach.
  ReferenceTrajectory reference;
};

/// Runs one flight with the caller's stages (the options' controller and
/// estimator choices are not used). Throws std::invalid_argument for
/// invalid options or no controller.
SimulationResult Simulate(const SimulationOptions& options, const FlightStages& stages);

}  // namespace proxima

#endif  // PROXIMA_CLOSED_LOOP_SIMULATION_H_
