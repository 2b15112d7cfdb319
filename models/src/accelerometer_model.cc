#include "proxima/models/accelerometer_model.h"

#include <cmath>

namespace proxima {

namespace {

struct AngleSines {
  double cr, sr, cp, sp, cy, sy;
};

// The transposed elementary rotations of R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d YawTransposed(const AngleSines& a, const Eigen::Vector3d& w) {
  return {a.cy * w.x() + a.sy * w.y(), -a.sy * w.x() + a.cy * w.y(), w.z()};
}
Eigen::Vector3d PitchTransposed(const AngleSines& a, const Eigen::Vector3d& w) {
  return {a.cp * w.x() - a.sp * w.z(), w.y(), a.sp * w.x() + a.cp * w.z()};
}
Eigen::Vector3d RollTransposed(const AngleSines& a, const Eigen::Vector3d& w) {
  return {w.x(), a.cr * w.y() + a.sr * w.z(), -a.sr * w.y() + a.cr * w.z()};
}

// R^T w one rotation at a time, with the partial products that its angle
// derivatives need: yawed = Rz^T w, pitched = Ry^T yawed, body = Rx^T
// pitched.
struct BodyFrameView {
  Eigen::Vector3d yawed, pitched, body;
};

BodyFrameView ToBody(const AngleSines& a, const Eigen::Vector3d& w) {
  BodyFrameView view;
  view.yawed = YawTransposed(a, w);
  view.pitched = PitchTransposed(a, view.yawed);
  view.body = RollTransposed(a, view.pitched);
  return view;
}

// d(R^T w) / d(roll, pitch, yaw) as columns. For one axis e, d(R_e(t)^T
// w) / dt = -e x (R_e(t)^T w): each angle's derivative is that cross
// product at its place in the chain.
Eigen::Matrix3d AngleDerivatives(const AngleSines& a, const BodyFrameView& view) {
  const Eigen::Vector3d& w1 = view.yawed;
  const Eigen::Vector3d& w2 = view.pitched;
  const Eigen::Vector3d& w3 = view.body;
  Eigen::Matrix3d d;
  d.col(0) = Eigen::Vector3d(0.0, w3.z(), -w3.y());                          // -e_x x w3
  d.col(1) = RollTransposed(a, Eigen::Vector3d(-w2.z(), 0.0, w2.x()));       // -e_y x w2
  d.col(2) = RollTransposed(a, PitchTransposed(a, {w1.y(), -w1.x(), 0.0}));  // -e_z x w1
  return d;
}

}  // namespace

bool AccelerometerModel::LinearizeOutput(
    const double* x, const double* u, const double* p, double* y,
    Eigen::Matrix<double, kNumOutputs, kNumStates>* state_jacobian,
    Eigen::Matrix<double, kNumOutputs, kNumInputs>* input_jacobian) const {
  const double mass = p[parameter::kMass];
  if (!(mass > 0.0)) return false;
  const AngleSines a{std::cos(u[input::kRoll]),  std::sin(u[input::kRoll]),
                     std::cos(u[input::kPitch]), std::sin(u[input::kPitch]),
                     std::cos(u[input::kYaw]),   std::sin(u[input::kYaw])};
  const Eigen::Map<const Eigen::Vector3d> velocity(x + state::kVelocity), force(x + state::kForce),
      bias(x + kBias);
  const Eigen::Array3d drag(p[parameter::kDragHorizontal], p[parameter::kDragHorizontal],
                            p[parameter::kDragVertical]);
  // Without drag (the default) the velocity's rotation and its angle
  // derivatives are multiplied by zero: skipped.
  const bool drag_free = TranslationalJacobianFreeOfInput(p);
  const BodyFrameView f = ToBody(a, force);
  Eigen::Vector3d specific = f.body;
  Eigen::Matrix3d angles = AngleDerivatives(a, f);
  if (!drag_free) {
    const BodyFrameView v = ToBody(a, velocity);
    specific -= (drag * v.body.array()).matrix();
    angles -= drag.matrix().asDiagonal() * AngleDerivatives(a, v);
  }
  angles /= mass;
  specific.z() += u[input::kThrust];
  specific = specific / mass + bias;

  for (int i = 0; i < kNumMeasuredStates; ++i) y[i] = x[i];
  for (int i = 0; i < 3; ++i) y[kSpecificForce + i] = specific[i];

  // R^T, row by row from the columns of R = Rz Ry Rx (ToBody of e_x, e_y, e_z).
  Eigen::Matrix3d world_to_body;
  for (int j = 0; j < 3; ++j) world_to_body.col(j) = ToBody(a, Eigen::Vector3d::Unit(j)).body;
  state_jacobian->setZero();
  state_jacobian->topLeftCorner<kNumMeasuredStates, kNumMeasuredStates>().setIdentity();
  auto rows = state_jacobian->middleRows<3>(kSpecificForce);
  if (!drag_free) {
    rows.middleCols<3>(state::kVelocity) = -(drag.matrix().asDiagonal() * world_to_body) / mass;
  }
  rows.middleCols<3>(state::kForce) = world_to_body / mass;
  rows.middleCols<3>(kBias).setIdentity();

  input_jacobian->setZero();
  auto input_rows = input_jacobian->middleRows<3>(kSpecificForce);
  input_rows(2, input::kThrust) = 1.0 / mass;
  input_rows.col(input::kRoll) = angles.col(0);
  input_rows.col(input::kPitch) = angles.col(1);
  input_rows.col(input::kYaw) = angles.col(2);
  return true;
}

}  // namespace proxima
