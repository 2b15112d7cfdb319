#include "commands.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "estimate_options.h"
#include "log_input.h"
#include "number_checks.h"
#include "proxima/calibration/calibration.h"
#include "proxima/offline/log_file_calibration.h"
#include "proxima/offline/vehicle_file.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct CalibrateArguments {
  std::vector<std::string> logs;
  std::string vehicle_file;
  double mass = 0.0;
  std::string output;
  std::string config;
  std::vector<std::string> fit = {"max_thrust", "thrust_curve"};
  std::vector<std::string> fixes, priors, bounds;
  std::vector<double> payloads;
  std::string objective = "output-error";
  std::string algorithm = "slsqp";
  bool global = false;
  bool hover_shortcut = false;
  bool force_write = false;
  CalibrationOptions options;
};

// "name=a" or "name=a,b" -> name and the numbers.
std::pair<CalibrationParameter, std::vector<double>> ParseAssignment(const std::string& option,
                                                                     const std::string& text,
                                                                     std::size_t count) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    throw CLI::ValidationError(option, "'" + text + "' is not NAME=VALUE");
  }
  CalibrationParameter parameter;
  try {
    parameter = ParseCalibrationParameter(text.substr(0, eq));
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(option, e.what());
  }
  std::vector<double> values;
  std::stringstream in(text.substr(eq + 1));
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw CLI::ValidationError(option, "'" + item + "' in '" + text + "' is not a number");
    }
  }
  if (values.size() != count) {
    throw CLI::ValidationError(option, "'" + text + "' needs " + std::to_string(count) +
                                           (count == 1 ? " value" : " values (a,b)"));
  }
  return {parameter, values};
}

void RunCalibrate(const CalibrateArguments& args) {
  if (!args.payloads.empty() && args.payloads.size() != args.logs.size()) {
    throw CLI::ValidationError(
        "--payload", "give one payload per log (" + std::to_string(args.logs.size()) + ")");
  }
  std::vector<PreparedLog> loaded;
  for (const std::string& path : args.logs) {
    loaded.push_back(LoadLog({path, args.vehicle_file, args.mass}, /*need_thrust=*/false));
    for (const std::string& note : loaded.back().notes)
      std::fprintf(stderr, "  %s\n", note.c_str());
  }
  LogFileCalibrationOptions o;
  o.settings = args.options;
  o.fit.clear();
  for (const std::string& name : args.fit) {
    try {
      o.fit.push_back(ParseCalibrationParameter(name));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--fit", e.what());
    }
  }
  if (!loaded.front().mass &&
      std::find(o.fit.begin(), o.fit.end(), CalibrationParameter::kMass) == o.fit.end()) {
    throw CLI::ValidationError(
        "--mass",
        "the vehicle mass is unknown: give --mass KG, --vehicle FILE.yaml or a "
        "'# mass_kg:' line, or fit it (--fit mass) with a prior or a second log "
        "with a known --payload");
  }
  for (const std::string& text : args.fixes) {
    const auto [p, v] = ParseAssignment("--fix", text, 1);
    o.fixed[p] = v[0];
  }
  for (const std::string& text : args.priors) {
    const auto [p, v] = ParseAssignment("--prior", text, 2);
    o.priors[p] = {v[0], v[1]};
  }
  for (const std::string& text : args.bounds) {
    const auto [p, v] = ParseAssignment("--bounds", text, 2);
    o.bounds[p] = {v[0], v[1]};
  }
  o.payloads = args.payloads;
  o.settings.objective = ParseCalibrationObjective(args.objective);
  o.settings.algorithm = ParseCalibrationAlgorithm(args.algorithm);
  o.settings.global_start = args.global;
  o.hover_shortcut = args.hover_shortcut;
  LogFileCalibration c;
  try {
    c = CalibratePreparedLogs(loaded, args.logs, o);
  } catch (const OptionError& e) {
    throw AsOptionError(e);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("calibrate", e.what());
  }
  std::fputs(c.FullReport().c_str(), stdout);
  const CalibrationResult& result = c.result;
  if (result.status == CalibrationStatus::kNotIdentifiable) {
    throw std::runtime_error("no vehicle file written: " + result.message);
  }
  if (result.status == CalibrationStatus::kPoorFit) {
    if (!args.force_write) {
      throw std::runtime_error("no vehicle file written: " + result.message +
                               " (--force-write writes it anyway)");
    }
  } else if (!result.IsUsable()) {
    throw std::runtime_error("calibration failed: " + result.message);
  }
  WriteVehicleFile(args.output, c.Vehicle(), c.VehicleFileComments());
  std::printf("  vehicle file   %s (proxima estimate --vehicle, proxima simulate --vehicle)\n",
              args.output.c_str());
}

}  // namespace

