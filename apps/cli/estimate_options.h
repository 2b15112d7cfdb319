#ifndef PROXIMA_APPS_CLI_ESTIMATE_OPTIONS_H_
#define PROXIMA_APPS_CLI_ESTIMATE_OPTIONS_H_

#include <string>

#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include "proxima/offline/log_file_estimation.h"

namespace proxima::cli {

/// The estimator's options of `estimate` and `batch estimate`, as parsed.
struct EstimateOptionArguments {
  std::string config;
  std::string estimator = "mhe";
  std::string preset = "default";
  std::string mode = "filter";
  double rate = 0.0;
  int iterations = 0;
  std::string tune = "auto";
  std::string force_model = "auto";
  std::string accelerometer = "auto";
  std::string drag = "auto";
  std::string interval_input = "mean";
  PlausibilityLimits limits;
  CLI::Option* tune_option = nullptr;
  /// The config file's `estimator:` section, once ReadEstimateConfig ran.
  YAML::Node estimator_section;
};

/// Adds --estimator, --preset, --mode, --rate, --iterations, --tune,
/// --force-model, --accelerometer, --drag, --interval-input, --max-*.
void AddEstimateOptions(CLI::App* app, EstimateOptionArguments* args);
/// The --max-* plausibility limits (estimate and calibrate).
void AddPlausibilityLimits(CLI::App* app, PlausibilityLimits* limits);

/// Applies --config (flat options, and its `estimator:` section kept for
/// the job); weights given there switch the tuning off unless --tune asks.
void ReadEstimateConfig(CLI::App* app, EstimateOptionArguments* args);

/// The job's options, without the vehicle (the caller's): the config's
/// `estimator:` section applied to the preset by `configure`.
LogFileEstimationOptions JobOptions(const EstimateOptionArguments& args);

/// The library's option error in the command line's words ("--accelerometer").
CLI::ValidationError AsOptionError(const OptionError& error);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_ESTIMATE_OPTIONS_H_
