#include "estimate_options.h"

#include <algorithm>
#include <vector>

#include "number_checks.h"
#include "proxima/offline/estimator_config.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

// "auto" (the tuning chooses) before a table's names.
std::vector<std::string> WithAuto(std::vector<std::string> names) {
  names.insert(names.begin(), "auto");
  return names;
}

}  // namespace

void AddEstimateOptions(CLI::App* sub, EstimateOptionArguments* args) {
  AddChecked(sub, "--estimator", &args->estimator, "mhe or ekf",
             CLI::IsMember(EstimatorKindNames()));
  AddChecked(sub, "--preset", &args->preset,
             "Estimator tuning: default, fast (3x force process noise, as the Force-NMPC uses), "
             "paper (Table I as weights) or paper-inverse (V read as a covariance)",
             CLI::IsMember(EstimatorPresetNames()));
  AddChecked(sub, "--mode", &args->mode,
             "filter (causal, as on the vehicle) or smooth (offline, uses the whole log)",
             CLI::IsMember(EstimationModeNames()));
  AddChecked(sub, "--rate", &args->rate,
             "Estimator rate: 0 = every sample (best offline), else decimate to it [Hz]",
             kNonNegative);
  AddChecked(sub, "--iterations", &args->iterations, "Solver iterations per step (0: the preset's)",
             kNonNegative);
  args->tune_option = AddChecked(sub, "--tune", &args->tune,
                                 "auto: fit the noise model to the log from the preset; none: the "
                                 "preset as it is (none when the config sets weights)",
                                 CLI::IsMember({"auto", "none"}));
  AddChecked(sub, "--force-model", &args->force_model,
             "The force's dynamics: random-walk, force-rate (integrated random walk), gauss-markov "
             "(first order), or auto: chosen by the tuning (BIC), else the preset's",
             CLI::IsMember(WithAuto(ForceModelNames())));
  AddChecked(sub, "--accelerometer", &args->accelerometer,
             "Use ax, ay, az with a bias state: auto (present, random-walk force), on, off",
             CLI::IsMember({"auto", "on", "off"}));
  AddChecked(sub, "--interval-input", &args->interval_input,
             "Inputs over an interval: mean (of its two samples, offline) or held (the first's, "
             "as on the vehicle: tune for a real-time estimator with it)",
             CLI::IsMember({"mean", "held"}));
  AddValue(sub, "--drag", &args->drag,
           "Rotor drag in the model: auto (the vehicle file's, else fitted by the tuning), none, "
           "K or KH,KV (body x-y, z) [N s/m]; fx, fy, fz include it");
  AddPlausibilityLimits(sub, &args->limits);
}

void AddPlausibilityLimits(CLI::App* sub, PlausibilityLimits* limits) {
  AddChecked(sub, "--max-position", &limits->position,
             "Plausible |x|, |y|, |z|: beyond it a sample's position is skipped [m]", kPositive);
  AddChecked(sub, "--max-velocity", &limits->velocity,
             "Plausible velocity component: beyond it a sample's velocity is skipped [m/s]",
             kPositive);
  AddChecked(sub, "--max-thrust", &limits->thrust_in_weights,
             "Plausible thrust in vehicle weights: beyond it (or < 0) left to the model [-]",
             kPositive);
  AddChecked(sub, "--max-angle", &limits->angle,
             "Plausible |roll|, |pitch|, |yaw|: beyond it the sample is dropped [rad]", kPositive);
  AddChecked(sub, "--max-specific-force", &limits->specific_force,
             "Plausible accelerometer component: beyond it the sample's specific force is "
             "skipped [m/s^2]",
             kPositive);
}

void ReadEstimateConfig(CLI::App* sub, EstimateOptionArguments* args) {
  YAML::Node& section = args->estimator_section;
  ApplyYamlConfig(
      sub, args->config,
      {{"estimator", [&](const YAML::Node& node, const std::string&) { section = node; }}});
  // Weights given by hand are kept unless tuning is asked for.
  if (section && args->tune_option->count() == 0 &&
      (section["measurement_weight"] || section["process_weight"])) {
    args->tune = "none";
  }
}

LogFileEstimationOptions JobOptions(const EstimateOptionArguments& args) {
  LogFileEstimationOptions o;
  o.preset = args.preset;
  if (args.estimator_section) {
    o.configure = [section = args.estimator_section, path = args.config](EstimatorOptions* p) {
      ApplyEstimatorConfig(section, path, p);
    };
  }
  o.estimator = ParseEstimatorKind(args.estimator);
  o.mode = ParseEstimationMode(args.mode);
  o.rate = args.rate;
  o.interval_input = ParseIntervalInput(args.interval_input);
  o.iterations = args.iterations;
  o.tune = args.tune == "auto";
  if (args.force_model != "auto") o.force_model = ParseForceModel(args.force_model);
  o.accelerometer = ParseAccelerometerUse(args.accelerometer);
  o.drag = ParseDragChoice(args.drag);  // std::invalid_argument: a usage error
  o.limits = args.limits;
  return o;
}

CLI::ValidationError AsOptionError(const OptionError& e) {
  std::string option = e.option();
  std::replace(option.begin(), option.end(), '_', '-');
  return CLI::ValidationError("--" + option, e.rule());
}

}  // namespace proxima::cli
