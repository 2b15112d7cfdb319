#include "proxima/models/multirotor_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "proxima/models/constants.h"

namespace proxima {
namespace {

// Layout of the packed plant state.
constexpr int kPos = 0, kVel = 3, kQuat = 6, kRates = 10, kRotors = 13;
// A point closer than this to a plane counts as touching it [m]: large
// enough that attitude jitter of a vehicle pressed to the ceiling does not
// read as lift-off, small against any distance of interest.
constexpr double kContactTolerance = 1e-6;

}  // namespace

bool PlantOptions::IsValid(std::string* error) const {
  if (!vehicle.IsValid(error) || !proximity.IsValid(error) || !power.IsValid(error) ||
      !battery.IsValid(error)) {
    return false;
  }
  if (has_ceiling && !(ceiling_height > ground_height)) {
    *error = "ceiling_height must be above ground_height";
    return false;
  }
  return true;
}

MultirotorPlant::MultirotorPlant(PlantOptions options, const PlantState& initial)
    : options_(std::move(options)),
      geometry_(RotorGeometry::QuadX(options_.vehicle.arm_length)),
      battery_(options_.battery),
      state_(initial) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  state_.attitude.normalize();
  ResolveContacts();
  Derivative(Pack(state_), state_.rotor_speeds, 0.0, &outputs_);
}

PlantState MultirotorPlant::HoverState(const VehicleParameters& vehicle,
                                       const Eigen::Vector3d& position) {
  PlantState s;
  s.position = position;
  s.rotor_speeds.setConstant(
      std::sqrt(vehicle.mass * kGravity / (4.0 * vehicle.thrust_coefficient)));
  return s;
}

double MultirotorPlant::TopHeight() const {
  return (state_.position + state_.attitude * Eigen::Vector3d(0, 0, options_.vehicle.top_offset))
      .z();
}

MultirotorPlant::Vector17 MultirotorPlant::Pack(const PlantState& s) const {
  Vector17 v;
  v.segment<3>(kPos) = s.position;
  v.segment<3>(kVel) = s.velocity;
  v.segment<4>(kQuat) = s.attitude.coeffs();
  v.segment<3>(kRates) = s.body_rates;
  v.segment<4>(kRotors) = s.rotor_speeds;
  return v;
}

PlantState MultirotorPlant::Unpack(const Vector17& v) const {
  PlantState s;
  s.position = v.segment<3>(kPos);
  s.velocity = v.segment<3>(kVel);
  s.attitude.coeffs() = v.segment<4>(kQuat);
  s.attitude.normalize();
  s.body_rates = v.segment<3>(kRates);
  s.rotor_speeds = v.segment<4>(kRotors);
  return s;
}

