#ifndef PROXIMA_CLOSED_LOOP_CEILING_EXPERIMENT_H_
#define PROXIMA_CLOSED_LOOP_CEILING_EXPERIMENT_H_

#include <functional>
#include <string>
#include <vector>

#include "proxima/closed_loop/simulation.h"

namespace proxima {

/// One setting of the sweep: a name and what it changes in the base options.
struct ExperimentVariant {
  std::string name;         ///< e.g. "baseline", "alpha-0.43", "stress"
  std::string description;  ///< one line for tables
  /// Changes the base options; empty for the baseline.
  std::function<void(SimulationOptions*)> apply;
  /// The controllers it changes (the NMPCs for the R order or the nominal
  /// input); empty for all. The baseline's runs of the others stand for it
  /// and are not repeated.
  std::vector<ControllerKind> controllers;

  bool Flies(ControllerKind controller) const;
};

/// The paper's setting, unchanged.
ExperimentVariant BaselineVariant();
/// The Force-NMPC predicting the ceiling's pull at each node's height
/// (NmpcForcePrediction::kProximity).
ExperimentVariant ProximityVariant();

/// The sensitivity studies by name: "alpha" (the momentum model's alpha at
/// 0.43 and 1.6), "stress" (the inverted Cheeseman-Bennett model),
/// "r-order" (the other reading of Table II's R order), "nominal-input"
/// (the other NMPC input-cost centre), or "all". Relative to `base`, so
/// r-order and nominal-input give the reading base does not use. Throws
/// std::invalid_argument naming an unknown study.
std::vector<ExperimentVariant> SensitivityVariants(const std::vector<std::string>& studies,
                                                   const SimulationOptions& base);

/// The paper's Section VI sweep (docs/design.md, "The experiment"):
/// every variant x distance x controller x seed is one flight of
/// base.approach to that distance. Each (distance, seed) also flies a
/// reference: the PID on the same flight with the ceiling effect switched
/// off, i.e. the same vehicle hovering far from any ceiling, against which
/// power and current are compared.
struct CeilingExperimentOptions {
  SimulationOptions base;  ///< controller, distance and seed are overridden
  /// Vehicle top to ceiling [m]; the paper's d/R = 1.83, 1.42, 1.00, 0.58,
  /// then closer than the paper: 5 and 3 mm.
  std::vector<double> distances = {0.16, 0.11, 0.06, 0.01, 0.005, 0.003};
  std::vector<ControllerKind> controllers = {ControllerKind::kPid, ControllerKind::kNmpc,
                                             ControllerKind::kForceNmpc};
  int seeds = 5;  ///< runs per setting, seeds first_seed, first_seed+1, ...
  int first_seed = 1;
  std::vector<ExperimentVariant> variants = {BaselineVariant(), ProximityVariant()};
  int threads = 0;  ///< worker threads; 0 = one per hardware thread

  bool IsValid(std::string* error) const;
};

/// The paper's closest distance, of which its claims are [m].
inline constexpr double kPaperClosestDistance = 0.01;

/// A distance as the tables and file names give it: "16 cm" / "16cm" from
/// 1 cm up (two digits in file names: "01cm"), "5 mm" / "05mm" below.
std::string DistanceName(double distance);
std::string DistanceStem(double distance);

/// Which flight a run is.
struct ExperimentRunKey {
  std::string variant;  ///< ExperimentVariant::name, or "reference"
  ControllerKind controller = ControllerKind::kPid;
  double distance = 0.0;  ///< [m]
  int seed = 0;
  bool is_reference() const { return variant == "reference"; }
  /// A file-name stem, e.g. "baseline_force-nmpc_01cm_seed3".
  std::string Stem() const;
};

/// One flight's outcome, with the change of power and current against the
/// reference flight of the same distance and seed (0 for a reference).
struct ExperimentRun {
  ExperimentRunKey key;
  SimulationSummary summary;
  double reference_power = 0.0;    ///< mean while holding [W]
  double reference_current = 0.0;  ///< [A]
  double power_change = 0.0;       ///< hold power / reference power - 1 [-]
  double current_change = 0.0;     ///< [-]
};

/// Statistics over the seeds of one (variant, controller, distance).
struct ExperimentAggregate {
  std::string variant;
  ControllerKind controller = ControllerKind::kPid;
  double distance = 0.0;  ///< [m]
  int runs = 0;
  /// Over every hold sample of every run (pooled mean and standard
  /// deviation; runs have equal hold windows) [m].
  double mean_position_error = 0.0, std_position_error = 0.0;
  double mean_distance_error = 0.0, std_distance_error = 0.0;
  double mean_contact_time = 0.0;               ///< [s]
  int stuck_runs = 0;                           ///< runs that ended stuck to the ceiling
  int lost_control_runs = 0;                    ///< runs that tipped over (SimulationSummary)
  double mean_power = 0.0, mean_current = 0.0;  ///< while holding [W, A]
  double mean_power_change = 0.0;               ///< against the references [-]
  double mean_current_change = 0.0;             ///< [-]
  /// Solve times: median of the runs' medians, largest p99 and max [s].
  Percentiles nmpc_time, mhe_time;
  int controller_fallbacks = 0;
};

struct CeilingExperimentResult {
  std::vector<ExperimentRun> runs;              ///< in sweep order, references last
  std::vector<ExperimentAggregate> aggregates;  ///< references excluded
  double seconds = 0.0;                         ///< wall time of the sweep
};

/// Called after each flight, from one thread at a time (the runner holds a
/// lock): the run, its full result (log included), and progress.
using ExperimentRunCallback = std::function<void(
    const ExperimentRun& run, const SimulationResult& result, int done, int total)>;

/// The flights the options ask for, in sweep order (references last).
std::vector<ExperimentRunKey> PlanCeilingExperiment(const CeilingExperimentOptions& options);

/// Flies the sweep on options.threads workers. Throws std::invalid_argument
/// for invalid options; an exception in a flight stops the sweep and is
/// rethrown, naming the run.
CeilingExperimentResult RunCeilingExperiment(const CeilingExperimentOptions& options,
                                             const ExperimentRunCallback& on_run = {});

/// The statistics per (variant, controller, distance) of runs whose
/// power_change is already set; references are skipped.
std::vector<ExperimentAggregate> AggregateExperimentRuns(const std::vector<ExperimentRun>& runs);

}  // namespace proxima

#endif  // PROXIMA_CLOSED_LOOP_CEILING_EXPERIMENT_H_
