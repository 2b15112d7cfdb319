#include "calibrate_options.h"

#include <sstream>
#include <utility>

#include "estimate_options.h"
#include "number_checks.h"

namespace proxima::cli {
namespace {

// A parameter's name, or the option's error.
CalibrationParameter ParameterNamed(const std::string& option, const std::string& name) {
  try {
    return ParseCalibrationParameter(name);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(option, e.what());
  }
}

// "name=a" or "name=a,b" -> name and the numbers.
std::pair<CalibrationParameter, std::vector<double>> ParseAssignment(const std::string& option,
                                                                     const std::string& text,
                                                                     std::size_t count) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    throw CLI::ValidationError(option, "'" + text + "' is not NAME=VALUE");
  }
  const CalibrationParameter parameter = ParameterNamed(option, text.substr(0, eq));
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

}  // namespace

void AddCalibrateOptions(CLI::App* sub, CalibrateOptionArguments* args) {
  CalibrationOptions& o = args->options;
  AddValue(sub, "--fit", &args->fit,
           "Parameters to fit: mass, max_thrust, thrust_curve, drag_horizontal, drag_vertical, "
           "ceiling_alpha")
      ->delimiter(',');
  sub->add_option("--fix", args->fixes, "Hold a parameter: NAME=VALUE (repeatable)");
  sub->add_option("--prior", args->priors, "Gaussian prior: NAME=MEAN,STD (repeatable)");
  sub->add_option("--bounds", args->bounds, "Bounds of a fitted parameter: NAME=LOW,HIGH");
  AddChecked(sub, "--objective", &args->objective,
             "output-error (integrated segments), equation-error (one-step) or "
             "prediction-error (wind and other slow external forces fitted as a nuisance)",
             CLI::IsMember(CalibrationObjectiveNames()));
  AddChecked(sub, "--algorithm", &args->algorithm,
             "NLopt local algorithm: slsqp or lbfgs (exact gradients), bobyqa (none)",
             CLI::IsMember(CalibrationAlgorithmNames()));
  sub->add_flag("--global", o.global_start, "A global search (DIRECT-L) before the local fit");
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
  AddPlausibilityLimits(sub, &args->limits);
}

LogFileCalibrationOptions CalibrationJobOptions(const CalibrateOptionArguments& args) {
  LogFileCalibrationOptions o;
  o.settings = args.options;
  o.fit.clear();
  for (const std::string& name : args.fit) o.fit.push_back(ParameterNamed("--fit", name));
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
  o.settings.objective = ParseCalibrationObjective(args.objective);
  o.settings.algorithm = ParseCalibrationAlgorithm(args.algorithm);
  o.hover_shortcut = args.hover_shortcut;
  o.limits = args.limits;
  return o;
}

}  // namespace proxima::cli
