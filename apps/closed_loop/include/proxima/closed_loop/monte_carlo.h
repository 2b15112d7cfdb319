#ifndef PROXIMA_CLOSED_LOOP_MONTE_CARLO_H_
#define PROXIMA_CLOSED_LOOP_MONTE_CARLO_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "proxima/closed_loop/simulation.h"

namespace proxima {

/// The factors a Monte Carlo flight draws, each uniform over its range
/// (kNmpcAlphaRatio uniform in its logarithm).
enum MonteCarloFactor {
  kMassError,          ///< the controller's and estimator's mass / the true one - 1 [-]
  kThrustScaleError,   ///< delivered / commanded thrust - 1 [-]
  kCeilingAlpha,       ///< the momentum model's alpha [-]
  kMocapLatency,       ///< motion capture, capture to delivery [s]
  kMocapDrop,          ///< chance a frame is lost [-]
  kMocapOutliers,      ///< chance a frame is an outlier (5 cm) [-]
  kMotorTimeConstant,  ///< [s]
  kTargetDistance,     ///< vehicle top to ceiling to hold [m]
  /// The alpha a proximity NMPC believes / the plant's [-] (drawn from a
  /// stream of its own, so the other factors' draws are as without it).
  kNmpcAlphaRatio,
  kMonteCarloFactors,
};

/// "mass_error", "thrust_scale_error", "alpha", "latency_s", "drop",
/// "outliers", "motor_tau_s", "distance_m", "nmpc_alpha_ratio".
const char* MonteCarloFactorName(int factor);

/// A controller the Monte Carlo flies: an outer loop and, for the NMPCs,
/// what it predicts of the force (a ControllerKind alone: the constant
/// prediction, the paper's).
struct MonteCarloController {
  MonteCarloController(ControllerKind outer_loop = ControllerKind::kPid,  // NOLINT: a kind is one
                       NmpcForcePrediction prediction = NmpcForcePrediction::kConstant)
      : kind(outer_loop), force(prediction) {}
  ControllerKind kind;
  NmpcForcePrediction force;

  bool operator==(const MonteCarloController& o) const {
    return kind == o.kind && force == o.force;
  }
  bool operator!=(const MonteCarloController& o) const { return !(*this == o); }
};
/// "pid", "nmpc", "force-nmpc", or an NMPC's name with "-proximity"
/// ("force-nmpc-proximity"); the parser throws std::invalid_argument naming
/// the choices, which the list gives.
std::string MonteCarloControllerName(const MonteCarloController& controller);
MonteCarloController ParseMonteCarloController(const std::string& name);
/// ParseMonteCarloController of each name.
std::vector<MonteCarloController> ParseMonteCarloControllers(const std::vector<std::string>& names);
std::vector<std::string> MonteCarloControllerNames();

/// One draw: a value per factor.
using MonteCarloDraw = std::array<double, kMonteCarloFactors>;

/// How a flight ended, worst first.
enum class FlightOutcome {
  kLostControl,  ///< tipped beyond SimulationOptions::lost_control_tilt
  kStuck,        ///< ended pressed to the ceiling
  kTouches,      ///< touched it while flying, and came off
  kHolds,        ///< held its distance without contact
};
/// "lost_control", "stuck", "touches", "holds".
std::string FlightOutcomeName(FlightOutcome outcome);

struct MonteCarloOptions {
  SimulationOptions base;  ///< the flight; each draw changes its factors
  int draws = 100;
  std::uint64_t seed = 1;  ///< of the draws (and, per draw, of the sensors)
  std::vector<MonteCarloController> controllers = {ControllerKind::kPid,
                                                   ControllerKind::kForceNmpc};
  /// The ranges [low, high] per factor (the defaults: mass +-30 %, thrust
  /// +-10 %, alpha 0.4-1.6, latency 0-30 ms, drop 0-10 %, outliers 0-2 %,
  /// motor time constant 10-50 ms, distance 1-16 cm, the proximity NMPC's
  /// alpha 1/1.5 to 1.5 times the plant's, uniform in its logarithm).
  std::array<std::array<double, 2>, kMonteCarloFactors> ranges = {{{-0.3, 0.3},
                                                                   {-0.1, 0.1},
                                                                   {0.4, 1.6},
                                                                   {0.0, 0.03},
                                                                   {0.0, 0.1},
                                                                   {0.0, 0.02},
                                                                   {0.01, 0.05},
                                                                   {0.01, 0.16},
                                                                   {1.0 / 1.5, 1.5}}};
  int threads = 0;  ///< 0: one per hardware thread
  /// Keep the log of every flight that does not hold (MonteCarloFlight::log),
  /// to look into a failure; the rest are dropped as they land.
  bool keep_failure_logs = false;
  bool IsValid(std::string* error) const;
};

/// The draws of the options (deterministic in the seed).
std::vector<MonteCarloDraw> DrawMonteCarlo(const MonteCarloOptions& options);

/// The base options with a draw applied (and the draw's sensor seed) for
/// a controller.
SimulationOptions ApplyDraw(const SimulationOptions& base, const MonteCarloDraw& draw,
                            std::uint64_t sensor_seed, const MonteCarloController& controller);

/// One flight of the study.
struct MonteCarloFlight {
  int draw = 0;
  MonteCarloDraw factors{};
  MonteCarloController controller;
  FlightOutcome outcome = FlightOutcome::kHolds;
  SimulationSummary summary;
  /// Non-finite values in the flight's log (state, commands, estimates
  /// once the estimator has started).
  int nan_count = 0;
  std::string error;  ///< what a flight threw (then it counts as a crash)
  /// The flight's log, with MonteCarloOptions::keep_failure_logs and an
  /// outcome other than kHolds; else empty.
  FlightLog log;
};

struct MonteCarloResult {
  std::vector<MonteCarloFlight> flights;  ///< draw-major, controllers in order
};

/// Flies every draw with every controller on options.threads workers.
/// Throws std::invalid_argument for invalid options; a flight that throws
/// is recorded with its error, not rethrown.
MonteCarloResult RunMonteCarlo(const MonteCarloOptions& options);

/// How a summary classifies.
FlightOutcome ClassifyFlight(const SimulationSummary& summary);

/// Hold rate per controller and factor bin: the range of each factor split
/// into `bins` equal bins.
struct MonteCarloBin {
  int factor = 0;
  int bin = 0;
  double low = 0.0, high = 0.0;
  MonteCarloController controller;
  int flights = 0;
  int holds = 0;
};
std::vector<MonteCarloBin> BinMonteCarlo(const MonteCarloOptions& options,
                                         const MonteCarloResult& result, int bins = 4);

}  // namespace proxima

#endif  // PROXIMA_CLOSED_LOOP_MONTE_CARLO_H_
