#include "estimate_command.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "estimator_config.h"
#include "log_input.h"
#include "number_checks.h"
#include "progress.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/flight_log_schema.h"
#include "proxima/datasets/input_error.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/log_tuning.h"
#include "text_format.h"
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

void PrintTuning(const LogTuningResult& tuned, const EstimatorOptions& preset,
                 const std::string& preset_name) {
  const NoiseTuningResult& r = tuned.tuning;
  std::printf(
      "  tuning           %s: maximum likelihood of %d innovations (%d segments), "
      "%d evaluations, %.2f s\n",
      NoiseTuningStatusName(r.status).c_str(), r.samples_used, r.segments, r.evaluations,
      r.solve_time);
  for (const std::string& m : r.messages) std::printf("    %s\n", m.c_str());
  if (!r.usable()) {
    std::printf("    the estimate uses the preset %s unchanged\n", preset_name.c_str());
    return;
  }
  std::printf("  log-likelihood   %.1f (preset %s: %.1f)\n", r.log_likelihood, preset_name.c_str(),
              r.initial_log_likelihood);
  std::printf("  force model      %s", ForceModelName(r.force_model).c_str());
  if (r.force_model == ForceModel::kGaussMarkov) {
    std::printf(" (tau %.3g s, x%.2f)", r.force_time_constant, std::exp(r.time_constant_log_sigma));
  }
  std::printf(" by BIC:");
  for (const ForceModelFit& f : r.fits) {
    std::printf(" %s %s", ForceModelName(f.model).c_str(),
                f.fitted ? Format("%.1f", f.bic).c_str() : "failed");
  }
  std::printf("\n");
  const NoiseLevels before = NoiseLevelsOf(WithoutAccelerometer(preset));
  std::printf("  level                       tuned   1-sigma     preset\n");
  const bool rate = r.force_model == ForceModel::kForceRate;
  for (int i = 0; i < NoiseLevels::kCount; ++i) {
    if (!rate && (i == NoiseLevels::kForceRateProcessXy || i == NoiseLevels::kForceRateProcessZ)) {
      continue;
    }
    const std::string spread = r.on_bound[i] < 0   ? "floor"
                               : r.on_bound[i] > 0 ? "ceiling"
                               : std::isfinite(r.log_sigma[i])
                                   ? "x" + Format("%.2f", std::exp(r.log_sigma[i]))
                                   : "-";
    const std::string preset_level = before[i] > 0.0 ? Format("%9.3g", before[i]) : "        -";
    std::printf("  %-21s %9.3g %-4s %7s  %s\n", NoiseLevels::Name(i), r.levels[i],
                NoiseLevels::Unit(i), spread.c_str(), preset_level.c_str());
  }
  std::printf("  innovations      NIS");
  for (const InnovationCheck& c : r.innovations) std::printf(" %.2f", c.nis);
  std::printf(", lag-1 autocorrelation");
  for (const InnovationCheck& c : r.innovations) std::printf(" %+.2f", c.autocorrelation);
  std::printf(" (p, v: x y z); %.2f %% beyond the 99.9 %% quantile\n", 100.0 * r.outlier_fraction);
  std::printf("  robust loss      Huber at %.2f sigma of a measurement block\n",
              tuned.options.loss_scale);
  for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
}

