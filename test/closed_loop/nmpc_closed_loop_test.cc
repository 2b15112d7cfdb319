// The NMPCs flying the simulated vehicle: the paper's Section VI outcome
// for the nominal and the force-based NMPC, and set-point tracking.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "proxima/closed_loop/simulation.h"
#include "proxima/control/nmpc_outer_loop.h"
#include "proxima/estimation/force_estimator.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

SimulationOptions Flight(ControllerKind controller, double distance, std::uint64_t seed) {
  SimulationOptions o;
  o.controller = controller;
  o.approach.target_distance = distance;
  o.mocap.seed = seed;
  return o;
}

class OneCentimetre : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(OneCentimetre, ForceNmpcHoldsWithoutContact) {
  const SimulationResult r = Simulate(Flight(ControllerKind::kForceNmpc, 0.01, GetParam()));
  EXPECT_EQ(r.summary.contact_time, 0.0);
  EXPECT_LT(std::abs(r.summary.mean_distance_error), 0.003);
  EXPECT_LT(r.summary.std_distance_error, 0.003);
  EXPECT_EQ(r.summary.controller_fallbacks, 0);
  // Closer to the ceiling, less power holds the vehicle up.
  EXPECT_LT(r.summary.mean_hold_power, 0.95 * r.summary.mean_hover_power);
}

TEST_P(OneCentimetre, NominalNmpcIsSuckedUp) {
  const SimulationSummary s = Simulate(Flight(ControllerKind::kNmpc, 0.01, GetParam())).summary;
  EXPECT_GT(s.contact_time, 0.5 * (14.0 - s.hold_start));
  EXPECT_LT(s.mean_distance_error, -0.005);
}

INSTANTIATE_TEST_SUITE_P(Seeds, OneCentimetre, ::testing::Values(1, 2, 3));

TEST(NmpcClosedLoop, ForceNmpcHoldsAtEveryPaperDistanceAndInputsStayInBounds) {
  for (double d : {0.16, 0.11, 0.06}) {
    const SimulationResult r = Simulate(Flight(ControllerKind::kForceNmpc, d, 1));
    EXPECT_EQ(r.summary.contact_time, 0.0) << d;
    EXPECT_LT(std::abs(r.summary.mean_distance_error), 0.003) << d;
    const double mg = 1.4 * kGravity;
    for (double thrust : r.log.Column("thrust")) {
      EXPECT_GE(thrust, 0.5 * mg - 1e-6);
      EXPECT_LE(thrust, 1.5 * mg + 1e-6);
    }
  }
}

// Commanded to 1 cm, with a soft bound that keeps the top 5 cm below the
// ceiling: Force-NMPC holds at the bound instead, without contact.
TEST(NmpcClosedLoop, SoftHeightBoundKeepsTheClearance) {
  SimulationOptions o = Flight(ControllerKind::kForceNmpc, 0.01, 1);
  const double clearance = 0.05;
  o.nmpc.state_upper[2] = o.plant.ceiling_height - o.plant.vehicle.top_offset - clearance;
  const SimulationResult r = Simulate(o);
  EXPECT_EQ(r.summary.contact_time, 0.0);
  EXPECT_EQ(r.summary.controller_fallbacks, 0);
  // The distance error is against the commanded 1 cm.
  EXPECT_NEAR(r.summary.mean_distance_error, clearance - 0.01, 0.004);
  EXPECT_LT(r.summary.std_distance_error, 0.003);
}

