#include "calibrate_command.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "log_input.h"
#include "number_checks.h"
#include "proxima/calibration/calibration.h"
#include "proxima/calibration/vehicle_calibration.h"
#include "proxima/datasets/flight_log_schema.h"
#include "proxima/datasets/input_error.h"
#include "text_format.h"
#include "vehicle_file.h"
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

void PrintResult(const CalibrationResult& r, const CalibrationOptions& o) {
  std::printf("  %-14s %12s %12s  %s\n", "parameter", "value", "std", "how");
  for (int i = 0; i < kNumCalibrationParameters; ++i) {
    const auto p = static_cast<CalibrationParameter>(i);
    const ParameterSpec& s = o[p];
    if (s.fit) {
      std::printf(
          "  %-14s %12.5g %12.3g  fitted in [%g, %g]%s\n", CalibrationParameterName(p).c_str(),
          r.value(p), r.sigma(p), s.lower, s.upper,
          s.prior_sigma > 0
              ? (", prior " + Format("%g", s.value) + " +- " + Format("%g", s.prior_sigma)).c_str()
              : "");
    } else {
      std::printf("  %-14s %12.5g %12s  held\n", CalibrationParameterName(p).c_str(), r.value(p),
                  "-");
    }
  }
  if (r.fitted.size() > 1 && r.correlation.size() > 0) {
    std::printf("  correlation   ");
    for (CalibrationParameter p : r.fitted)
      std::printf(" %12s", CalibrationParameterName(p).c_str());
    std::printf("\n");
    for (std::size_t a = 0; a < r.fitted.size(); ++a) {
      std::printf("  %-14s", CalibrationParameterName(r.fitted[a]).c_str());
      for (std::size_t b = 0; b < r.fitted.size(); ++b) {
        std::printf(" %12.3f", r.correlation(static_cast<long>(a), static_cast<long>(b)));
      }
      std::printf("\n");
    }
  }
  if (o.objective == CalibrationObjective::kPredictionError) {
    // The nuisance force and what it costs each fitted parameter.
    const NuisanceNoiseLevels& n = r.noise_levels;
    for (int g = 0; g < 2; ++g) {
      std::printf(
          "  noise %-8s position %.3g m, velocity %.3g m/s; force: white %.3g N sqrt(s), "
          "random walk %.3g N/sqrt(s), rate walk %.3g N/s/sqrt(s)\n",
          g == 0 ? "x, y" : "z", n.position[g], n.velocity[g], n.force_white_noise[g],
          n.force_random_walk[g], n.force_rate_random_walk[g]);
    }
    std::printf("  nuisance force leaves");
    for (CalibrationParameter p : r.fitted) {
      std::printf(" %s %.2g", CalibrationParameterName(p).c_str(),
                  r.information_retained[static_cast<int>(p)]);
    }
    std::printf(" of the information (%d noise rounds)\n", r.noise_rounds);
  }
  const CeilingFormComparison& forms = r.ceiling_forms;
  if (forms.preferred != CeilingModel::kNone) {
    std::printf(
        "  ceiling form   chi-square %.4g momentum, %.4g stress (inverted "
        "Cheeseman-Bennett): %s preferred, evidence %.3g (%s above %g)\n",
        forms.momentum_chi_square, forms.stress_chi_square,
        CeilingModelName(forms.preferred).c_str(), forms.evidence,
        forms.evidence > CeilingFormComparison::kDecisive ? "decisive" : "not decisive",
        CeilingFormComparison::kDecisive);
  }
  std::printf("  fit            RMS position %.4f m, velocity %.4f m/s; reduced chi-square %.3g\n",
              r.rms_position_error, r.rms_velocity_error, r.reduced_chi_square);
  std::printf("  solver         %s (%s), %d evaluations, %d segments, %d residuals, %.2f s\n",
              CalibrationStatusName(r.status).c_str(), r.message.c_str(), r.evaluations, r.segments,
              r.residuals, r.solve_time);
  for (const std::string& name : r.at_bounds) {
    std::printf("  warning        %s ended on a bound: widen it or check the data\n", name.c_str());
  }
}

