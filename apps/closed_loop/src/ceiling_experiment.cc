#include "proxima/closed_loop/ceiling_experiment.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>

#include "proxima/models/parallel_for.h"
#include "proxima/models/string_printf.h"

namespace proxima {
namespace {

constexpr char kReferenceVariant[] = "reference";

std::string FormatValue(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

ExperimentVariant AlphaVariant(double alpha) {
  return {"alpha-" + FormatValue(alpha),
          "momentum ceiling model with alpha " + FormatValue(alpha),
          [alpha](SimulationOptions* o) {
            o->plant.proximity.ceiling_model = CeilingModel::kMomentumTheory;
            o->plant.proximity.alpha = alpha;
          },
          {}};
}

// The options of one flight.
SimulationOptions RunOptions(const CeilingExperimentOptions& options, const ExperimentRunKey& key) {
  SimulationOptions o = options.base;
  if (key.is_reference()) {
    o.plant.proximity.ceiling_model = CeilingModel::kNone;
  } else {
    for (const ExperimentVariant& variant : options.variants) {
      if (variant.name == key.variant && variant.apply) variant.apply(&o);
    }
  }
  o.controller = key.controller;
  KeepDelayCompensationWhereEstimated(&o);
  o.approach.target_distance = key.distance;
  o.mocap.seed = static_cast<std::uint64_t>(key.seed);
  return o;
}

}  // namespace

ExperimentVariant BaselineVariant() { return {"baseline", "the paper's setting", {}, {}}; }

ExperimentVariant ProximityVariant() {
  return {"proximity",
          "Force-NMPC predicting the ceiling's pull at each node's height",
          [](SimulationOptions* o) { o->nmpc_force = NmpcForcePrediction::kProximity; },
          {ControllerKind::kForceNmpc}};
}

bool ExperimentVariant::Flies(ControllerKind controller) const {
  return controllers.empty() ||
         std::find(controllers.begin(), controllers.end(), controller) != controllers.end();
}

namespace {

const std::vector<ControllerKind> kNmpcs = {ControllerKind::kNmpc, ControllerKind::kForceNmpc};

// Below a centimetre the tables and names count millimetres.
bool InMillimetres(double distance) { return distance < 0.0095; }

}  // namespace

std::string DistanceName(double distance) {
  return InMillimetres(distance) ? StringPrintf("%.0f mm", 1e3 * distance)
                                 : StringPrintf("%.0f cm", 1e2 * distance);
}

std::string DistanceStem(double distance) {
  return InMillimetres(distance) ? StringPrintf("%02.0fmm", 1e3 * distance)
                                 : StringPrintf("%02.0fcm", 1e2 * distance);
}

std::vector<ExperimentVariant> SensitivityVariants(const std::vector<std::string>& studies,
                                                   const SimulationOptions& base) {
  std::vector<ExperimentVariant> variants;
  for (const std::string& study : studies) {
    const bool all = study == "all";
    if (!all && study != "alpha" && study != "stress" && study != "r-order" &&
        study != "nominal-input") {
      throw std::invalid_argument("unknown sensitivity study '" + study +
                                  "' (expected alpha, stress, r-order, nominal-input or all)");
    }
    if (all || study == "alpha") {
      variants.push_back(AlphaVariant(0.43));
      variants.push_back(AlphaVariant(1.6));
    }
    if (all || study == "stress") {
      variants.push_back({"stress",
                          "inverted Cheeseman-Bennett (stress) model",
                          [](SimulationOptions* o) {
                            o->plant.proximity.ceiling_model =
                                CeilingModel::kInvertedCheesemanBennett;
                          },
                          {}});
    }
    if (all || study == "r-order") {
      const InputWeightOrder other = base.nmpc.input_weight_order == InputWeightOrder::kPaper
                                         ? InputWeightOrder::kSymmetric
                                         : InputWeightOrder::kPaper;
      const bool symmetric = other == InputWeightOrder::kSymmetric;
      variants.push_back({symmetric ? "r-symmetric" : "r-paper",
                          symmetric ? "R read as [roll, pitch, thrust, yaw]"
                                    : "R read as [thrust, roll, pitch, yaw]",
                          [other](SimulationOptions* o) { o->nmpc.input_weight_order = other; },
                          kNmpcs});
    }
    if (all || study == "nominal-input") {
      const NominalInput other = base.nmpc.nominal_input == NominalInput::kHover
                                     ? NominalInput::kEquilibrium
                                     : NominalInput::kHover;
      const bool hover = other == NominalInput::kHover;
      variants.push_back({hover ? "hover-input" : "equilibrium-input",
                          hover ? "NMPC input cost centred on the plain hover"
                                : "NMPC input cost centred on the force equilibrium",
                          [other](SimulationOptions* o) { o->nmpc.nominal_input = other; },
                          kNmpcs});
    }
  }
  // "all" next to a named study would repeat variants.
  std::vector<ExperimentVariant> unique;
  for (ExperimentVariant& v : variants) {
    const bool seen = std::any_of(unique.begin(), unique.end(),
                                  [&v](const ExperimentVariant& u) { return u.name == v.name; });
    if (!seen) unique.push_back(std::move(v));
  }
  return unique;
}

bool CeilingExperimentOptions::IsValid(std::string* error) const {
  if (distances.empty() || controllers.empty() || variants.empty()) {
    *error = "the experiment needs at least one distance, controller and variant";
    return false;
  }
  if (seeds < 1) {
    *error = "the experiment needs seeds >= 1, got " + std::to_string(seeds);
    return false;
  }
  if (first_seed < 0 || threads < 0) {
    *error = "first_seed and threads must be >= 0";
    return false;
  }
  for (const ExperimentVariant& variant : variants) {
    if (variant.name.empty() || variant.name == kReferenceVariant) {
      *error = "a variant needs a name other than '" + std::string(kReferenceVariant) + "'";
      return false;
    }
  }
  for (const ExperimentRunKey& key : PlanCeilingExperiment(*this)) {
    if (!RunOptions(*this, key).IsValid(error)) {
      *error = "run " + key.Stem() + ": " + *error;
      return false;
    }
  }
  return true;
}

std::string ExperimentRunKey::Stem() const {
  return variant + "_" + ControllerKindName(controller) + "_" + DistanceStem(distance) + "_seed" +
         std::to_string(seed);
}

std::vector<ExperimentRunKey> PlanCeilingExperiment(const CeilingExperimentOptions& options) {
  std::vector<ExperimentRunKey> keys;
  for (const ExperimentVariant& variant : options.variants) {
    for (double distance : options.distances) {
      for (ControllerKind controller : options.controllers) {
        if (!variant.Flies(controller)) continue;
        for (int i = 0; i < options.seeds; ++i) {
          keys.push_back({variant.name, controller, distance, options.first_seed + i});
        }
      }
    }
  }
  for (double distance : options.distances) {
    for (int i = 0; i < options.seeds; ++i) {
      keys.push_back({kReferenceVariant, ControllerKind::kPid, distance, options.first_seed + i});
    }
  }
  return keys;
}

CeilingExperimentResult RunCeilingExperiment(const CeilingExperimentOptions& options,
                                             const ExperimentRunCallback& on_run) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<ExperimentRunKey> keys = PlanCeilingExperiment(options);
  const int total = static_cast<int>(keys.size());
  CeilingExperimentResult result;
  result.runs.resize(keys.size());

