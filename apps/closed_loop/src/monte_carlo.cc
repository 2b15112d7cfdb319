#include "proxima/closed_loop/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "proxima/models/parallel_for.h"

namespace proxima {
namespace {

// Non-finite values in the flight's log: the state and commands always, the
// force estimate from its first finite value on.
int CountNonFinite(const FlightLog& log) {
  int count = 0;
  for (const char* c : {"x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw"}) {
    for (double v : log.Column(c)) count += !std::isfinite(v);
  }
  const char* thrust = log.HasColumn("thrust") ? "thrust" : "throttle";
  for (double v : log.Column(thrust)) count += !std::isfinite(v);
  for (const char* c : {"fx_est", "fy_est", "fz_est"}) {
    bool started = false;
    for (double v : log.Column(c)) {
      started = started || std::isfinite(v);
      count += started && !std::isfinite(v);
    }
  }
  return count;
}

// Each outer loop, and the NMPCs with each force prediction.
std::vector<MonteCarloController> EveryMonteCarloController() {
  std::vector<MonteCarloController> every;
  for (const std::string& name : ControllerKindNames()) {
    const ControllerKind kind = ParseControllerKind(name);
    every.emplace_back(kind);
    if (kind != ControllerKind::kPid) every.emplace_back(kind, NmpcForcePrediction::kProximity);
  }
  return every;
}

}  // namespace

const char* MonteCarloFactorName(int factor) {
  static const char* const kNames[kMonteCarloFactors] = {
      "mass_error", "thrust_scale_error", "alpha",      "latency_s",       "drop",
      "outliers",   "motor_tau_s",        "distance_m", "nmpc_alpha_ratio"};
  return factor >= 0 && factor < kMonteCarloFactors ? kNames[factor] : "?";
}

std::string MonteCarloControllerName(const MonteCarloController& controller) {
  const std::string kind = ControllerKindName(controller.kind);
  return controller.force == NmpcForcePrediction::kConstant
             ? kind
             : kind + "-" + NmpcForcePredictionName(controller.force);
}

MonteCarloController ParseMonteCarloController(const std::string& name) {
  for (const MonteCarloController& c : EveryMonteCarloController()) {
    if (MonteCarloControllerName(c) == name) return c;
  }
  std::string choices;
  for (const std::string& known : MonteCarloControllerNames()) {
    choices += (choices.empty() ? "" : ", ") + known;
  }
  throw std::invalid_argument("unknown controller '" + name + "' (expected " + choices + ")");
}

std::vector<MonteCarloController> ParseMonteCarloControllers(
    const std::vector<std::string>& names) {
  std::vector<MonteCarloController> controllers;
  for (const std::string& name : names) controllers.push_back(ParseMonteCarloController(name));
  return controllers;
}

std::vector<std::string> MonteCarloControllerNames() {
  std::vector<std::string> names;
  for (const MonteCarloController& c : EveryMonteCarloController()) {
    names.push_back(MonteCarloControllerName(c));
  }
  return names;
}

std::string FlightOutcomeName(FlightOutcome outcome) {
  switch (outcome) {
    case FlightOutcome::kLostControl:
      return "lost_control";
    case FlightOutcome::kStuck:
      return "stuck";
    case FlightOutcome::kTouches:
      return "touches";
    case FlightOutcome::kHolds:
      break;
  }
  return "holds";
}

bool MonteCarloOptions::IsValid(std::string* error) const {
  if (draws < 1) {
    *error = "the Monte Carlo needs at least one draw";
    return false;
  }
  if (controllers.empty()) {
    *error = "the Monte Carlo needs at least one controller";
    return false;
  }
  for (int f = 0; f < kMonteCarloFactors; ++f) {
    if (!(ranges[f][0] <= ranges[f][1]) || !std::isfinite(ranges[f][0]) ||
        !std::isfinite(ranges[f][1])) {
      *error = std::string("the range of ") + MonteCarloFactorName(f) + " needs low <= high";
      return false;
    }
  }
  if (ranges[kMassError][0] <= -1.0 || ranges[kThrustScaleError][0] <= -1.0 ||
      ranges[kCeilingAlpha][0] < 0.0 || ranges[kMocapLatency][0] < 0.0 ||
      ranges[kMocapDrop][0] < 0.0 || ranges[kMocapDrop][1] >= 1.0 ||
      ranges[kMocapOutliers][0] < 0.0 || ranges[kMocapOutliers][1] >= 1.0 ||
      ranges[kMotorTimeConstant][0] <= 0.0 || ranges[kTargetDistance][0] < 0.0) {
    *error =
        "a Monte Carlo range is outside physics (errors > -100 %, probabilities in [0, 1), "
        "time constant > 0, distances >= 0)";
    return false;
  }
  if (!(ranges[kNmpcAlphaRatio][0] > 0.0)) {
    *error = "the range of nmpc_alpha_ratio needs low > 0";
    return false;
  }
  // Each controller's flight as a draw applies it (at the ranges' low ends).
  MonteCarloDraw low;
  for (int f = 0; f < kMonteCarloFactors; ++f) low[f] = ranges[f][0];
  for (const MonteCarloController& controller : controllers) {
    if (!ApplyDraw(base, low, base.mocap.seed, controller).IsValid(error)) return false;
  }
  return true;
}

std::vector<MonteCarloDraw> DrawMonteCarlo(const MonteCarloOptions& options) {
  std::mt19937_64 rng(options.seed);
  // The ratio from a stream of its own: the factors before it are drawn as
  // they were before it existed.
  std::mt19937_64 ratio_rng(options.seed ^ 0x616c706861ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<MonteCarloDraw> draws(options.draws);
  for (MonteCarloDraw& draw : draws) {
    for (int f = 0; f < kNmpcAlphaRatio; ++f) {
      const auto& [low, high] = options.ranges[f];
      draw[f] = low + (high - low) * unit(rng);
    }
    const auto& [low, high] = options.ranges[kNmpcAlphaRatio];
    draw[kNmpcAlphaRatio] = low * std::pow(high / low, unit(ratio_rng));  // log-uniform
  }
  return draws;
}

SimulationOptions ApplyDraw(const SimulationOptions& base, const MonteCarloDraw& draw,
                            std::uint64_t sensor_seed, const MonteCarloController& controller) {
  SimulationOptions o = base;
  o.controller = controller.kind;
  KeepDelayCompensationWhereEstimated(&o);
  o.nmpc_force = controller.force;
  if (controller.force == NmpcForcePrediction::kProximity) {
    o.nmpc_alpha = draw[kCeilingAlpha] * draw[kNmpcAlphaRatio];
  }
  o.model_mass = base.plant.vehicle.mass * (1.0 + draw[kMassError]);
  o.delivered_thrust_scale = 1.0 + draw[kThrustScaleError];
  o.plant.proximity.alpha = draw[kCeilingAlpha];
  o.mocap.latency = draw[kMocapLatency];
  o.mocap.drop_probability = draw[kMocapDrop];
  o.mocap.outlier_probability = draw[kMocapOutliers];
  o.plant.vehicle.motor_time_constant = draw[kMotorTimeConstant];
  o.approach.target_distance = draw[kTargetDistance];
  o.mocap.seed = sensor_seed;
  return o;
}

FlightOutcome ClassifyFlight(const SimulationSummary& summary) {
  if (summary.lost_control) return FlightOutcome::kLostControl;
  if (summary.ended_stuck) return FlightOutcome::kStuck;
  if (summary.contact_time > 0.0) return FlightOutcome::kTouches;
  return FlightOutcome::kHolds;
}

MonteCarloResult RunMonteCarlo(const MonteCarloOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const std::vector<MonteCarloDraw> draws = DrawMonteCarlo(options);
  MonteCarloResult result;
  for (int d = 0; d < options.draws; ++d) {
    for (const MonteCarloController& controller : options.controllers) {
      MonteCarloFlight flight;
      flight.draw = d;
      flight.factors = draws[d];
      flight.controller = controller;
      result.flights.push_back(flight);
    }
  }
  ParallelFor(result.flights.size(), options.threads, [&](std::size_t i) {
    MonteCarloFlight& flight = result.flights[i];
    const SimulationOptions o =
        ApplyDraw(options.base, flight.factors,
                  options.seed * 1000003u + static_cast<unsigned>(flight.draw), flight.controller);
    try {
      SimulationResult flown = Simulate(o);
      flight.summary = flown.summary;
      flight.outcome = ClassifyFlight(flown.summary);
      flight.nan_count = CountNonFinite(flown.log);
      if (options.keep_failure_logs && flight.outcome != FlightOutcome::kHolds) {
        flight.log = std::move(flown.log);
      }
    } catch (const std::exception& e) {
      flight.error = e.what();
      flight.outcome = FlightOutcome::kLostControl;
    }
  });
  return result;
}

std::vector<MonteCarloBin> BinMonteCarlo(const MonteCarloOptions& options,
                                         const MonteCarloResult& result, int bins) {
  std::vector<MonteCarloBin> table;
  for (int f = 0; f < kMonteCarloFactors; ++f) {
    const auto& [low, high] = options.ranges[f];
    for (int b = 0; b < bins; ++b) {
      for (const MonteCarloController& controller : options.controllers) {
        MonteCarloBin bin;
        bin.factor = f;
        bin.bin = b;
        bin.low = low + (high - low) * b / bins;
        bin.high = low + (high - low) * (b + 1) / bins;
        bin.controller = controller;
        for (const MonteCarloFlight& flight : result.flights) {
          if (flight.controller != controller) continue;
          const double v = flight.factors[f];
          const int index =
              high > low ? std::min(bins - 1, static_cast<int>(bins * (v - low) / (high - low)))
                         : 0;
          if (index != b) continue;
          ++bin.flights;
          bin.holds += flight.outcome == FlightOutcome::kHolds;
        }
        table.push_back(bin);
      }
    }
  }
  return table;
}

}  // namespace proxima