void RunEstimate(const EstimateArguments& args, const YAML::Node& config_section) {
  PreparedLog loaded = LoadLog(args.input, /*need_thrust=*/true);
  for (const std::string& note : loaded.notes) std::fprintf(stderr, "  %s\n", note.c_str());
  const FlightLog& log = loaded.log;
  if (!loaded.mass) {
    throw CLI::ValidationError(
        "--mass",
        "the vehicle mass is unknown: give --mass KG, --vehicle FILE.yaml, or a "
        "'# mass_kg: KG' line in the log");
  }

  // The preset for this vehicle, then the config's `estimator:` section.
  EstimatorOptions preset = EstimatorPreset(args.preset, *loaded.mass);
  if (config_section) ApplyEstimatorConfig(config_section, args.config, &preset);

  LogEstimationOptions o;
  o.estimator = ParseEstimatorKind(args.estimator);
  o.mode = ParseEstimationMode(args.mode);
  o.rate = args.rate;
  o.limits = args.limits;
  o.linear_drag = loaded.vehicle.linear_drag;
  o.mass = *loaded.mass;
  std::optional<LogTuningResult> tuned;
  const bool any_model = args.force_model == "auto";
  if (!any_model) preset = WithForceModel(preset, ParseForceModel(args.force_model));
  // The accelerometer: on, off, or (auto) where the log has it and the
  // force model allows it.
  const bool use_accelerometer =
      args.accelerometer == "on" || (args.accelerometer == "auto" && LogHasSpecificForce(log) &&
                                     preset.force_model == ForceModel::kRandomWalk);
  if (use_accelerometer && !LogHasSpecificForce(log)) {
    throw CLI::ValidationError("--accelerometer",
                               "on, but " + args.input.path + " has no ax, ay, az columns");
  }
  if (use_accelerometer && preset.force_model != ForceModel::kRandomWalk) {
    throw CLI::ValidationError("--accelerometer",
                               "the accelerometer model has a random-walk force, not " +
                                   ForceModelName(preset.force_model));
  }
  if (!use_accelerometer) {
    preset = WithoutAccelerometer(preset);
  } else if (!preset.accelerometer) {
    preset = WithAccelerometer(preset);
  }
  o.estimator_options = preset;
  if (args.tune == "auto") {
    LogTuningOptions t;
    t.base = preset;
    if (!any_model) t.tuning.force_models = {preset.force_model};
    t.mass = o.mass;
    t.linear_drag = o.linear_drag;
    t.rate = o.rate;
    t.limits = o.limits;
    tuned = TuneEstimator(log, t);
    o.estimator_options = tuned->options;
  }
  const std::string source = tuned ? "tuned from preset " + args.preset : "preset " + args.preset;
  std::printf("proxima estimate: %s (%s, %s) on %s, mass %.3f kg from %s\n", args.estimator.c_str(),
              args.mode.c_str(), source.c_str(), args.input.path.c_str(), o.mass,
              loaded.mass_origin.c_str());
  if (tuned) PrintTuning(*tuned, preset, args.preset);
  if (o.estimator_options.accelerometer) {
    const double measured = tuned ? tuned->specific_force_noise : 0.0;
    std::printf(
        "  accelerometer    ax, ay, az with a bias state: white noise %.3g m/s^2 (%s), "
        "bias walk %.3g m/s^2/sqrt(s)\n",
        AccelerometerNoiseOf(o.estimator_options).specific_force,
        measured >= kMinSpecificForceNoise ? "from the log"
        : measured > 0.0 ? Format("the floor; the log's differences read %.3g", measured).c_str()
                         : "not tuned",
        AccelerometerNoiseOf(o.estimator_options).bias_walk);
  } else if (LogHasSpecificForce(log)) {
    std::printf("  accelerometer    in the log, not used (--accelerometer %s, force model %s)\n",
                args.accelerometer.c_str(), ForceModelName(preset.force_model).c_str());
  }
  if (args.tune_only) {
    if (!tuned->tuning.usable()) throw std::runtime_error("the tuning failed: nothing written");
    WriteEstimatorConfig(
        args.output, tuned->options, {{"tune", "none"}},
        {"proxima estimate --tune-only: the noise model fitted to " + args.input.path + " (" +
             NoiseTuningStatusName(tuned->tuning.status) + ")",
         "reuse with: proxima estimate LOG --config " + args.output});
    std::printf("  output           %s (the estimator: section; --config reads it)\n",
                args.output.c_str());
    return;
  }
  if (args.iterations > 0) o.estimator_options.max_iterations = args.iterations;
  o.estimator_options.compute_covariance = true;
  if (!args.quiet && StderrIsTerminal()) {
    o.progress = [](double fraction) { ShowProgress(fraction); };
  }

  const LogEstimationResult result = EstimateLog(log, o);
  WriteCsvLog(result.estimate, args.output);

  const LogEstimationSummary& s = result.summary;
  std::printf(
      "  steps            %d at %.1f Hz (%s); %d resets, %d solver failures, "
      "%d on a bound\n",
      s.steps, s.rates.samples,
      args.rate > 0 ? ("grid " + Format("%g", args.rate) + " Hz").c_str() : "every sample",
      s.resets, s.solver_failures, s.on_bound);
  std::printf("  channels         position %.1f Hz, velocity %.1f Hz", s.rates.position,
              s.rates.velocity);
  if (s.accelerometer) std::printf(", accelerometer %.1f Hz", s.rates.specific_force);
  std::printf(", inputs %.1f Hz\n", s.rates.samples);
  for (const SkippedSamples& skipped : s.skipped) {
    std::printf("  skipped          %s\n", DescribeSkipped(skipped).c_str());
  }
  if (s.thrust_unreliable > 0) {
    std::printf(
        "  thrust           %d samples with a saturated throttle (>= %.2f): their thrust "
        "is left to the model, not made a force (column thrust_reliable)\n",
        s.thrust_unreliable, kSaturatedThrottle);
  }
  std::printf("  solve time       median %.3f ms  p99 %.3f ms  max %.3f ms\n",
              1e3 * s.solve_time.median, 1e3 * s.solve_time.p99, 1e3 * s.solve_time.max);
  if (s.has_truth) {
    std::printf("  RMS error        fx %.4f N  fy %.4f N  fz %.4f N  (against f*_true)\n",
                s.rms_error[0], s.rms_error[1], s.rms_error[2]);
  }
  std::printf("  output           %s (%zu rows)\n", args.output.c_str(),
              result.estimate.num_rows());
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
