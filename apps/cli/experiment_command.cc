#include "commands.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "flight_options.h"
#include "number_checks.h"
#include "plot_script.h"
#include "progress.h"
#include "proxima/closed_loop/ceiling_experiment.h"
#include "proxima/closed_loop/experiment_report.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct ExperimentArguments {
  FlightArguments flight;
  CeilingExperimentOptions options;  ///< distances, seeds, threads as parsed
  std::vector<std::string> controllers = {"pid", "nmpc", "force-nmpc"};
  std::vector<std::string> sensitivity;
  std::string output = "ceiling-experiment";
  std::string config;
  bool no_figures = false;
  bool quiet = false;
  bool paper_only = false;
  std::string python;
};

void RunExperiment(const ExperimentArguments& args) {
  CeilingExperimentOptions o = args.options;
  o.base = ResolveFlightOptions(args.flight);
  o.controllers = ParseControllers(args.controllers);
  if (args.paper_only) o.variants = {BaselineVariant()};
  if (!args.sensitivity.empty()) {
    for (ExperimentVariant& v : SensitivityVariants(args.sensitivity, o.base)) {
      o.variants.push_back(std::move(v));
    }
  }
  std::string error;
  if (!o.IsValid(&error)) throw CLI::ValidationError("experiment ceiling", error);

  const int planned = static_cast<int>(PlanCeilingExperiment(o).size());
  std::printf(
      "proxima experiment ceiling: %d flights (%zu variants x %zu distances x "
      "%zu controllers x %d seeds, plus references) -> %s\n",
      planned, o.variants.size(), o.distances.size(), o.controllers.size(), o.seeds,
      args.output.c_str());
  std::fflush(stdout);
  const bool progress = !args.quiet && StderrIsTerminal();
  std::string summary;
  const CeilingExperimentResult result = RunCeilingExperimentInto(
      o, args.output,
      [&](int done, int total, const std::string& stem) {
        if (progress) ShowProgress(static_cast<double>(done) / total, stem);
      },
      &summary);
  std::printf("\n%s\n", summary.c_str());
  std::printf(
      "  %d flights in %.1f s; tables runs.csv, aggregates.csv, summary.md and "
      "logs/ in %s\n",
      planned, result.seconds, args.output.c_str());
  std::fflush(stdout);
  if (!args.no_figures) RunPlotScript("plot_experiment.py", args.python, args.output);
}

}  // namespace

std::vector<Command> AddExperimentCommands(CLI::App* app) {
  CLI::App* experiment = app->add_subcommand("experiment", "Reproduce the paper's experiments");
  experiment->require_subcommand(1);
  CLI::App* sub = experiment->add_subcommand(
      "ceiling",
      "The paper's Section VI: PID, nominal NMPC and Force-NMPC held at 16, 11, 6 "
      "and 1 cm below a ceiling, then 5 and 3 mm, over seeds, with the proximity-aware "
      "Force-NMPC beside the paper's controllers; tables, logs and figures");
  auto args = std::make_shared<ExperimentArguments>();
  args->flight.options.force_switch_time = 1.0;  // on the hover, before the climb
  AddConfigOption(sub, &args->config);
  AddValue(sub, "-o,--output", &args->output, "Directory for tables, logs and figures");
  AddChecked(sub, "--distances", &args->options.distances,
             "Distances to hold, vehicle top to ceiling [m]", kNonNegative)
      ->delimiter(',');
  AddChecked(sub, "--controllers", &args->controllers, "Controllers to fly",
             CLI::IsMember(ControllerKindNames()))
      ->delimiter(',');
  AddChecked(sub, "--seeds", &args->options.seeds, "Flights per setting (sensor-noise seeds)",
             kPositive);
  AddChecked(sub, "--first-seed", &args->options.first_seed, "Seed of the first flight",
             kNonNegative);
  sub->add_option("--sensitivity", args->sensitivity,
                  "Also run sensitivity studies: alpha (0.43 and 1.6), stress (model), "
                  "r-order (the other reading of R), nominal-input (the other centre), all")
      ->delimiter(',')
      ->check(CLI::IsMember({"alpha", "stress", "r-order", "nominal-input", "all"}));
  AddExperimentRunOptions(sub, &args->options.threads, &args->no_figures, &args->python);
  AddFlightOptions(sub, &args->flight);
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar");
  sub->add_flag("--paper-only", args->paper_only,
                "The paper's setting only: no proximity variant (the distances stay as given)");
  return {{sub,
           [sub, args] {
             ApplyYamlConfig(sub, args->config);
             RunExperiment(*args);
           }},
          AddMonteCarloCommand(experiment)};
}

}  // namespace proxima::cli