  std::atomic<bool> failed{false};
  std::mutex mutex;
  int done = 0;
  std::exception_ptr failure;
  ParallelFor(keys.size(), options.threads, [&](std::size_t i) {
    if (failed) return;  // the sweep stops at its first failure
    try {
      const SimulationResult flight = Simulate(RunOptions(options, keys[i]));
      ExperimentRun& run = result.runs[i];
      run.key = keys[i];
      run.summary = flight.summary;
      const std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (on_run) on_run(run, flight, done, total);
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!failed.exchange(true)) {
        failure =
            std::make_exception_ptr(std::runtime_error("run " + keys[i].Stem() + ": " + e.what()));
      }
    }
  });
  if (failure) std::rethrow_exception(failure);

  // Power against the reference of the same distance and seed.
  for (ExperimentRun& run : result.runs) {
    if (run.key.is_reference()) continue;
    for (const ExperimentRun& reference : result.runs) {
      if (reference.key.is_reference() && reference.key.seed == run.key.seed &&
          reference.key.distance == run.key.distance) {
        run.reference_power = reference.summary.mean_hold_power;
        run.reference_current = reference.summary.mean_hold_current;
      }
    }
    run.power_change = run.summary.mean_hold_power / run.reference_power - 1.0;
    run.current_change = run.summary.mean_hold_current / run.reference_current - 1.0;
  }
  result.aggregates = AggregateExperimentRuns(result.runs);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace proxima
