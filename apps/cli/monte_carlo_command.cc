#include "commands.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "flight_options.h"
#include "number_checks.h"
#include "plot_script.h"
#include "proxima/closed_loop/monte_carlo_report.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct MonteCarloArguments {
  FlightArguments flight;
  MonteCarloOptions options;  ///< draws, seed, threads as parsed
  std::vector<std::string> controllers = {"pid", "force-nmpc"};
  std::string output = "monte-carlo";
  std::string config;
  bool no_figures = false;
  std::string python;
};

void RunMonteCarloCommand(const MonteCarloArguments& args) {
  MonteCarloOptions o = args.options;
  o.base = ResolveFlightOptions(args.flight);
  o.controllers = ParseMonteCarloControllers(args.controllers);
  std::string error;
  if (!o.IsValid(&error)) throw CLI::ValidationError("experiment monte-carlo", error);
  std::printf("proxima experiment monte-carlo: %d draws x %zu controllers -> %s\n", o.draws,
              o.controllers.size(), args.output.c_str());
  std::fflush(stdout);
  const MonteCarloStudy study = RunMonteCarloStudy(o, args.output);
  std::printf("\n%s\n  %zu flights in %.1f s; flights.csv, bins.csv, summary.md in %s\n",
              study.summary.c_str(), study.result.flights.size(), study.seconds,
              args.output.c_str());
  std::fflush(stdout);
  if (!args.no_figures) RunPlotScript("plot_monte_carlo.py", args.python, args.output);
}

}  // namespace

Command AddMonteCarloCommand(CLI::App* experiment) {
  CLI::App* sub = experiment->add_subcommand(
      "monte-carlo",
      "Closed-loop flights under drawn faults: mass and thrust errors, ceiling strength, "
      "motion-capture latency, drops and outliers, motor lag, distance; outcomes per "
      "controller and factor");
  auto args = std::make_shared<MonteCarloArguments>();
  args->flight.options.force_switch_time = 1.0;  // on the hover, before the climb
  AddConfigOption(sub, &args->config);
  AddValue(sub, "-o,--output", &args->output, "Directory for the tables and the figure");
  AddChecked(sub, "--draws", &args->options.draws,
             "Draws of the factors (each flown by every controller)", kPositive);
  AddChecked(sub, "--seed", &args->options.seed, "Seed of the draws", kNonNegative);
  AddChecked(sub, "--controllers", &args->controllers,
             "Controllers to fly (an NMPC with -proximity: predicting the ceiling's pull, its "
             "alpha off by the drawn nmpc_alpha_ratio)",
             CLI::IsMember(MonteCarloControllerNames()))
      ->delimiter(',');
  sub->add_flag("--failure-logs", args->options.keep_failure_logs,
                "Write the log of every flight that does not hold to logs/draw-NNN-CONTROLLER.csv "
                "in the output directory");
  AddExperimentRunOptions(sub, &args->options.threads, &args->no_figures, &args->python);
  AddFlightOptions(sub, &args->flight);
  return {sub, [sub, args] {
            ApplyYamlConfig(sub, args->config);
            RunMonteCarloCommand(*args);
          }};
}

}  // namespace proxima::cli