TEST(NmpcClosedLoop, TracksALateralSetPointStep) {
  SimulationOptions o = Flight(ControllerKind::kNmpc, 0.3, 1);
  o.plant.proximity.ceiling_model = CeilingModel::kNone;
  o.duration = 6.0;
  const double hover_z = o.plant.ceiling_height - o.plant.vehicle.top_offset - 0.5;
  auto reference = [hover_z](double t) {
    PositionReference r;
    r.position = {t >= 1.0 ? 0.5 : 0.0, t >= 1.0 ? -0.3 : 0.0, hover_z};
    return r;
  };
  o.approach.start_distance = 0.5;
  o.approach.target_distance = 0.49;  // (unused by this reference)
  NmpcOuterLoop nmpc(o.nmpc, 1.4, RotorDrag(), /*use_force=*/false, 0.0);
  const SimulationResult r = Simulate(o, FlightStages{&nmpc, nullptr, reference});
  const auto& t = r.log.Column("t");
  const auto& x = r.log.Column("x_true");
  const auto& y = r.log.Column("y_true");
  const auto& z = r.log.Column("z_true");
  double overshoot = 0.0;
  for (size_t k = 0; k < t.size(); ++k) {
    overshoot = std::max(overshoot, x[k] - 0.5);
    if (t[k] > 4.0) {
      EXPECT_NEAR(x[k], 0.5, 0.02) << t[k];
      EXPECT_NEAR(y[k], -0.3, 0.02) << t[k];
      EXPECT_NEAR(z[k], hover_z, 0.02) << t[k];
    }
  }
  EXPECT_LT(overshoot, 0.1);
  EXPECT_EQ(nmpc.statistics().fallbacks, 0);
  EXPECT_EQ(r.summary.mhe_time.count, 0);  // no estimator was given
}

// A pass at 3 m/s along x under a rotor drag of 0.3 and 0.15 N s/m (0.9 N
// at that speed), reached over the first second: the RMS position error
// from 3 s on, of the NMPC with `model_drag` in its prediction; with
// `force`, the Force-NMPC fed by an MHE (from 1 s) with that drag in its
// model too, which estimates the rest.
double FastPassTrackingError(const RotorDrag& model_drag, bool force) {
  SimulationOptions o = Flight(ControllerKind::kNmpc, 0.3, 1);
  o.plant.proximity.ceiling_model = CeilingModel::kNone;
  o.plant.proximity.ground_effect = false;
  o.plant.vehicle.drag = {0.3, 0.15};
  o.duration = 8.0;
  const double hover_z = o.plant.ceiling_height - o.plant.vehicle.top_offset - 0.5;
  constexpr double kSpeed = 3.0;
  auto reference = [hover_z](double t) {
    PositionReference r;
    r.position = {kSpeed * (t < 1.0 ? 0.5 * t * t : t - 0.5), 0.0, hover_z};
    r.velocity = {kSpeed * std::min(t, 1.0), 0.0, 0.0};
    r.acceleration = {t < 1.0 ? kSpeed : 0.0, 0.0, 0.0};
    return r;
  };
  const double mass = o.plant.vehicle.mass;
  NmpcOuterLoop nmpc(o.nmpc, mass, model_drag, force, 1.0);
  const std::unique_ptr<ForceEstimator> mhe =
      force
          ? MakeForceEstimator(EstimatorKind::kMhe, EstimatorPreset("fast", mass), mass, model_drag)
          : nullptr;
  const SimulationResult r = Simulate(o, FlightStages{&nmpc, mhe.get(), reference});
  EXPECT_EQ(nmpc.statistics().fallbacks, 0);
  const auto& t = r.log.Column("t");
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 3.0) continue;
    const PositionReference want = reference(t[k]);
    sum += std::pow(r.log.Column("x_true")[k] - want.position.x(), 2) +
           std::pow(r.log.Column("y_true")[k] - want.position.y(), 2) +
           std::pow(r.log.Column("z_true")[k] - want.position.z(), 2);
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(NmpcClosedLoop, PredictingTheRotorDragTracksAFastPassBetter) {
  for (bool force : {false, true}) {
    const double with = FastPassTrackingError({0.3, 0.15}, force);
    const double without = FastPassTrackingError({}, force);
    std::printf(
        "%s, a 3 m/s pass under rotor drag: RMS error %.4f m with it in the model, "
        "%.4f m without\n",
        force ? "Force-NMPC" : "NMPC", with, without);
    EXPECT_LE(with, without) << force;
  }
}

// Any estimator with any controller. A force step during a PID hold: with
// the MHE (or the EKF) fed forward the PID holds its place; without an
// estimator its integrator lags. The estimate follows the truth.
// 30 ms of motion-capture latency, at 12 cm (where the ceiling barely
// pulls): predicting each frame to the tick and estimating at the capture
// times brings the hold back to what 7 ms gives; the frame as it arrives
// lets the vehicle sway by centimetres.
// The proximity-aware Force-NMPC: the ceiling's pull predicted at each
// node's height, the estimator on the rest. Closer than the paper, under a
// stronger ceiling, and with the controller's alpha off by 1.5 either way,
// it holds without touching where the constant prediction touches.
class ProximityPrediction : public ::testing::TestWithParam<std::uint64_t> {};

