#include "estimate_command.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "estimator_config.h"
#include "log_input.h"
#include "number_checks.h"
#include "progress.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/offline/log_file_estimation.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

// "auto" (the tuning chooses) before a table's names.
std::vector<std::string> WithAuto(std::vector<std::string> names) {
  names.insert(names.begin(), "auto");
  return names;
}

struct EstimateArguments {
  LogInputArguments input;
  std::string output;
  std::string estimator = "mhe";
  std::string preset = "default";
  std::string mode = "filter";
  std::string config;
  double rate = 100.0;
  int iterations = 0;
  std::string tune = "auto";
  std::string force_model = "auto";
  std::string accelerometer = "auto";
  PlausibilityLimits limits;
  bool tune_only = false;
  bool quiet = false;
};

// The library's option error in the command line's words ("--accelerometer").
CLI::ValidationError AsOptionError(const OptionError& e) {
  std::string option = e.option();
  std::replace(option.begin(), option.end(), '_', '-');
  return CLI::ValidationError("--" + option, e.rule());
}

void RunEstimate(const EstimateArguments& args, const YAML::Node& config_section) {
  PreparedLog loaded = LoadLog(args.input, /*need_thrust=*/true);
  for (const std::string& note : loaded.notes) std::fprintf(stderr, "  %s\n", note.c_str());
  if (!loaded.mass) {
    throw CLI::ValidationError(
        "--mass",
        "the vehicle mass is unknown: give --mass KG, --vehicle FILE.yaml, or a "
        "'# mass_kg: KG' line in the log");
  }
  LogFileEstimationOptions o;
  o.preset = args.preset;
  // The config's `estimator:` section applies on top of the preset.
  if (config_section) {
    o.configure = [&](EstimatorOptions* preset) {
      ApplyEstimatorConfig(config_section, args.config, preset);
    };
  }
  o.estimator = ParseEstimatorKind(args.estimator);
  o.mode = ParseEstimationMode(args.mode);
  o.rate = args.rate;
  o.iterations = args.iterations;
  o.tune = args.tune == "auto";
  if (args.force_model != "auto") o.force_model = ParseForceModel(args.force_model);
  o.accelerometer = ParseAccelerometerUse(args.accelerometer);
  o.limits = args.limits;
  o.tune_only = args.tune_only;
  if (!args.quiet && StderrIsTerminal()) {
    o.progress = [](double fraction) { ShowProgress(fraction); };
  }
  LogFileEstimate e;
  try {
    e = EstimatePreparedLog(std::move(loaded), args.input.path, o);
  } catch (const OptionError& error) {
    throw AsOptionError(error);
  }
  if (args.tune_only) {
    // The plan and the tuning are reported before the file is written.
    std::fputs(e.FullReport().c_str(), stdout);
    if (!e.tuning->tuning.usable()) throw std::runtime_error("the tuning failed: nothing written");
    WriteEstimatorConfig(
        args.output, e.tuning->options, {{"tune", "none"}},
        {"proxima estimate --tune-only: the noise model fitted to " + args.input.path + " (" +
             NoiseTuningStatusName(e.tuning->tuning.status) + ")",
         "reuse with: proxima estimate LOG --config " + args.output});
    std::printf("  output           %s (the estimator: section; --config reads it)\n",
                args.output.c_str());
    return;
  }
  std::fputs(e.FullReport().c_str(), stdout);
  WriteCsvLog(e.estimation->estimate, args.output);
  std::printf("  output           %s (%zu rows)\n", args.output.c_str(),
              e.estimation->estimate.num_rows());
}

}  // namespace

Command AddEstimateCommand(CLI::App* app) {
  CLI::App* sub = app->add_subcommand(
      "estimate", "Estimate the external force over a flight log (v1 CSV or PX4 ULog)");
  auto args = std::make_shared<EstimateArguments>();
  AddConfigOption(sub, &args->config);
  sub->add_option("log", args->input.path, "Flight log (v1 CSV or PX4 ULog)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output,
                  "Estimate to write (CSV), or with --tune-only the tuned config (YAML)")
      ->required();
  sub->add_option("--estimator", args->estimator, "mhe or ekf")
      ->check(CLI::IsMember(EstimatorKindNames()))
      ->capture_default_str();
  sub->add_option("--preset", args->preset,
                  "Estimator tuning: default, fast (3x force process noise, as the "
                  "Force-NMPC uses), paper (Table I as weights) or paper-inverse "
                  "(V read as a covariance)")
      ->check(CLI::IsMember(EstimatorPresetNames()))
      ->capture_default_str();
  sub->add_option("--mode", args->mode,
                  "filter (causal, as on the vehicle) or smooth (offline, "
                  "uses the whole log)")
      ->check(CLI::IsMember(EstimationModeNames()))
      ->capture_default_str();
  AddVehicleOptions(sub, &args->input);
  sub->add_option("--rate", args->rate,
                  "Estimator rate: decimate the log to this rate, 0 = every sample [Hz]")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--iterations", args->iterations,
                  "Solver iterations per step (overrides the preset)")
      ->check(kPositive);
  CLI::Option* tune =
      sub->add_option("--tune", args->tune,
                      "auto: fit the noise model to the log (maximum likelihood), starting "
                      "from the preset; none: the preset as it is (default auto, none when "
                      "the config sets weights)")
          ->check(CLI::IsMember({"auto", "none"}))
          ->capture_default_str();
  sub->add_option("--force-model", args->force_model,
                  "The force's dynamics: random-walk, force-rate (integrated random walk), "
                  "gauss-markov (first order), or auto: chosen by the tuning (BIC), else "
                  "the preset's")
      ->check(CLI::IsMember(WithAuto(ForceModelNames())))
      ->capture_default_str();
  sub->add_option("--accelerometer", args->accelerometer,
                  "Use the log's ax, ay, az (body specific force) with a bias state: auto "
                  "(when the log has them and the force model is random-walk), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  sub->add_option("--max-position", args->limits.position,
                  "Plausible |x|, |y|, |z|: beyond it a sample's position is skipped [m]")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--max-velocity", args->limits.velocity,
                  "Plausible velocity component: beyond it a sample's velocity is skipped [m/s]")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--max-thrust", args->limits.thrust_in_weights,
                  "Plausible thrust in vehicle weights: beyond it (or < 0) the thrust is left "
                  "to the model [-]")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--max-angle", args->limits.angle,
                  "Plausible |roll|, |pitch|, |yaw|: beyond it the sample is dropped [rad]")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--max-specific-force", args->limits.specific_force,
                  "Plausible accelerometer component: beyond it the sample's specific force is "
                  "skipped [m/s^2]")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_flag("--tune-only", args->tune_only,
                "Only tune, and write the tuned estimator config to -o (YAML)");
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar");
  return {
      sub, [sub, args, tune] {
        // The config's `estimator:` section applies on top of the preset.
        YAML::Node section;
        ApplyYamlConfig(
            sub, args->config,
            {{"estimator", [&](const YAML::Node& node, const std::string&) { section = node; }}});
        // Weights given by hand are kept unless tuning is asked for.
        if (section && tune->count() == 0 &&
            (section["measurement_weight"] || section["process_weight"])) {
          args->tune = "none";
        }
        if (args->tune_only && args->tune != "auto") {
          throw CLI::ValidationError("--tune-only", "needs --tune auto");
        }
        RunEstimate(*args, section);
      }};
}

}  // namespace proxima::cli