void RunCalibrate(CalibrateArguments& args) {
  CalibrationOptions& o = args.options;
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
  const PreparedLog& first = loaded.front();
  VehicleParameters vehicle = first.vehicle;
  for (int i = 0; i < kNumCalibrationParameters; ++i) o.parameters[i].fit = false;
  for (const std::string& name : args.fit) {
    try {
      o[ParseCalibrationParameter(name)].fit = true;
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--fit", e.what());
    }
  }
  const bool fit_mass = o[CalibrationParameter::kMass].fit;
  if (!first.mass && !fit_mass) {
    throw CLI::ValidationError(
        "--mass",
        "the vehicle mass is unknown: give --mass KG, --vehicle FILE.yaml or a "
        "'# mass_kg:' line, or fit it (--fit mass) with a prior or a second log "
        "with a known --payload");
  }
  StartFromVehicle(vehicle, first.mass, &o);
  for (const std::string& text : args.fixes) {
    const auto [p, v] = ParseAssignment("--fix", text, 1);
    o[p].fit = false;
    o[p].value = v[0];
  }
  for (const std::string& text : args.priors) {
    const auto [p, v] = ParseAssignment("--prior", text, 2);
    o[p].value = v[0];
    o[p].prior_sigma = v[1];
  }
  for (const std::string& text : args.bounds) {
    const auto [p, v] = ParseAssignment("--bounds", text, 2);
    o[p].lower = v[0];
    o[p].upper = v[1];
  }
  o.objective = ParseCalibrationObjective(args.objective);
  o.algorithm = ParseCalibrationAlgorithm(args.algorithm);
  o.global_start = args.global;
  const double mass = o[CalibrationParameter::kMass].value;

  std::printf(
      "proxima calibrate: %zu log%s, mass %s\n", args.logs.size(), args.logs.size() == 1 ? "" : "s",
      fit_mass ? "fitted" : (Format("%.3f", mass) + " kg from " + first.mass_origin).c_str());
  // The hover-throttle shortcut: T_max from the hover throttle, the first
  // guess of the fit unless the vehicle file gave one.
  const std::optional<CalibrationResult> shortcut = HoverShortcut(first.log, o);
  if (shortcut) {
    const double t_max = shortcut->value(CalibrationParameter::kMaxThrust);
    std::printf("  hover throttle %.4f -> T_max %.2f N (the shortcut, curve %.3f)\n",
                *HoverThrottle(first.log), t_max, o[CalibrationParameter::kThrustCurve].value);
    if (!vehicle.thrust_model.IsSet()) o[CalibrationParameter::kMaxThrust].value = t_max;
  }
  CalibrationResult result;
  if (args.hover_shortcut) {
    if (!shortcut) {
      throw InputError(args.logs.front(), 0, 0, "no hover in the log for --hover-shortcut");
    }
    result = *shortcut;
    std::printf("  --hover-shortcut: %s\n", result.message.c_str());
  } else {
    std::vector<CalibrationLog> logs;
    for (std::size_t i = 0; i < loaded.size(); ++i) {
      logs.push_back(
          {&loaded[i].log, args.logs[i], args.payloads.empty() ? 0.0 : args.payloads[i]});
    }
    std::string error;
    if (!o.IsValid(&error)) throw CLI::ValidationError("calibrate", error);
    result = Calibrate(logs, o);
    PrintResult(result, o);
  }
  if (result.status == CalibrationStatus::kNotIdentifiable) {
    std::printf("  not identifiable: %s\n", result.message.c_str());
    std::printf("  what the data do give: T_max / m = %.4f +- %.4f N/kg\n",
                result.max_thrust_per_mass, result.max_thrust_per_mass_sigma);
    throw std::runtime_error("no vehicle file written: " + result.message);
  }
  if (result.status == CalibrationStatus::kPoorFit) {
    std::printf("  poor fit: %s\n", result.message.c_str());
    if (!args.force_write) {
      throw std::runtime_error("no vehicle file written: " + result.message +
                               " (--force-write writes it anyway)");
    }
  } else if (!result.IsUsable()) {
    throw std::runtime_error("calibration failed: " + result.message);
  }
  std::vector<std::string> comments = {"written by proxima calibrate from"};
  for (const std::string& path : args.logs) comments.push_back("  " + path);
  for (const std::string& line : FittedParameterLines(result, o)) comments.push_back(line);
  vehicle = CalibratedVehicle(vehicle, result, o);
  WriteVehicleFile(args.output, vehicle, comments);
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
  sub->add_option("--objective", args->objective,
                  "output-error (integrated segments), equation-error (one-step) or "
                  "prediction-error (wind and other slow external forces fitted as a nuisance)")
      ->check(CLI::IsMember(CalibrationObjectiveNames()))
      ->capture_default_str();
  sub->add_option("--algorithm", args->algorithm,
                  "NLopt local algorithm: slsqp or lbfgs (exact gradients), bobyqa (none)")
      ->check(CLI::IsMember(CalibrationAlgorithmNames()))
      ->capture_default_str();
  sub->add_flag("--global", args->global, "A global search (DIRECT-L) before the local fit");
  sub->add_flag("--force-write", args->force_write,
                "Write the vehicle file even when the fit is poor (reduced chi-square "
                "far above 1)");
  sub->add_flag("--hover-shortcut", args->hover_shortcut,
                "Only T_max from the hover throttle (the curve held), no fit");
  sub->add_option("--segment", o.segment_duration, "Output-error segment length [s]")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--reference-voltage", o.reference_voltage,
                  "Voltage compensation (V / V_ref)^2 with this V_ref; 0 = off [V]")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--motor-time-constant", o.motor_time_constant,
                  "First-order motor response to the logged command [s]")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--latency", o.measurement_latency,
                  "State measured this long before its row's time, without t_capture [s]")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--position-sigma", o.position_sigma, "Position noise [m]")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--velocity-sigma", o.velocity_sigma, "Velocity noise [m/s]")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--max-evaluations", o.max_evaluations, "NLopt evaluation limit")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--max-time", o.max_time, "NLopt time limit [s]")
      ->check(kPositive)
      ->capture_default_str();
  return {sub, [sub, args] {
            ApplyYamlConfig(sub, args->config);
            RunCalibrate(*args);
          }};
}

}  // namespace proxima::cli
