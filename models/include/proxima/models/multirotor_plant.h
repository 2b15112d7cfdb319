#ifndef PROXIMA_MODELS_MULTIROTOR_PLANT_H_
#define PROXIMA_MODELS_MULTIROTOR_PLANT_H_

#include <functional>
#include <string>

#include <Eigen/Geometry>

#include "proxima/models/battery.h"
#include "proxima/models/proximity_effect.h"
#include "proxima/models/vehicle_parameters.h"

namespace proxima {

/// Rigid-body state of the simulated vehicle. The position is that of the
/// centre of mass, which is taken to lie in the rotor plane.
struct PlantState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            ///< world, z up [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            ///< world [m/s]
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body to world
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();          ///< body FLU [rad/s]
  Eigen::Vector4d rotor_speeds = Eigen::Vector4d::Zero();        ///< [rad/s]
};

/// Everything the plant is made of (docs/design.md, "Physics of the simulator").
struct PlantOptions {
  VehicleParameters vehicle;
  ProximityEffectOptions proximity;
  PowerModelParameters power;
  BatteryParameters battery;
  bool has_ceiling = true;
  double ceiling_height = 2.5;  ///< world z of the ceiling plane [m]
  double ground_height = 0.0;   ///< world z of the ground plane [m]
  /// Optional applied force in the world frame as a function of time [N].
  std::function<Eigen::Vector3d(double)> disturbance;

  bool IsValid(std::string* error) const;
};

/// What the plant did over its last step, evaluated at the step's start.
struct PlantOutputs {
  Eigen::Vector4d rotor_thrusts = Eigen::Vector4d::Zero();  ///< with proximity [N]
  /// The true lumped external force in the world frame [N]: every force but
  /// gravity and the rotors' free-air thrust k_f w^2, i.e. the proximity
  /// thrust increment, contact forces, body drag and any disturbance.
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();
  bool ceiling_contact = false;
  bool ground_contact = false;
  double ceiling_distance = 0.0;  ///< vehicle top to ceiling [m], >= 0
  double electrical_power = 0.0;  ///< rotors plus avionics [W]
  BatteryReading battery;
};

/// 6-DoF quadrotor with first-order motors, per-rotor ceiling and ground
/// effect, rotor drag torque, inelastic contact with the ceiling and the
/// ground, and a battery. Deterministic; stepped by fixed-step RK4.
class MultirotorPlant {
 public:
  /// Throws std::invalid_argument if the options are invalid.
  MultirotorPlant(PlantOptions options, const PlantState& initial);

  /// Advances by dt [s] with the given rotor speed commands [rad/s], which
  /// the motors saturate to [0, max rotor speed].
  void Step(const Eigen::Vector4d& rotor_speed_commands, double dt);

  const PlantState& state() const { return state_; }
  const PlantOutputs& outputs() const { return outputs_; }
  const PlantOptions& options() const { return options_; }
  const RotorGeometry& geometry() const { return geometry_; }
  double time() const { return time_; }

  /// World z of the vehicle's top point [m].
  double TopHeight() const;

  /// A state hovering at `position` with level attitude and every rotor at
  /// the free-air hover speed.
  static PlantState HoverState(const VehicleParameters& vehicle, const Eigen::Vector3d& position);

 private:
  using Vector17 = Eigen::Matrix<double, 17, 1>;
  Vector17 Pack(const PlantState& s) const;
  PlantState Unpack(const Vector17& v) const;
  Vector17 Derivative(const Vector17& v, const Eigen::Vector4d& commands, double t,
                      PlantOutputs* outputs) const;
  void ResolveContacts();

  PlantOptions options_;
  RotorGeometry geometry_;
  Battery battery_;
  PlantState state_;
  PlantOutputs outputs_;
  double time_ = 0.0;
  bool ceiling_contact_ = false;
  bool ground_contact_ = false;
};

}  // namespace proxima

#endif  // PROXIMA_MODELS_MULTIROTOR_PLANT_H_