MultirotorPlant::Vector17 MultirotorPlant::Derivative(const Vector17& v,
                                                      const Eigen::Vector4d& commands, double t,
                                                      PlantOutputs* outputs) const {
  const VehicleParameters& vp = options_.vehicle;
  const Eigen::Vector3d velocity = v.segment<3>(kVel);
  Eigen::Quaterniond q;
  q.coeffs() = v.segment<4>(kQuat);
  const Eigen::Vector3d rates = v.segment<3>(kRates);
  const Eigen::Vector4d speeds = v.segment<4>(kRotors);
  const Eigen::Matrix3d rotation = q.normalized().toRotationMatrix();

  Eigen::Vector4d free_thrust, thrust;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < RotorGeometry::kNumRotors; ++i) {
    const double w = std::max(speeds[i], 0.0);
    free_thrust[i] = vp.thrust_coefficient * w * w;
    const double rotor_z = v[kPos + 2] + rotation.row(2).dot(geometry_.positions[i]);
    double factor =
        GroundThrustFactor(rotor_z - options_.ground_height, vp.rotor_radius, options_.proximity);
    if (options_.has_ceiling) {
      factor *= CeilingThrustFactor(options_.ceiling_height - rotor_z, vp.rotor_radius,
                                    options_.proximity);
    }
    thrust[i] = factor * free_thrust[i];
    torque += geometry_.positions[i].cross(Eigen::Vector3d(0, 0, thrust[i]));
    torque.z() += geometry_.yaw_torque_sign[i] * vp.torque_to_thrust * free_thrust[i];
  }

  const Eigen::Vector3d body_z = rotation.col(2);
  Eigen::Vector3d drag;
  RotorDragForce(body_z.data(), velocity.data(), vp.drag.horizontal, vp.drag.vertical, drag.data());
  Eigen::Vector3d force = body_z * thrust.sum() + drag;
  if (options_.disturbance) force += options_.disturbance(t);
  // Inelastic contact: a plane being touched cancels the net force into it.
  const double net_up = force.z() - vp.mass * kGravity;
  double normal = 0.0;
  if (ceiling_contact_ && net_up > 0.0) normal = -net_up;
  if (ground_contact_ && net_up < 0.0) normal = -net_up;
  force.z() += normal;

  if (outputs) {
    outputs->rotor_thrusts = thrust;
    outputs->external_force = force - body_z * free_thrust.sum();
    outputs->ceiling_contact = ceiling_contact_;
    outputs->ground_contact = ground_contact_;
  }

  Vector17 d;
  d.segment<3>(kPos) = velocity;
  d.segment<3>(kVel) = force / vp.mass - Eigen::Vector3d(0, 0, kGravity);
  const Eigen::Quaterniond rate_quaternion(0.0, rates.x(), rates.y(), rates.z());
  d.segment<4>(kQuat) = 0.5 * (q * rate_quaternion).coeffs();
  const Eigen::Vector3d j = vp.inertia;
  d.segment<3>(kRates) = (torque - rates.cross(j.cwiseProduct(rates))).cwiseQuotient(j);
  const double max_speed = vp.MaxRotorSpeed();
  for (int i = 0; i < RotorGeometry::kNumRotors; ++i) {
    const double command = std::clamp(commands[i], 0.0, max_speed);
    d[kRotors + i] = (command - speeds[i]) / vp.motor_time_constant;
  }
  return d;
}

void MultirotorPlant::Step(const Eigen::Vector4d& rotor_speed_commands, double dt) {
  const Vector17 x = Pack(state_);
  const Vector17 k1 = Derivative(x, rotor_speed_commands, time_, &outputs_);
  const Vector17 k2 =
      Derivative(x + 0.5 * dt * k1, rotor_speed_commands, time_ + 0.5 * dt, nullptr);
  const Vector17 k3 =
      Derivative(x + 0.5 * dt * k2, rotor_speed_commands, time_ + 0.5 * dt, nullptr);
  const Vector17 k4 = Derivative(x + dt * k3, rotor_speed_commands, time_ + dt, nullptr);
  state_ = Unpack(x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  time_ += dt;

  double free_thrust_power = options_.power.avionics;
  for (int i = 0; i < RotorGeometry::kNumRotors; ++i) {
    const double w = state_.rotor_speeds[i];
    free_thrust_power += options_.power.RotorPower(options_.vehicle.thrust_coefficient * w * w);
  }
  outputs_.electrical_power = free_thrust_power;
  outputs_.battery = battery_.Draw(free_thrust_power, dt);
  ResolveContacts();
}

void MultirotorPlant::ResolveContacts() {
  if (options_.has_ceiling) {
    const double penetration = TopHeight() - options_.ceiling_height;
    if (penetration > 0.0) {
      state_.position.z() -= penetration;
      state_.velocity.z() = std::min(state_.velocity.z(), 0.0);
    }
    ceiling_contact_ = penetration > -kContactTolerance;
    outputs_.ceiling_distance = std::max(0.0, -penetration);
  } else {
    outputs_.ceiling_distance = std::numeric_limits<double>::infinity();
  }
  const double below = options_.ground_height - state_.position.z();
  if (below > 0.0) {
    state_.position.z() += below;
    state_.velocity.z() = std::max(state_.velocity.z(), 0.0);
  }
  ground_contact_ = below > -kContactTolerance;
}

}  // namespace proxima