SimulationSummary ProximityFlight(double distance, double alpha, double nmpc_alpha,
                                  NmpcForcePrediction prediction, std::uint64_t seed) {
  SimulationOptions o = Flight(ControllerKind::kForceNmpc, distance, seed);
  o.force_switch_time = 1.0;
  o.plant.proximity.alpha = alpha;
  o.nmpc_force = prediction;
  o.nmpc_alpha = nmpc_alpha;
  return Simulate(o).summary;
}

TEST_P(ProximityPrediction, HoldsFiveMillimetresBelowTheCeilingWithoutContact) {
  const SimulationSummary s =
      ProximityFlight(0.005, 1.0, 0.0, NmpcForcePrediction::kProximity, GetParam());
  EXPECT_EQ(s.contact_time, 0.0);
  EXPECT_LT(std::abs(s.mean_distance_error), 0.001);
  EXPECT_LT(s.std_distance_error, 0.001);
  EXPECT_EQ(s.controller_fallbacks, 0);
  EXPECT_EQ(s.estimator_failures, 0);
  const SimulationSummary constant =
      ProximityFlight(0.005, 1.0, 0.0, NmpcForcePrediction::kConstant, GetParam());
  EXPECT_GT(constant.contact_time, 0.1);
}

TEST_P(ProximityPrediction, HoldsOneCentimetreUnderAStrongCeilingAndAWrongAlpha) {
  EXPECT_EQ(
      ProximityFlight(0.01, 1.6, 0.0, NmpcForcePrediction::kProximity, GetParam()).contact_time,
      0.0);
  for (double believed : {1.5, 1.0 / 1.5}) {
    const SimulationSummary s =
        ProximityFlight(0.01, 1.0, believed, NmpcForcePrediction::kProximity, GetParam());
    EXPECT_EQ(s.contact_time, 0.0) << "alpha believed " << believed;
    EXPECT_LT(std::abs(s.mean_distance_error), 0.001) << believed;
  }
}

// The stress model's pull steepens towards its pole: a rotor that rises
// gains thrust, a torque that would tip the vehicle (the constant
// prediction loses control, and before the mixer evened the rotors out,
// so did this one).
TEST_P(ProximityPrediction, HoldsOneCentimetreUnderTheStressModelInControl) {
  SimulationOptions o = Flight(ControllerKind::kForceNmpc, 0.01, GetParam());
  o.force_switch_time = 1.0;
  o.plant.proximity.ceiling_model = CeilingModel::kInvertedCheesemanBennett;
  o.nmpc_force = NmpcForcePrediction::kProximity;
  const SimulationSummary s = Simulate(o).summary;
  EXPECT_EQ(s.contact_time, 0.0);
  EXPECT_FALSE(s.lost_control);
  EXPECT_LT(s.max_tilt, 0.05);
  EXPECT_LT(std::abs(s.mean_distance_error), 0.001);
}

// The soft height clearance composes with it: asked for 5 mm with a 1 cm
// clearance, it keeps the clearance (the bound is soft: a few millimetres
// beyond it) and touches nothing.
TEST_P(ProximityPrediction, KeepsTheSoftClearanceAboveItsTarget) {
  SimulationOptions o = Flight(ControllerKind::kForceNmpc, 0.005, GetParam());
  o.force_switch_time = 1.0;
  o.nmpc_force = NmpcForcePrediction::kProximity;
  const double clearance = 0.01;
  SetNmpcClearance(&o, clearance);
  const SimulationSummary s = Simulate(o).summary;
  EXPECT_EQ(s.contact_time, 0.0);
  const double mean_distance = 0.005 + s.mean_distance_error;
  EXPECT_GE(mean_distance, clearance);
  EXPECT_LE(mean_distance, clearance + 0.003);
  EXPECT_EQ(s.controller_fallbacks, 0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ProximityPrediction, ::testing::Values(1, 2, 3));

TEST(ProximityPrediction, IsTheNmpcsOnly) {
  SimulationOptions o = Flight(ControllerKind::kPid, 0.01, 1);
  o.nmpc_force = NmpcForcePrediction::kProximity;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("the pid flight has none"), std::string::npos) << error;
}

