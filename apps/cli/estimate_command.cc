#include "commands.h"

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "estimate_options.h"
#include "log_input.h"
#include "progress.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/offline/log_file_estimation.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct EstimateArguments {
  LogInputArguments input;
  std::string output;
  EstimateOptionArguments estimate;
  bool tune_only = false;
  bool quiet = false;
};

void RunEstimate(const EstimateArguments& args) {
  PreparedLog loaded = LoadLog(args.input, /*need_thrust=*/true);
  for (const std::string& note : loaded.notes) std::fprintf(stderr, "  %s\n", note.c_str());
  if (!loaded.mass) {
    throw CLI::ValidationError(
        "--mass",
        "the vehicle mass is unknown: give --mass KG, --vehicle FILE.yaml, or a "
        "'# mass_kg: KG' line in the log");
  }
  LogFileEstimationOptions o = JobOptions(args.estimate);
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
    WriteTunedConfig(e, args.output);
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
  AddConfigOption(sub, &args->estimate.config);
  sub->add_option("log", args->input.path, "Flight log (v1 CSV or PX4 ULog)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output,
                  "Estimate to write (CSV), or with --tune-only the tuned config (YAML)")
      ->required();
  AddVehicleOptions(sub, &args->input);
  AddEstimateOptions(sub, &args->estimate);
  sub->add_flag("--tune-only", args->tune_only,
                "Only tune, and write the tuned estimator config to -o (YAML)");
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar");
  return {sub, [sub, args] {
            ReadEstimateConfig(sub, &args->estimate);
            if (args->tune_only && args->estimate.tune != "auto") {
              throw CLI::ValidationError("--tune-only", "needs --tune auto");
            }
            RunEstimate(*args);
          }};
}

}  // namespace proxima::cli
