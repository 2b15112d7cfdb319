#include "proxima/closed_loop/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "proxima/control/control_allocator.h"
#include "proxima/control/delay_compensation.h"
#include "proxima/control/nmpc_outer_loop.h"
#include "proxima/datasets/flight_log_schema.h"
#include "proxima/models/constants.h"
#include "proxima/models/name_table.h"
#include "proxima/models/rotation.h"

namespace proxima {
namespace {

// Running mean and variance (Welford).
class RunningStats {
 public:
  void Add(double v) {
    ++n_;
    const double d = v - mean_;
    mean_ += d / n_;
    m2_ += d * (v - mean_);
  }
  double mean() const { return mean_; }
  double stddev() const { return n_ > 1 ? std::sqrt(m2_ / (n_ - 1)) : 0.0; }

 private:
  long n_ = 0;
  double mean_ = 0.0, m2_ = 0.0;
};

const std::vector<std::string>& LogColumns() {
  // A table, several names a line.
  // clang-format off
  static const std::vector<std::string> columns = {
      "t",       "x",       "y",       "z",         "vx",      "vy",
      "vz",      "roll",    "pitch",   "yaw",       "thrust",  "voltage",
      "current", "fx_true", "fy_true", "fz_true",   "ceiling_distance",
      "x_ref",   "y_ref",   "z_ref",   "x_true",    "y_true",  "z_true",
      "power",   "contact", "t_capture", "fx_est", "fy_est", "fz_est",
      "thrust_true"};
  // clang-format on
  return columns;
}

const NameTable<ControllerKind> kControllerNames = {{"pid", ControllerKind::kPid},
                                                    {"nmpc", ControllerKind::kNmpc},
                                                    {"force-nmpc", ControllerKind::kForceNmpc}};
const NameTable<FlightEstimator> kEstimatorNames = {{"default", FlightEstimator::kDefault},
                                                    {"none", FlightEstimator::kNone},
                                                    {"mhe", FlightEstimator::kMhe},
                                                    {"ekf", FlightEstimator::kEkf}};

const NameTable<NmpcForcePrediction> kNmpcForceNames = {
    {"constant", NmpcForcePrediction::kConstant}, {"proximity", NmpcForcePrediction::kProximity}};

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

ControllerKind ParseControllerKind(const std::string& name) {
  return ParseName(name, kControllerNames, "controller");
}
std::string ControllerKindName(ControllerKind kind) { return NameOf(kind, kControllerNames); }
std::vector<std::string> ControllerKindNames() { return NamesOf(kControllerNames); }

FlightEstimator ParseFlightEstimator(const std::string& name) {
  return ParseName(name, kEstimatorNames, "force estimator");
}
std::string FlightEstimatorName(FlightEstimator estimator) {
  return NameOf(estimator, kEstimatorNames);
}
std::vector<std::string> FlightEstimatorNames() { return NamesOf(kEstimatorNames); }

NmpcForcePrediction ParseNmpcForcePrediction(const std::string& name) {
  return ParseName(name, kNmpcForceNames, "NMPC force prediction");
}
std::string NmpcForcePredictionName(NmpcForcePrediction prediction) {
  return NameOf(prediction, kNmpcForceNames);
}
std::vector<std::string> NmpcForcePredictionNames() { return NamesOf(kNmpcForceNames); }

namespace {

// What the NMPC knows of the ceiling (kProximity with an NMPC), else none.
std::optional<CeilingKnowledge> NmpcCeiling(const SimulationOptions& options) {
  if (options.nmpc_force != NmpcForcePrediction::kProximity ||
      options.controller == ControllerKind::kPid) {
    return std::nullopt;
  }
  CeilingKnowledge c;
  c.height = options.plant.ceiling_height;
  c.proximity = options.plant.proximity;
  if (options.nmpc_alpha > 0.0) c.proximity.alpha = options.nmpc_alpha;
  c.rotor_radius = options.plant.vehicle.rotor_radius;
  c.arm_length = options.plant.vehicle.arm_length;
  return c;
}

// The estimator a flight runs: kDefault is none for the PID, the MHE for the NMPCs.
FlightEstimator ResolvedEstimator(const SimulationOptions& options) {
  if (options.force_estimator != FlightEstimator::kDefault) return options.force_estimator;
  return options.controller == ControllerKind::kPid ? FlightEstimator::kNone
                                                    : FlightEstimator::kMhe;
}

}  // namespace

bool HasForceEstimator(const SimulationOptions& options) {
  return ResolvedEstimator(options) != FlightEstimator::kNone;
}

void KeepDelayCompensationWhereEstimated(SimulationOptions* options) {
  options->delay_compensation = options->delay_compensation && HasForceEstimator(*options);
}

bool SimulationOptions::IsValid(std::string* error) const {
  if (!plant.IsValid(error) || !mocap.IsValid(error) || !attitude.IsValid(error) ||
      !pid.IsValid(error) || !approach.IsValid(error) || !nmpc.IsValid(error) ||
      !estimator.IsValid(error)) {
    return false;
  }
  if (estimator.model.accelerometer) {
    *error = "the simulated flight's estimator has no accelerometer to measure";
    return false;
  }
  if (nmpc_force == NmpcForcePrediction::kProximity && controller == ControllerKind::kPid) {
    *error = "the proximity force prediction is the NMPC's: the pid flight has none";
    return false;
  }
  if (!(nmpc_alpha >= 0.0) || !std::isfinite(nmpc_alpha)) {
    *error = "nmpc_alpha must be >= 0 (0: the plant's)";
    return false;
  }
  // Predicting with no force (a PID without an estimator, whose integrator
  // holds the force) biases the prediction by the force the loop cancels.
  if (delay_compensation && !HasForceEstimator(*this)) {
    *error = "delay compensation predicts with the force estimate: the " +
             ControllerKindName(controller) +
             " flight has no force estimator (give it one, simulate --estimator mhe, or fly it "
             "uncompensated)";
    return false;
  }
  if (controller != ControllerKind::kPid && std::abs(nmpc.dt * controller_rate - 1.0) > 1e-9) {
    *error = "the NMPC's dt must be the control period 1 / controller_rate";
    return false;
  }
  if (!plant.has_ceiling) {
    *error = "the ceiling approach needs a ceiling (plant.has_ceiling)";
    return false;
  }
  if (log_throttle && log_rotor_thrust) {
    *error = "log_throttle and log_rotor_thrust exclude each other";
    return false;
  }
  if (!(rotor_thrust_noise >= 0.0) || !std::isfinite(rotor_thrust_noise)) {
    *error = "rotor_thrust_noise must be >= 0 N";
    return false;
  }
  if (log_throttle && !plant.vehicle.thrust_model.IsValid(error)) {
    *error = "log_throttle needs the vehicle's thrust model: " + *error;
    return false;
  }
  if (!(stuck_distance >= 0.0) || !(lost_control_tilt > 0.0)) {
    *error = "stuck_distance must be >= 0 and lost_control_tilt > 0";
    return false;
  }
  if (!force_step.allFinite() || !std::isfinite(force_step_time)) {
    *error = "force_step and force_step_time must be finite";
    return false;
  }
  if (!force_sine_amplitude.allFinite() || !(force_sine_frequency >= 0.0) ||
      !std::isfinite(force_sine_frequency)) {
    *error = "force_sine_amplitude must be finite and force_sine_frequency >= 0 Hz";
    return false;
  }
  if (!(duration > 0.0) || !(plant_rate > 0.0) || !(controller_rate > 0.0)) {
    *error = "duration, plant_rate and controller_rate must be > 0";
    return false;
  }
  const double ratio = plant_rate / controller_rate;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0) {
    *error = "plant_rate must be a whole multiple of controller_rate, got " +
             std::to_string(plant_rate) + " / " + std::to_string(controller_rate);
    return false;
  }
  if (!(model_mass >= 0.0) || !std::isfinite(model_mass)) {
    *error = "model_mass must be >= 0 kg (0: the vehicle's), got " + std::to_string(model_mass);
    return false;
  }
  if (!(delivered_thrust_scale > 0.0) || !std::isfinite(delivered_thrust_scale)) {
    *error = "delivered_thrust_scale must be > 0, got " + std::to_string(delivered_thrust_scale);
    return false;
  }
  const double start_z = plant.ceiling_height - plant.vehicle.top_offset - approach.start_distance;
  if (!(start_z > plant.ground_height)) {
    *error =
        "the start position (start_distance below the ceiling) is not "
        "above the ground";
    return false;
  }
  return true;
}

SimulationResult Simulate(const SimulationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const VehicleParameters& vehicle = options.plant.vehicle;
  const double mass = options.model_mass > 0.0 ? options.model_mass : vehicle.mass;
  std::unique_ptr<OuterLoopController> controller;
  if (options.controller == ControllerKind::kPid) {
    controller = std::make_unique<PidOuterLoop>(options.pid, mass, options.force_switch_time);
  } else {
    controller = std::make_unique<NmpcOuterLoop>(options.nmpc, mass, vehicle.drag,
                                                 options.controller == ControllerKind::kForceNmpc,
                                                 options.force_switch_time, NmpcCeiling(options));
  }
  if (options.delay_compensation) {
    controller = std::make_unique<DelayCompensatedOuterLoop>(std::move(controller), mass,
                                                             vehicle.drag, NmpcCeiling(options));
  }
  const FlightEstimator kind = ResolvedEstimator(options);
  std::unique_ptr<ForceEstimator> estimator;
  if (kind != FlightEstimator::kNone) {
    estimator = MakeForceEstimator(
        kind == FlightEstimator::kEkf ? EstimatorKind::kEkf : EstimatorKind::kMhe,
        options.estimator, mass, vehicle.drag);
  }
  return Simulate(options, FlightStages{controller.get(), estimator.get(), {}});
}

SimulationResult Simulate(const SimulationOptions& options, const FlightStages& stages) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!stages.controller) throw std::invalid_argument("a flight needs an outer-loop controller");
  OuterLoopController& controller = *stages.controller;
  const VehicleParameters& vehicle = options.plant.vehicle;
  const double ceiling = options.plant.ceiling_height;
  const CeilingApproach& approach = options.approach;
  const double top_offset = vehicle.top_offset;
  const ReferenceTrajectory reference_at =
      stages.reference ? stages.reference
                       : ReferenceTrajectory([&approach, ceiling, top_offset](double t) {
                           return approach.ReferenceAt(t, ceiling, top_offset);
                         });

  const PositionReference start = reference_at(0.0);
  PlantOptions plant_options = options.plant;
  if (!options.force_step.isZero() || !options.force_sine_amplitude.isZero()) {
    const auto base = options.plant.disturbance;
    const Eigen::Vector3d step = options.force_step, sine = options.force_sine_amplitude;
    const double step_time = options.force_step_time;
    const double omega = 2.0 * M_PI * options.force_sine_frequency;
    plant_options.disturbance = [base, step, step_time, sine, omega](double t) -> Eigen::Vector3d {
      Eigen::Vector3d f = base ? base(t) : Eigen::Vector3d::Zero();
      if (t >= step_time) f += step;
      return f + sine * std::sin(omega * t);
    };
  }
  MultirotorPlant plant(plant_options, MultirotorPlant::HoverState(vehicle, start.position));
  MotionCaptureSensor mocap(options.mocap);
  AttitudeController attitude(options.attitude, vehicle.inertia);
  const ControlAllocator allocator(vehicle);

  SimulationResult result;
  result.options = options;
  FlightLog& log = result.log;
  for (const std::string& name : LogColumns()) {
    log.AddColumn(name == "thrust" && options.log_throttle ? "throttle" : name);
  }
  log.SetMetadata(kMassMetadataKey, std::to_string(vehicle.mass));
  log.SetMetadata("controller", ControllerKindName(options.controller));
  log.SetMetadata("ceiling_height_m", std::to_string(ceiling));
  log.SetMetadata("target_distance_m", std::to_string(approach.target_distance));
  log.SetMetadata("ceiling_model", CeilingModelName(options.plant.proximity.ceiling_model));
  log.SetMetadata("seed", std::to_string(options.mocap.seed));
  log.SetMetadata("hold_start_s", std::to_string(approach.HoldStart()));
  log.SetMetadata(kThrustSourceMetadataKey, options.log_rotor_thrust ? "measured" : "setpoint");
  if (options.controller == ControllerKind::kForceNmpc) {
    log.SetMetadata("force_switch_time_s", std::to_string(options.force_switch_time));
  }

  const double dt = 1.0 / options.plant_rate;
  const long steps = std::lround(options.duration * options.plant_rate);
  const long controller_every = std::lround(options.plant_rate / options.controller_rate);
  const double controller_dt = controller_every * dt;
  const long last_second_start = steps - std::lround(options.plant_rate);
  long last_second_pinned = 0;

  Eigen::Vector4d u(vehicle.mass * kGravity, 0.0, 0.0, approach.yaw);
  // The thrust a row logs: commanded, through the throttle map, or measured.
  std::mt19937_64 thrust_rng(options.mocap.seed ^ 0x7468727573747ULL);
  std::normal_distribution<double> thrust_noise(0.0, options.rotor_thrust_noise);
  // The rotors' free-air thrust k_f sum(w^2) [N].
  auto rotor_thrust = [&] {
    return vehicle.thrust_coefficient * plant.state().rotor_speeds.squaredNorm();
  };
  auto logged_thrust = [&](double voltage) {
    if (options.log_throttle) return vehicle.thrust_model.Throttle(u[0], voltage);
    if (!options.log_rotor_thrust) return u[0];
    return rotor_thrust() + (options.rotor_thrust_noise > 0.0 ? thrust_noise(thrust_rng) : 0.0);
  };
  RunningStats distance_error, position_error, hold_power, hold_current, hover_power;
  SimulationSummary& summary = result.summary;
  summary.hold_start = approach.HoldStart();

  std::optional<Eigen::Vector3d> force;  // the newest good estimate
  CommandHistory commands;               // u as applied, for delay compensation
  const std::optional<CeilingKnowledge> nmpc_ceiling = NmpcCeiling(options);
  std::optional<double> last_height;  // of the newest frame [m]
  double last_estimate_time = -std::numeric_limits<double>::infinity();
  std::vector<double> estimator_times;
  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    mocap.Observe(t, plant.state());
    if (k % controller_every == 0) {
      const std::optional<MotionCaptureSample> frame = mocap.Latest(t);
      if (frame) {
        last_height = frame->position.z();
        // Sensor -> outer loop -> force estimator (the frame and the command
        // just computed, as a log holds them) -> the outer loop's
        // preparation of the next tick.
        u = controller.Feedback(t, *frame, reference_at, controller_dt);
        // With delay compensation the estimator gets the frame at its
        // capture, with the thrust that drove the vehicle then; none before
        // the first command, and a frame already seen (after dropped ones)
        // tells it nothing new.
        double estimate_time = t, thrust = u[0];
        if (options.delay_compensation) {
          commands.Add(t, u);
          commands.DropBefore(frame->capture_time);
          const std::optional<Eigen::Vector4d> then = commands.At(frame->capture_time);
          estimate_time = then ? frame->capture_time : last_estimate_time;
          if (then) thrust = (*then)[0];
        }
        if (stages.estimator && estimate_time > last_estimate_time) {
          last_estimate_time = estimate_time;
          // Under a known ceiling, the thrust the rotors give there: the
          // estimate is the rest.
          if (nmpc_ceiling) {
            thrust *= CeilingThrustGain(*nmpc_ceiling, frame->position.z(), frame->euler.x(),
                                        frame->euler.y());
          }
          ForceEstimator::Measurement y;
          y << frame->position, frame->velocity, thrust, frame->euler;
          const auto update_start = std::chrono::steady_clock::now();
          const EstimatorSummary estimate = stages.estimator->Update(estimate_time, y);
          estimator_times.push_back(Seconds(update_start));
          if (estimate.status == EstimatorStatus::kSolverFailure) {
            ++summary.estimator_failures;
          } else {
            force = estimate.state.segment<3>(state::kForce);
          }
        }
        controller.Prepare(t + controller_dt, force, reference_at);
        const PositionReference reference = reference_at(t);
        const Eigen::Vector3d logged_force =
            force.value_or(Eigen::Vector3d::Constant(std::nan("")));
        const PlantOutputs& out = plant.outputs();
        const PlantState& s = plant.state();
        log.AppendRow({t,
                       frame->position.x(),
                       frame->position.y(),
                       frame->position.z(),
                       frame->velocity.x(),
                       frame->velocity.y(),
                       frame->velocity.z(),
                       frame->euler.x(),
                       frame->euler.y(),
                       frame->euler.z(),
                       logged_thrust(out.battery.voltage),
                       out.battery.voltage,
                       out.battery.current,
                       out.external_force.x(),
                       out.external_force.y(),
                       out.external_force.z(),
                       out.ceiling_distance,
                       reference.position.x(),
                       reference.position.y(),
                       reference.position.z(),
                       s.position.x(),
                       s.position.y(),
                       s.position.z(),
                       out.electrical_power,
                       out.ceiling_contact ? 1.0 : 0.0,
                       frame->capture_time,
                       logged_force.x(),
                       logged_force.y(),
                       logged_force.z(),
                       rotor_thrust()});
      }
    }
    const Eigen::Quaterniond desired = QuaternionFromEulerZyx(u[1], u[2], u[3]);
    const Eigen::Vector3d torque =
        attitude.Update(desired, plant.state().attitude, plant.state().body_rates, dt);
    // Under a known ceiling the mixer evens out the rotors' gains there (at
    // the newest frame's height and the attitude the attitude loop has).
    const double thrust = options.delivered_thrust_scale * u[0];
    const Allocation allocation =
        nmpc_ceiling && last_height
            ? allocator.Allocate(
                  thrust, torque,
                  CeilingRelativeRotorGains(*nmpc_ceiling, *last_height, plant.state().attitude))
            : allocator.Allocate(thrust, torque);
    if (allocation.saturated) ++summary.saturated_steps;
    plant.Step(allocation.rotor_speeds, dt);

    const PlantOutputs& out = plant.outputs();
    const double t_end = t + dt;
    if (out.ceiling_contact) summary.contact_time += dt;
    const double tilt_cosine = (plant.state().attitude * Eigen::Vector3d::UnitZ()).z();
    summary.max_tilt = std::max(summary.max_tilt, std::acos(std::clamp(tilt_cosine, -1.0, 1.0)));
    if (k >= last_second_start && out.ceiling_distance <= options.stuck_distance) {
      ++last_second_pinned;
    }
    if (t_end <= approach.hover_time) hover_power.Add(out.electrical_power);
    if (t_end >= summary.hold_start) {
      distance_error.Add(out.ceiling_distance - approach.target_distance);
      position_error.Add((plant.state().position - reference_at(t_end).position).norm());
      hold_power.Add(out.electrical_power);
      hold_current.Add(out.battery.current);
    }
  }
  summary.mean_distance_error = distance_error.mean();
  summary.std_distance_error = distance_error.stddev();
  summary.mean_position_error = position_error.mean();
  summary.std_position_error = position_error.stddev();
  summary.mean_hold_power = hold_power.mean();
  summary.mean_hold_current = hold_current.mean();
  summary.mean_hover_power = hover_power.mean();
  summary.ended_stuck =
      last_second_pinned >= 0.9 * std::min(steps, std::lround(options.plant_rate));
  summary.lost_control = summary.max_tilt > options.lost_control_tilt;
  summary.mocap_frames = mocap.frames_captured();
  summary.mocap_dropped = mocap.frames_dropped();
  summary.nmpc_time = ComputePercentiles(controller.statistics().solve_times);
  summary.mhe_time = ComputePercentiles(estimator_times);
  summary.controller_fallbacks = controller.statistics().fallbacks;
  return result;
}

void ApplyVehicleDefaults(SimulationOptions* options) {
  options->estimator = FastEstimatorOptions(options->plant.vehicle.mass);
  options->nmpc.dt = 1.0 / options->controller_rate;  // one interval per control step
}

void SetNmpcClearance(SimulationOptions* options, double clearance) {
  options->nmpc.state_upper[2] =
      options->plant.ceiling_height - options->plant.vehicle.top_offset - clearance;
}

}  // namespace proxima