Command AddCalibrateCommand(CLI::App* app) {
  CLI::App* sub =
      app->add_subcommand("calibrate", "Fit mass and thrust parameters to logged flights (NLopt)");
  auto args = std::make_shared<CalibrateArguments>();
  CalibrationOptions& o = args->options;
  AddConfigOption(sub, &args->config);
  sub->add_option("logs", args->logs, "Flight logs (v1 CSV or PX4 ULog) with throttle")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Vehicle YAML to write")->required();
  sub->add_option("--vehicle", args->vehicle_file,
                  "Starting vehicle YAML (mass, geometry, a first thrust model)")
      ->check(CLI::ExistingFile);
  sub->add_option("--mass", args->mass, "Known vehicle mass [kg]")->check(kPositive);
  sub->add_option("--fit", args->fit,
                  "Parameters to fit: mass, max_thrust, thrust_curve, linear_drag, ceiling_alpha")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--fix", args->fixes, "Hold a parameter: NAME=VALUE (repeatable)");
  sub->add_option("--prior", args->priors, "Gaussian prior: NAME=MEAN,STD (repeatable)");
  sub->add_option("--bounds", args->bounds, "Bounds of a fitted parameter: NAME=LOW,HIGH");
  sub->add_option("--payload", args->payloads,
                  "Payload each log carried on top of the mass, one per log [kg]")
      ->delimiter(',');
  AddChecked(sub, "--objective", &args->objective,
             "output-error (integrated segments), equation-error (one-step) or "
             "prediction-error (wind and other slow external forces fitted as a nuisance)",
             CLI::IsMember(CalibrationObjectiveNames()));
  AddChecked(sub, "--algorithm", &args->algorithm,
             "NLopt local algorithm: slsqp or lbfgs (exact gradients), bobyqa (none)",
             CLI::IsMember(CalibrationAlgorithmNames()));
  sub->add_flag("--global", args->global, "A global search (DIRECT-L) before the local fit");
  sub->add_flag("--force-write", args->force_write,
                "Write the vehicle file even when the fit is poor (reduced chi-square "
                "far above 1)");
  sub->add_flag("--hover-shortcut", args->hover_shortcut,
                "Only T_max from the hover throttle (the curve held), no fit");
  AddChecked(sub, "--segment", &o.segment_duration, "Output-error segment length [s]", kPositive);
  AddChecked(sub, "--reference-voltage", &o.reference_voltage,
             "Voltage compensation (V / V_ref)^2 with this V_ref; 0 = off [V]", kNonNegative);
  AddChecked(sub, "--motor-time-constant", &o.motor_time_constant,
             "First-order motor response to the logged command [s]", kNonNegative);
  AddChecked(sub, "--latency", &o.measurement_latency,
             "State measured this long before its row's time, without t_capture [s]", kNonNegative);
  AddChecked(sub, "--position-sigma", &o.position_sigma, "Position noise [m]", kPositive);
  AddChecked(sub, "--velocity-sigma", &o.velocity_sigma, "Velocity noise [m/s]", kPositive);
  AddChecked(sub, "--max-evaluations", &o.max_evaluations, "NLopt evaluation limit", kPositive);
  AddChecked(sub, "--max-time", &o.max_time, "NLopt time limit [s]", kPositive);
  return {sub, [sub, args] {
            ApplyYamlConfig(sub, args->config);
            RunCalibrate(*args);
          }};
}

}  // namespace proxima::cli