TEST(DelayCompensation, ForceNmpcHoldsUnderThirtyMillisecondsOfLatencyAsUnderSeven) {
  auto flight = [](double latency, bool compensate) {
    SimulationOptions o = Flight(ControllerKind::kForceNmpc, 0.12, 1);
    o.force_switch_time = 1.0;
    o.mocap.latency = latency;
    o.delay_compensation = compensate;
    return Simulate(o).summary;
  };
  const SimulationSummary reference = flight(0.007, false);
  const SimulationSummary late = flight(0.03, false);
  const SimulationSummary compensated = flight(0.03, true);
  std::printf(
      "position error mean / std: 7 ms %.4f / %.4f m, 30 ms %.4f / %.4f m, 30 ms "
      "compensated %.4f / %.4f m\n",
      reference.mean_position_error, reference.std_position_error, late.mean_position_error,
      late.std_position_error, compensated.mean_position_error, compensated.std_position_error);
  EXPECT_GT(late.mean_position_error, 4.0 * reference.mean_position_error);
  EXPECT_LT(compensated.mean_position_error, 1.5 * reference.mean_position_error);
  EXPECT_LT(compensated.std_position_error, 2.0 * reference.std_position_error + 2e-4);
  EXPECT_EQ(compensated.contact_time, 0.0);
  EXPECT_EQ(compensated.estimator_failures, 0);
}

TEST(DelayCompensation, NeedsAForceEstimateToPredictWith) {
  SimulationOptions o = Flight(ControllerKind::kPid, 0.12, 1);
  o.delay_compensation = true;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("the pid flight has no force estimator"), std::string::npos) << error;
  o.force_estimator = FlightEstimator::kMhe;
  EXPECT_TRUE(o.IsValid(&error)) << error;
}

TEST(FlightStages, PidWithAnEstimatorRejectsAForceStep) {
  SimulationOptions o = Flight(ControllerKind::kPid, 0.16, 1);
  o.force_step = {0.8, 0.0, -1.5};
  o.force_step_time = 9.0;
  const SimulationResult alone = Simulate(o);
  EXPECT_TRUE(std::isnan(alone.log.Column("fz_est").back()));  // no estimator by default
  EXPECT_EQ(alone.summary.mhe_time.count, 0);
  for (FlightEstimator e : {FlightEstimator::kMhe, FlightEstimator::kEkf}) {
    o.force_estimator = e;
    const SimulationResult r = Simulate(o);
    EXPECT_LT(r.summary.mean_position_error, 0.25 * alone.summary.mean_position_error)
        << FlightEstimatorName(e);
    EXPECT_GT(r.summary.mhe_time.count, 0);
    EXPECT_EQ(r.summary.estimator_failures, 0);
    EXPECT_NEAR(r.log.Column("fz_est").back(), r.log.Column("fz_true").back(), 0.1);
    EXPECT_NEAR(r.log.Column("fx_est").back(), 0.8, 0.1);
  }
}

TEST(FlightStages, ForceNmpcWithTheEkfHoldsAtOneCentimetre) {
  SimulationOptions o = Flight(ControllerKind::kForceNmpc, 0.01, 2);
  o.force_estimator = FlightEstimator::kEkf;
  const SimulationResult r = Simulate(o);
  EXPECT_EQ(r.summary.contact_time, 0.0);
  EXPECT_LT(std::abs(r.summary.mean_distance_error), 0.003);
  // The nominal NMPC only logs the estimate: without an estimator it flies
  // the same flight and logs none.
  o.controller = ControllerKind::kNmpc;
  o.approach.target_distance = 0.16;
  o.force_estimator = FlightEstimator::kDefault;
  const SimulationResult logged = Simulate(o);
  o.force_estimator = FlightEstimator::kNone;
  const SimulationResult nominal = Simulate(o);
  EXPECT_FALSE(std::isnan(logged.log.Column("fx_est").back()));
  EXPECT_TRUE(std::isnan(nominal.log.Column("fx_est").back()));
  EXPECT_EQ(nominal.log.Column("z_true"), logged.log.Column("z_true"));
  EXPECT_THROW(Simulate(o, FlightStages{}), std::invalid_argument);
}

}  // namespace
}  // namespace proxima
