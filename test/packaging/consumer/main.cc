// A downstream project: links the installed libraries and uses them as the
// README's C++ section does: a PID and an integrator, the MHE, the NMPC, a
// log read and prepared, a calibration from it, a PID + MHE flight.
#include <cstdio>
#include <fstream>

#include "proxima/calibration/calibration.h"
#include "proxima/calibration/vehicle_calibration.h"
#include "proxima/closed_loop/simulation.h"
#include "proxima/control/nonlinear_mpc.h"
#include "proxima/control/position_pid.h"
#include "proxima/estimation/moving_horizon_estimator.h"
#include "proxima/models/integrators.h"
#include "proxima/models/translational_model.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/log_preparation.h"

int main() {
  proxima::PositionPid pid({}, 1.4);
  proxima::PositionReference reference;
  const Eigen::Vector4d u =
      pid.Update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), reference, 0.01);
  const proxima::GaussLegendre4<proxima::TranslationalModel> integrator;
  const auto p = proxima::MakeModelParameters(1.4);
  double x[9] = {0}, x_next[9];
  if (!integrator.Step(x, u.data(), p.data(), 0.01, x_next)) return 1;
  std::printf("hover thrust %.1f N, vz after 10 ms %.2e m/s\n", u[0], x_next[5]);

  // The MHE on a hover with 0.5 N pushing up: thrust 0.5 N short of the weight.
  proxima::MovingHorizonEstimator mhe(proxima::DefaultEstimatorOptions(1.4),
                                      proxima::EstimatorParameters(1.4));
  proxima::MovingHorizonEstimator::Measurement y;
  y << 0, 0, 1, 0, 0, 0, 1.4 * 9.80665 - 0.5, 0, 0, 0;
  proxima::EstimatorSummary s;
  for (int k = 0; k < 50; ++k) s = mhe.Update(0.01 * k, y);
  const double fz = s.state[8];

  // The NMPC at its setpoint holds the hover thrust.
  proxima::NonlinearMpc mpc(proxima::NmpcOptions(), 1.4);
  proxima::NonlinearMpc::State hover;
  hover << 0, 0, 1, 0, 0, 0;
  mpc.SetSetpoint(hover, 0.0);
  mpc.Preparation();
  const proxima::NmpcSummary m = mpc.Feedback(hover);
  std::printf("MHE force z %.2f N, NMPC thrust %.1f N\n", fz, m.input[0]);

  // A throttle log read and prepared (mass from the log), then calibrated.
  {
    std::ofstream log("consumer_log.csv");
    log << "# mass_kg: 1.4\nt,x,y,z,vx,vy,vz,roll,pitch,yaw,throttle\n";
    for (int k = 0; k < 200; ++k) log << 0.01 * k << ",0,0,1,0,0,0,0,0,0,0.5\n";
  }
  const proxima::PreparedLog prepared =
      proxima::PrepareFlightLog("consumer_log.csv", {}, /*need_thrust=*/false);
  proxima::CalibrationOptions options;
  proxima::StartFromVehicle(prepared.vehicle, prepared.mass, &options);
  options[proxima::CalibrationParameter::kThrustCurve].fit = false;
  const proxima::CalibrationResult r =
      proxima::Calibrate({{&prepared.log, "consumer_log.csv"}}, options);
  std::printf("calibrated T_max %.2f N (%s)\n", r.value(proxima::CalibrationParameter::kMaxThrust),
              proxima::CalibrationStatusName(r.status).c_str());

  // The force on a real PX4 log, prepared with a mass (newtons from its
  // hover throttle), as the README estimates it.
  proxima::VehicleSource px4;
  px4.mass = 1.5;
  px4.mass_origin = "the consumer";
  const proxima::FlightLog ulog =
      proxima::PrepareFlightLog(PROXIMA_ULOG, px4, /*need_thrust=*/true).log;
  proxima::LogEstimationOptions e;
  e.estimator_options = proxima::DefaultEstimatorOptions(1.5);
  e.mass = 1.5;
  const proxima::LogEstimationResult estimate = proxima::EstimateLog(ulog, e);
  std::printf("ULog estimate: %d steps, %d solver failures\n", estimate.summary.steps,
              estimate.summary.solver_failures);

  // PID with the MHE fed forward, a short flight.
  proxima::SimulationOptions o;
  o.controller = proxima::ControllerKind::kPid;
  o.force_estimator = proxima::FlightEstimator::kMhe;
  o.duration = 3.0;
  const proxima::SimulationResult flight = proxima::Simulate(o);
  std::printf("PID + MHE flight: %zu rows, %d estimator updates\n", flight.log.num_rows(),
              flight.summary.mhe_time.count);
  return 0;
}
