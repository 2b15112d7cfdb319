// Calibration recovers known parameters from simulated flights whose logs
// hold only the throttle (the simulator's sensor noise and motor lag
// included), detects what the data cannot separate, and rejects bad input.
#include "proxima/calibration/calibration.h"
#include "proxima/calibration/vehicle_calibration.h"

#include <cmath>
#include <cstdio>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "calibration_objective.h"  // the residuals, for their gradient
#include "prediction_error.h"

#include "proxima/closed_loop/simulation.h"
#include "proxima/datasets/csv_log.h"

namespace proxima {
namespace {

constexpr double kMaxThrust = 32.0;  // the "true" throttle map [N]
constexpr double kCurve = 0.38;

// A climb of `rise` metres in `climb_time` seconds away from any ceiling,
// logged as a PX4 log would be: throttle (through the true map) instead of
// thrust, with the capture time of each motion-capture frame.
SimulationOptions Climb(double mass, double rise, double climb_time, std::uint64_t seed) {
  SimulationOptions o;
  o.plant.vehicle.mass = mass;
  o.plant.vehicle.thrust_model = {kMaxThrust, kCurve, 0.0};
  o.log_throttle = true;
  o.plant.proximity.ceiling_model = CeilingModel::kNone;
  o.plant.proximity.ground_effect = false;
  o.plant.ceiling_height = 4.0;
  o.approach.start_distance = 0.5 + rise;
  o.approach.target_distance = 0.5;
  o.approach.hover_time = 1.0;
  o.approach.climb_time = climb_time;
  o.duration = 1.0 + climb_time + 2.0;
  o.mocap.seed = seed;
  return o;
}

FlightLog ThrottleLog(const SimulationOptions& options) {
  FlightLog log = Simulate(options).log;
  EXPECT_FALSE(log.HasColumn("thrust"));
  return log;
}

FlightLog ThrottleLog(double mass, double rise, double climb_time, std::uint64_t seed) {
  return ThrottleLog(Climb(mass, rise, climb_time, seed));
}

// The kinematics and the throttle of a log, nothing else.
FlightLog KinematicsAndThrottle(const FlightLog& from) {
  const char* kKept[] = {"t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "throttle"};
  FlightLog log;
  for (const char* name : kKept) log.AddColumn(name);
  for (std::size_t r = 0; r < from.num_rows(); ++r) {
    std::vector<double> row;
    for (const char* name : kKept) row.push_back(from.Column(name)[r]);
    log.AppendRow(row);
  }
  return log;
}

CalibrationOptions MassKnown(double mass) {
  CalibrationOptions o;
  o[CalibrationParameter::kMass].value = mass;
  o[CalibrationParameter::kMaxThrust].value = 25.0;  // a poor first guess
  o[CalibrationParameter::kThrustCurve].value = 0.2;
  return o;
}

TEST(Calibration, RecoversTheThrottleMapWithTheMassKnown) {
  const FlightLog up = ThrottleLog(1.4, 1.5, 1.5, 1), slow = ThrottleLog(1.4, 1.0, 3.0, 2),
                  fast = ThrottleLog(1.4, 2.0, 1.2, 3);
  const CalibrationResult r =
      Calibrate({{&up, "up"}, {&slow, "slow"}, {&fast, "fast"}}, MassKnown(1.4));
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_EQ(r.status, CalibrationStatus::kConverged) << r.message;
  EXPECT_NEAR(r.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.01 * kMaxThrust);
  EXPECT_NEAR(r.value(CalibrationParameter::kThrustCurve), kCurve, 0.01 * kCurve);
  // The reported uncertainty covers the error (the sandwich covariance).
  EXPECT_LT(std::abs(r.value(CalibrationParameter::kThrustCurve) - kCurve),
            3.0 * r.sigma(CalibrationParameter::kThrustCurve));
  EXPECT_LT(std::abs(r.value(CalibrationParameter::kMaxThrust) - kMaxThrust),
            3.0 * r.sigma(CalibrationParameter::kMaxThrust));
  EXPECT_EQ(r.fitted.size(), 2u);
  EXPECT_GT(r.sigma(CalibrationParameter::kMaxThrust), 0.0);
  EXPECT_NEAR(r.correlation(0, 0), 1.0, 1e-12);
  EXPECT_LT(std::abs(r.correlation(0, 1)), 1.0);
  EXPECT_LT(r.rms_position_error, 0.01);
  EXPECT_TRUE(r.at_bounds.empty());
}

// A multi-rate log, as PX4 writes one: position and velocity on every
// tenth row only (10 Hz beside 100 Hz throttle and attitude; the capture
// time with them). The fit integrates through every row's command and
// compares at the fixes: the map comes back as from the full log.
FlightLog EveryTenthFix(FlightLog log) {
  for (const char* c : {"x", "y", "z", "vx", "vy", "vz", "t_capture"}) {
    std::vector<double> column = log.Column(c);
    for (std::size_t r = 0; r < column.size(); ++r) {
      if (r % 10 != 0) column[r] = std::nan("");
    }
    log.SetColumn(c, std::move(column));
  }
  return log;
}

TEST(Calibration, RecoversTheThrottleMapFromAMultiRateLog) {
  const FlightLog up = EveryTenthFix(ThrottleLog(1.4, 1.5, 1.5, 1)),
                  slow = EveryTenthFix(ThrottleLog(1.4, 1.0, 3.0, 2)),
                  fast = EveryTenthFix(ThrottleLog(1.4, 2.0, 1.2, 3));
  const CalibrationResult r =
      Calibrate({{&up, "up"}, {&slow, "slow"}, {&fast, "fast"}}, MassKnown(1.4));
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_EQ(r.status, CalibrationStatus::kConverged) << r.message;
  EXPECT_NEAR(r.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.01 * kMaxThrust);
  EXPECT_NEAR(r.value(CalibrationParameter::kThrustCurve), kCurve, 0.02 * kCurve);
  EXPECT_LT(std::abs(r.value(CalibrationParameter::kMaxThrust) - kMaxThrust),
            3.0 * r.sigma(CalibrationParameter::kMaxThrust));
  // One residual pair per fix, not per row.
  EXPECT_LT(r.residuals, (up.num_rows() + slow.num_rows() + fast.num_rows()) * 6 / 10 + 30);
  // A row with part of the state (a value dropped) is still a hole.
  FlightLog partial = up;
  std::vector<double> x = partial.Column("x");
  for (std::size_t row = 0; row < x.size(); row += 10) x[row] = std::nan("");
  partial.SetColumn("x", std::move(x));
  EXPECT_THROW(Calibrate({{&partial, "partial"}}, MassKnown(1.4)), LogFormatError);
}

TEST(Calibration, MassFromTwoLogsWithAKnownPayloadChange) {
  const FlightLog bare = ThrottleLog(1.4, 1.5, 1.5, 3), loaded = ThrottleLog(1.8, 1.5, 1.5, 4);
  CalibrationOptions o = MassKnown(1.0);  // the mass guess is far off
  o[CalibrationParameter::kMass].fit = true;
  const CalibrationResult r = Calibrate({{&bare, "bare", 0.0}, {&loaded, "loaded", 0.4}}, o);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_NEAR(r.value(CalibrationParameter::kMass), 1.4, 0.01 * 1.4);
  EXPECT_NEAR(r.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.01 * kMaxThrust);
}

TEST(Calibration, MassAndMaxThrustFromOneLogAreNotIdentifiable) {
  const FlightLog up = ThrottleLog(1.4, 1.5, 1.5, 5);
  CalibrationOptions o = MassKnown(1.2);
  o[CalibrationParameter::kMass].fit = true;
  const CalibrationResult r = Calibrate({{&up, "up"}}, o);
  EXPECT_EQ(r.status, CalibrationStatus::kNotIdentifiable);
  EXPECT_FALSE(r.IsUsable());
  EXPECT_NE(r.message.find("mass and max_thrust"), std::string::npos) << r.message;
  // What the data do say: T_max / m.
  EXPECT_NEAR(r.max_thrust_per_mass, kMaxThrust / 1.4, 0.01 * kMaxThrust / 1.4);
  EXPECT_GT(r.max_thrust_per_mass_sigma, 0.0);
  // A prior on the mass makes the split well-posed.
  o[CalibrationParameter::kMass].value = 1.4;
  o[CalibrationParameter::kMass].prior_sigma = 0.01;
  const CalibrationResult with_prior = Calibrate({{&up, "up"}}, o);
  ASSERT_TRUE(with_prior.IsUsable()) << with_prior.message;
  EXPECT_NEAR(with_prior.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.02 * kMaxThrust);
}

TEST(Calibration, EquationErrorAndDerivativeFreeAgree) {
  const FlightLog up = ThrottleLog(1.4, 1.5, 1.5, 6);
  CalibrationOptions o = MassKnown(1.4);
  o.algorithm = CalibrationAlgorithm::kBobyqa;
  const CalibrationResult bobyqa = Calibrate({{&up, "up"}}, o);
  ASSERT_TRUE(bobyqa.IsUsable()) << bobyqa.message;
  EXPECT_NEAR(bobyqa.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.01 * kMaxThrust);
  o.algorithm = CalibrationAlgorithm::kSlsqp;
  o.objective = CalibrationObjective::kEquationError;
  const CalibrationResult equation = Calibrate({{&up, "up"}}, o);
  ASSERT_TRUE(equation.IsUsable()) << equation.message;
  EXPECT_NEAR(equation.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.03 * kMaxThrust);
}

TEST(Calibration, StatusesAndBadInput) {
  const FlightLog up = ThrottleLog(1.4, 1.5, 1.5, 7);
  CalibrationOptions o = MassKnown(1.4);
  o.max_evaluations = 2;
  EXPECT_EQ(Calibrate({{&up, "up"}}, o).status, CalibrationStatus::kIterationLimit);
  o = MassKnown(1.4);
  o[CalibrationParameter::kMaxThrust].lower = 40.0;
  o[CalibrationParameter::kMaxThrust].upper = 20.0;
  try {
    Calibrate({{&up, "up"}}, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_thrust: impossible bounds"), std::string::npos)
        << e.what();
  }
  o = MassKnown(1.4);
  o[CalibrationParameter::kMaxThrust].upper = 28.0;  // below the truth: ends on it
  const CalibrationResult bounded = Calibrate({{&up, "up"}}, o);
  EXPECT_EQ(bounded.at_bounds, (std::vector<std::string>{"max_thrust"}));
  FlightLog no_throttle;
  no_throttle.AddColumn("t");
  no_throttle.AppendRow({0.0});
  EXPECT_THROW(Calibrate({{&no_throttle, "empty.csv"}}, MassKnown(1.4)), LogFormatError);
  const FlightLog no_voltage = KinematicsAndThrottle(up);
  o = MassKnown(1.4);
  o.reference_voltage = 16.0;  // needs a voltage column
  try {
    Calibrate({{&no_voltage, "up.csv"}}, o);
    FAIL();
  } catch (const LogFormatError& e) {
    EXPECT_EQ(e.file(), "up.csv");
    EXPECT_NE(e.rule().find("no 'voltage' column"), std::string::npos) << e.what();
  }
}

TEST(Calibration, HoverThrottleShortcut) {
  const FlightLog up = ThrottleLog(1.4, 1.5, 1.5, 8);
  const std::optional<double> hover = HoverThrottle(up, kCurve);
  ASSERT_TRUE(hover.has_value());
  EXPECT_NEAR(MaxThrustFromHover(*hover, 1.4, kCurve), kMaxThrust, 0.02 * kMaxThrust);
  // As a result: T_max from the hover, the rest as the options hold it.
  CalibrationOptions o = MassKnown(1.4);
  o[CalibrationParameter::kThrustCurve].value = kCurve;
  const std::optional<CalibrationResult> r = HoverShortcut(up, o);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->IsUsable());
  EXPECT_EQ(r->value(CalibrationParameter::kMaxThrust), MaxThrustFromHover(*hover, 1.4, kCurve));
  EXPECT_EQ(r->value(CalibrationParameter::kThrustCurve), kCurve);
  // A log with under 3 s of flight has none.
  const FlightLog whole = KinematicsAndThrottle(up);
  FlightLog brief;
  for (const std::string& c : whole.column_names()) brief.AddColumn(c);
  for (std::size_t k = 0; k < whole.num_rows() && whole.Column("t")[k] < 2.0; ++k) {
    std::vector<double> row;
    for (const std::string& c : whole.column_names()) row.push_back(whole.Column(c)[k]);
    brief.AppendRow(row);
  }
  EXPECT_FALSE(HoverShortcut(brief, o).has_value());
}

// From a vehicle to the fit's options and back, with the fitted values.
TEST(Calibration, VehicleInAndOut) {
  VehicleParameters v;
  v.mass = 2.0;
  v.drag = {0.1, 0.05};
  v.thrust_model = {40.0, 0.3, 0.0};
  v.rotor_radius = 0.1;
  v.arm_length = 0.3;
  v.top_offset = 0.05;
  CalibrationOptions o;
  StartFromVehicle(v, 2.1, &o);
  EXPECT_EQ(o[CalibrationParameter::kMass].value, 2.1);
  EXPECT_EQ(o[CalibrationParameter::kDragHorizontal].value, 0.1);
  EXPECT_EQ(o[CalibrationParameter::kDragVertical].value, 0.05);
  EXPECT_EQ(o[CalibrationParameter::kMaxThrust].value, 40.0);
  EXPECT_EQ(o[CalibrationParameter::kThrustCurve].value, 0.3);
  EXPECT_EQ(o.rotor_radius, 0.1);
  EXPECT_EQ(o.arm_length, 0.3);
  EXPECT_EQ(o.top_offset, 0.05);
  CalibrationResult r;
  r.values = {2.1, 38.0, 0.35, 0.12, 0.07, 1.0};
  r.sigmas = {0.0, 0.2, 0.01, 0.0, 0.0, 0.0};
  o.reference_voltage = 15.0;
  const VehicleParameters out = CalibratedVehicle(v, r, o);
  EXPECT_EQ(out.mass, 2.1);
  EXPECT_EQ(out.drag.horizontal, 0.12);
  EXPECT_EQ(out.drag.vertical, 0.07);
  EXPECT_EQ(out.thrust_model.max_thrust, 38.0);
  EXPECT_EQ(out.thrust_model.curve, 0.35);
  EXPECT_EQ(out.thrust_model.reference_voltage, 15.0);
  EXPECT_EQ(out.arm_length, 0.3);  // untouched
  EXPECT_EQ(FittedParameterLines(r, o),
            (std::vector<std::string>{"max_thrust = 38 +- 0.2 (1 sigma)",
                                      "thrust_curve = 0.35 +- 0.01 (1 sigma)"}));
}

TEST(Calibration, VoltageCompensationIsFittedThrough) {
  // The vehicle's throttle map compensates the battery sag: (V / 15 V)^2.
  std::vector<FlightLog> flights;
  for (std::uint64_t seed : {1, 2, 3}) {
    SimulationOptions o = Climb(1.4, 1.5, 1.0 + 0.5 * seed, seed);
    o.plant.vehicle.thrust_model.reference_voltage = 15.0;
    o.approach.hover_time = 2.0;
    o.duration = 6.0;
    flights.push_back(ThrottleLog(o));
  }
  CalibrationOptions c = MassKnown(1.4);
  c.reference_voltage = 15.0;
  const CalibrationResult r =
      Calibrate({{&flights[0], "a"}, {&flights[1], "b"}, {&flights[2], "c"}}, c);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_NEAR(r.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.01 * kMaxThrust);
  EXPECT_NEAR(r.value(CalibrationParameter::kThrustCurve), kCurve, 0.02 * kCurve);
}

TEST(Calibration, CeilingAlphaFromFlightsAtKnownDistances) {
  // PID flights holding 11 and 16 cm below a ceiling of alpha 1.6, logged
  // with the distance; the throttle map and mass are known.
  std::vector<FlightLog> flights;
  for (double distance : {0.11, 0.16}) {
    SimulationOptions o;  // the paper's approach, under the ceiling
    o.plant.vehicle.thrust_model = {kMaxThrust, kCurve, 0.0};
    o.log_throttle = true;
    o.plant.proximity.alpha = 1.6;
    o.approach.target_distance = distance;
    o.mocap.seed = 9;
    flights.push_back(ThrottleLog(o));
  }
  CalibrationOptions c = MassKnown(1.4);
  c[CalibrationParameter::kMaxThrust] = {false, kMaxThrust, 0.0, 0.0, 0.0};
  c[CalibrationParameter::kThrustCurve] = {false, kCurve, 0.0, 0.0, 0.0};
  c[CalibrationParameter::kCeilingAlpha] = {true, 0.5, 0.0, 5.0, 0.0};
  const CalibrationResult r = Calibrate({{&flights[0], "11cm"}, {&flights[1], "16cm"}}, c);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  // The simulator's effect is per rotor (tilt matters), the fit's collective.
  EXPECT_NEAR(r.value(CalibrationParameter::kCeilingAlpha), 1.6, 0.1);
  EXPECT_GT(r.sigma(CalibrationParameter::kCeilingAlpha), 0.0);
  // Without the ceiling_distance column the fit says what it lacks.
  const FlightLog blind = KinematicsAndThrottle(flights[0]);
  try {
    Calibrate({{&blind, "blind.csv"}}, c);
    FAIL();
  } catch (const LogFormatError& e) {
    EXPECT_EQ(e.file(), "blind.csv");
    EXPECT_NE(e.rule().find("no 'ceiling_distance' column"), std::string::npos) << e.what();
  }
}

CalibrationOptions CeilingOnly() {
  CalibrationOptions c = MassKnown(1.4);
  c[CalibrationParameter::kMaxThrust] = {false, kMaxThrust, 0.0, 0.0, 0.0};
  c[CalibrationParameter::kThrustCurve] = {false, kCurve, 0.0, 0.0, 0.0};
  c[CalibrationParameter::kCeilingAlpha] = {true, 0.8, 0.0, 5.0, 0.0};
  return c;
}

// The Force-NMPC holding 1, 3 and 6 cm below ceilings of alpha 0.43, 1 and
// 1.6 (it holds without sticking, touching at most briefly): alpha within
// 10 % and within 3 sigma. Samples in contact, where the ceiling holds the
// vehicle with a force no model knows, are left out.
class CeilingAlpha : public ::testing::TestWithParam<double> {};

TEST_P(CeilingAlpha, RecoveredFromAForceNmpcHold) {
  for (double alpha : {0.43, 1.0, 1.6}) {
    SimulationOptions o;
    o.plant.vehicle.thrust_model = {kMaxThrust, kCurve, 0.0};
    o.log_throttle = true;
    o.plant.proximity.alpha = alpha;
    o.approach.target_distance = GetParam();
    o.controller = ControllerKind::kForceNmpc;
    o.force_switch_time = 1.0;
    const FlightLog flight = ThrottleLog(o);
    const CalibrationResult r = Calibrate({{&flight, "hold"}}, CeilingOnly());
    ASSERT_TRUE(r.IsUsable()) << r.message;
    const double fitted = r.value(CalibrationParameter::kCeilingAlpha);
    std::printf("alpha %.2f at %.2f m: %.4f +- %.4f\n", alpha, GetParam(), fitted,
                r.sigma(CalibrationParameter::kCeilingAlpha));
    EXPECT_NEAR(fitted, alpha, 0.1 * alpha) << alpha;
    EXPECT_LT(std::abs(fitted - alpha), 3.0 * r.sigma(CalibrationParameter::kCeilingAlpha))
        << alpha << ": " << fitted << " +- " << r.sigma(CalibrationParameter::kCeilingAlpha);
  }
}

INSTANTIATE_TEST_SUITE_P(Distances, CeilingAlpha, ::testing::Values(0.01, 0.03, 0.06));

// A PID that sticks leaves only its fast approach to read alpha from, and
// alpha reads high from its logged (commanded) thrust: over six seeds +11 %
// at 1 cm and +7 % at 6 cm. Logged as the rotors deliver it (free-air
// k_f sum w^2, after the four motors' lags and clamps) the same flights
// read within 5 %: the bias is in the command's path to the rotors, which
// the fit's single collective motor stands for, not in the ceiling model.
TEST(Calibration, PidStuckAlphaBiasIsInTheCommandsPathToTheRotors) {
  for (auto [alpha, distance] : {std::pair{0.43, 0.01}, std::pair{1.6, 0.06}}) {
    double commanded = 0.0, delivered = 0.0;
    const int seeds = 6;
    for (int seed = 1; seed <= seeds; ++seed) {
      for (bool rotor_thrust : {false, true}) {
        SimulationOptions o;
        o.controller = ControllerKind::kPid;
        o.plant.vehicle.thrust_model = {kMaxThrust, kCurve, 0.0};
        o.log_throttle = !rotor_thrust;
        o.log_rotor_thrust = rotor_thrust;
        o.plant.proximity.alpha = alpha;
        o.approach.target_distance = distance;
        o.mocap.seed = static_cast<std::uint64_t>(seed);
        const SimulationResult flown = Simulate(o);
        ASSERT_TRUE(flown.summary.ended_stuck) << seed;
        CalibrationOptions c = CeilingOnly();
        if (rotor_thrust) c.motor_time_constant = 0.0;  // already the rotors' thrust
        const CalibrationResult r = Calibrate({{&flown.log, "pid"}}, c);
        ASSERT_TRUE(r.IsUsable()) << r.message;
        (rotor_thrust ? delivered : commanded) +=
            r.value(CalibrationParameter::kCeilingAlpha) / seeds;
      }
    }
    SCOPED_TRACE("alpha " + std::to_string(alpha));
    EXPECT_GT(commanded / alpha - 1.0, 0.04) << commanded;
    EXPECT_LT(std::abs(delivered / alpha - 1.0), 0.05) << delivered;
  }
}

// The ceiling's form, where the logs can tell: a hold under a momentum
// ceiling prefers the momentum form; one under the inverted
// Cheeseman-Bennett (stress) ceiling prefers that, and says alpha is only
// the momentum form's closest fit.
TEST(Calibration, CeilingFormFromTheLogs) {
  for (CeilingModel truth :
       {CeilingModel::kMomentumTheory, CeilingModel::kInvertedCheesemanBennett}) {
    SimulationOptions o;
    o.plant.vehicle.thrust_model = {kMaxThrust, kCurve, 0.0};
    o.log_throttle = true;
    o.plant.proximity.ceiling_model = truth;
    o.approach.target_distance = 0.03;
    o.controller = ControllerKind::kForceNmpc;
    o.force_switch_time = 1.0;
    const FlightLog flight = ThrottleLog(o);
    const CalibrationResult r = Calibrate({{&flight, "hold"}}, CeilingOnly());
    ASSERT_TRUE(r.IsUsable()) << r.message;
    const CeilingFormComparison& c = r.ceiling_forms;
    std::printf(
        "%s ceiling: alpha %.3f +- %.3f; chi-square momentum %.1f, stress %.1f; "
        "prefers %s by %.1f\n",
        CeilingModelName(truth).c_str(), r.value(CalibrationParameter::kCeilingAlpha),
        r.sigma(CalibrationParameter::kCeilingAlpha), c.momentum_chi_square, c.stress_chi_square,
        CeilingModelName(c.preferred).c_str(), c.evidence);
    EXPECT_EQ(c.preferred, truth);
    EXPECT_GT(c.evidence, CeilingFormComparison::kDecisive);
    const bool says = r.message.find("prefer the inverted Cheeseman-Bennett") != std::string::npos;
    EXPECT_EQ(says, truth == CeilingModel::kInvertedCheesemanBennett) << r.message;
    // The hover shortcut reads the hover away from the ceiling, not the hold.
    const std::optional<double> hover = HoverThrottle(flight, kCurve);
    ASSERT_TRUE(hover.has_value());
    EXPECT_NEAR(MaxThrustFromHover(*hover, 1.4, kCurve), kMaxThrust, 0.01 * kMaxThrust);
  }
}

TEST(Calibration, CeilingAlphaFromAThrustLogAndNotFromFarAway) {
  // A log in newtons (no throttle) serves a fit that does not involve the
  // throttle map.
  SimulationOptions o;
  o.plant.proximity.alpha = 1.0;
  o.approach.target_distance = 0.03;
  o.controller = ControllerKind::kForceNmpc;
  o.force_switch_time = 1.0;
  const FlightLog newtons = Simulate(o).log;
  ASSERT_FALSE(newtons.HasColumn("throttle"));
  const CalibrationResult r = Calibrate({{&newtons, "newtons"}}, CeilingOnly());
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_NEAR(r.value(CalibrationParameter::kCeilingAlpha), 1.0, 0.1);
  // A fit of the map still needs the throttle, and says so.
  try {
    Calibrate({{&newtons, "newtons.csv"}}, MassKnown(1.4));
    FAIL();
  } catch (const LogFormatError& e) {
    EXPECT_NE(e.rule().find("no 'throttle' column"), std::string::npos) << e.what();
  }
  // A flight that never comes near the ceiling cannot give alpha, and says why.
  o.approach.start_distance = 1.2;
  o.approach.target_distance = 1.0;
  const FlightLog far = Simulate(o).log;
  const CalibrationResult blind = Calibrate({{&far, "far"}}, CeilingOnly());
  EXPECT_EQ(blind.status, CalibrationStatus::kNotIdentifiable);
  EXPECT_NE(blind.message.find("ceiling_alpha is not determined"), std::string::npos)
      << blind.message;
  EXPECT_NE(blind.message.find("came no closer than 1.0"), std::string::npos) << blind.message;
}

// A 10 s flight in an outdoor-like force: a 0.8 N gust at 0.3 Hz on x and
// z and a -1 N step on z at 4 s.
SimulationOptions InAGust(SimulationOptions o) {
  o.duration = 10.0;
  o.force_sine_amplitude = {0.8, 0.0, 0.8};
  o.force_sine_frequency = 0.3;
  o.force_step = {0.0, 0.0, -1.0};
  o.force_step_time = 4.0;
  return o;
}

// An unmodelled force (a gust and a step, as outdoors) leaves the throttle
// map biased; the fit says it does not explain the logs.
TEST(Calibration, WindIsAPoorFitNotASilentBias) {
  std::vector<FlightLog> flights;
  for (std::uint64_t seed : {1, 2}) {
    flights.push_back(ThrottleLog(InAGust(Climb(1.4, 1.0 + 0.5 * seed, 1.5 + 0.5 * seed, seed))));
  }
  const CalibrationResult r = Calibrate({{&flights[0], "a"}, {&flights[1], "b"}}, MassKnown(1.4));
  EXPECT_EQ(r.status, CalibrationStatus::kPoorFit) << r.reduced_chi_square;
  EXPECT_FALSE(r.IsUsable());
  EXPECT_NE(r.message.find("reduced chi-square"), std::string::npos) << r.message;
  EXPECT_GT(std::abs(r.value(CalibrationParameter::kMaxThrust) - kMaxThrust), 0.01 * kMaxThrust);
}

// In the same gusty air, fast vertical steps (the climbs of a calibration
// flight) with the force fitted as a nuisance (the prediction-error
// filter's force): the map holds, its uncertainty covers the error, and
// the measurement noise comes out as the simulator's.
TEST(Calibration, WindAsANuisanceForceLeavesTheMapUnbiased) {
  std::vector<FlightLog> flights;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    flights.push_back(ThrottleLog(InAGust(Climb(1.4, 0.5 * seed, 0.6 + 0.2 * seed, seed))));
  }
  CalibrationOptions c = MassKnown(1.4);
  c.objective = CalibrationObjective::kPredictionError;
  std::vector<CalibrationLog> logs;
  for (const FlightLog& f : flights) logs.push_back({&f, "gusty"});
  const CalibrationResult r = Calibrate(logs, c);
  ASSERT_EQ(r.status, CalibrationStatus::kConverged) << r.message;
  const double t_max = r.value(CalibrationParameter::kMaxThrust);
  const double sigma = r.sigma(CalibrationParameter::kMaxThrust);
  const double curve = r.value(CalibrationParameter::kThrustCurve);
  std::printf("T_max %.3f +- %.3f N, f %.4f +- %.4f, retained %.2g, rounds %d, chi2 %.2f\n", t_max,
              sigma, curve, r.sigma(CalibrationParameter::kThrustCurve),
              r.information_retained[static_cast<int>(CalibrationParameter::kMaxThrust)],
              r.noise_rounds, r.reduced_chi_square);
  EXPECT_NEAR(t_max, kMaxThrust, 0.01 * kMaxThrust);
  EXPECT_LT(std::abs(t_max - kMaxThrust), 3.0 * sigma);
  EXPECT_NEAR(curve, kCurve, 0.1 * kCurve);
  // The gusts do not leak into the measurement noise. (Vertical position
  // reads about 20 % above the motion capture's in calm air too: the
  // plant's rotor-level thrust ripple, which a collective thrust map does
  // not model, looks like position noise at 100 Hz.)
  const MotionCaptureOptions truth;
  EXPECT_NEAR(r.noise_levels.position[0], truth.position_noise, 0.2 * truth.position_noise);
  EXPECT_GT(r.noise_levels.position[1], truth.position_noise);
  EXPECT_LT(r.noise_levels.position[1], 1.5 * truth.position_noise);
  for (int g = 0; g < 2; ++g) {
    EXPECT_NEAR(r.noise_levels.velocity[g], truth.velocity_noise, 0.2 * truth.velocity_noise);
  }
  // The force costs the map most of its information, and the result says so.
  const double retained =
      r.information_retained[static_cast<int>(CalibrationParameter::kMaxThrust)];
  EXPECT_GT(retained, 0.0);
  EXPECT_LT(retained, 1.0);
}

// In calm air the nuisance force finds nothing to explain: the map as with
// the output error, a random walk near its floor.
TEST(Calibration, PredictionErrorInCalmAir) {
  const FlightLog up = ThrottleLog(1.4, 1.5, 1.5, 1), slow = ThrottleLog(1.4, 1.0, 3.0, 2);
  CalibrationOptions c = MassKnown(1.4);
  c.objective = CalibrationObjective::kPredictionError;
  const CalibrationResult r = Calibrate({{&up, "up"}, {&slow, "slow"}}, c);
  ASSERT_EQ(r.status, CalibrationStatus::kConverged) << r.message;
  EXPECT_NEAR(r.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.002 * kMaxThrust);
  EXPECT_NEAR(r.value(CalibrationParameter::kThrustCurve), kCurve, 0.05 * kCurve);
  for (int g = 0; g < 2; ++g) {  // N/sqrt(s) and N/s/sqrt(s); about 0.3 and 1.7 in the gusts
    EXPECT_LT(r.noise_levels.force_random_walk[g], 0.01);
    EXPECT_LT(r.noise_levels.force_rate_random_walk[g], 0.01);
  }
}

TEST(Calibration, GlobalStartFindsTheMapFromAnywhereInTheBounds) {
  const FlightLog up = ThrottleLog(1.4, 1.5, 1.5, 1), slow = ThrottleLog(1.4, 1.0, 3.0, 2),
                  fast = ThrottleLog(1.4, 2.0, 1.2, 3);
  CalibrationOptions o = MassKnown(1.4);
  o[CalibrationParameter::kMaxThrust] = {true, 90.0, 10.0, 100.0, 0.0};  // far off
  o[CalibrationParameter::kThrustCurve] = {true, 0.95, 0.0, 1.0, 0.0};
  o.global_start = true;
  o.max_evaluations = 600;
  const CalibrationResult r = Calibrate({{&up, "up"}, {&slow, "slow"}, {&fast, "fast"}}, o);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_NEAR(r.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.01 * kMaxThrust);
  EXPECT_NEAR(r.value(CalibrationParameter::kThrustCurve), kCurve, 0.01 * kCurve);
}

// Climbs level: the body z axis is vertical, so they excite the vertical
// rotor drag (the horizontal one held at the plant's).
TEST(Calibration, VerticalRotorDragWithTheThrottleMap) {
  std::vector<FlightLog> flights;
  for (std::uint64_t seed : {1, 2, 3}) {
    SimulationOptions o = Climb(1.4, 0.5 + 0.5 * seed, 1.0 + 0.5 * seed, seed);
    o.plant.vehicle.drag = {0.2, 0.3};
    o.duration = 6.0;
    flights.push_back(ThrottleLog(o));
  }
  CalibrationOptions c = MassKnown(1.4);
  c[CalibrationParameter::kDragHorizontal] = {false, 0.2, 0.0, 5.0, 0.0};
  c[CalibrationParameter::kDragVertical] = {true, 0.0, 0.0, 5.0, 0.0};
  const CalibrationResult r =
      Calibrate({{&flights[0], "a"}, {&flights[1], "b"}, {&flights[2], "c"}}, c);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_NEAR(r.value(CalibrationParameter::kDragVertical), 0.3, 0.03);
  EXPECT_NEAR(r.value(CalibrationParameter::kMaxThrust), kMaxThrust, 0.01 * kMaxThrust);
  EXPECT_EQ(r.fitted.size(), 3u);
}

// The objective's gradient, as NLopt gets it from the Jets, against central
// differences of its residuals, for every objective, with the voltage, the
// drag and the ceiling in the model.
TEST(CalibrationObjective, JetGradientsMatchFiniteDifferences) {
  using calibration_internal::FilterGains;
  using calibration_internal::ForEachResidual;
  using Jet = ceres::Jet<double, kNumCalibrationParameters>;
  SimulationOptions o;
  o.plant.vehicle.thrust_model = {kMaxThrust, kCurve, 15.0};
  o.plant.vehicle.drag = {0.25, 0.2};
  o.log_throttle = true;
  o.approach.target_distance = 0.05;
  o.duration = 5.0;
  const FlightLog flight = ThrottleLog(o);
  CalibrationOptions c = MassKnown(1.4);
  c.reference_voltage = 15.0;
  const std::vector<calibration_internal::Samples> samples = {
      calibration_internal::PrepareSamples({&flight, "flight"}, c, true, true, true)};
  const std::array<double, kNumCalibrationParameters> theta = {1.45, 31.0, 0.35, 0.15, 0.1, 0.9};
  for (CalibrationObjective objective :
       {CalibrationObjective::kOutputError, CalibrationObjective::kEquationError,
        CalibrationObjective::kPredictionError}) {
    c.objective = objective;
    FilterGains gains;
    const FilterGains* filter = nullptr;
    if (objective == CalibrationObjective::kPredictionError) {
      calibration_internal::ComputeFilterGains(
          samples, calibration_internal::InitialNoiseLevels(c, 1.4), 1.4, &gains);
      filter = &gains;
    }
    auto residuals = [&](const std::array<double, kNumCalibrationParameters>& at) {
      std::vector<double> r;
      EXPECT_TRUE(ForEachResidual(samples, c, true, CeilingModel::kMomentumTheory, at.data(),
                                  filter, [&](double v, int, int) { r.push_back(v); }));
      return r;
    };
    Jet jets[kNumCalibrationParameters];
    for (int i = 0; i < kNumCalibrationParameters; ++i) jets[i] = Jet(theta[i], i);
    std::vector<Jet> analytic;
    ASSERT_TRUE(ForEachResidual(samples, c, true, CeilingModel::kMomentumTheory, jets, filter,
                                [&](const Jet& v, int, int) { analytic.push_back(v); }));
    for (int j = 0; j < kNumCalibrationParameters; ++j) {
      const double step = 1e-6 * std::max(1.0, std::abs(theta[j]));
      auto plus = theta, minus = theta;
      plus[j] += step;
      minus[j] -= step;
      const std::vector<double> up = residuals(plus), down = residuals(minus);
      ASSERT_EQ(up.size(), analytic.size());
      double error = 0.0, scale = 1.0;
      for (std::size_t k = 0; k < analytic.size(); ++k) {
        error = std::max(error, std::abs((up[k] - down[k]) / (2.0 * step) - analytic[k].v[j]));
        scale = std::max(scale, std::abs(analytic[k].v[j]));
      }
      EXPECT_LT(error, 1e-5 * scale)
          << CalibrationObjectiveName(objective) << ", "
          << CalibrationParameterName(static_cast<CalibrationParameter>(j));
    }
  }
}

}  // namespace
}  // namespace proxima
