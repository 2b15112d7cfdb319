#include "commands.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "estimate_options.h"
#include "log_input.h"
#include "number_checks.h"
#include "progress.h"
#include "proxima/offline/batch_estimation.h"
#include "proxima/offline/vehicle_file.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct BatchArguments {
  std::vector<std::string> logs;
  LogInputArguments vehicle;  ///< its path unused: the logs are many
  std::string output;
  EstimateOptionArguments estimate;
  int threads = 0;
  bool no_resume = false;
  bool quiet = false;
};

// What the config file says, for the up-to-date check: its text.
std::string FileText(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void RunBatchEstimate(const BatchArguments& args) {
  const std::vector<std::string> logs = FindLogs(args.logs);
  BatchEstimationOptions o;
  o.estimate = JobOptions(args.estimate);
  if (!args.vehicle.vehicle_file.empty()) {
    o.estimate.vehicle.vehicle = ReadVehicleFile(args.vehicle.vehicle_file);
    o.estimate.vehicle.vehicle_origin = args.vehicle.vehicle_file;
  }
  if (args.vehicle.mass > 0.0) {
    o.estimate.vehicle.mass = args.vehicle.mass;
    o.estimate.vehicle.mass_origin = "--mass";
  }
  o.configuration = FileText(args.estimate.config) + FileText(args.vehicle.vehicle_file);
  o.output_dir = args.output;
  o.threads = args.threads;
  o.resume = !args.no_resume;
  std::printf("proxima batch estimate: %zu logs -> %s\n", logs.size(), args.output.c_str());
  const bool bar = !args.quiet && StderrIsTerminal();
  const std::vector<BatchLogResult> results =
      RunBatchEstimation(logs, o, [&](const BatchLogResult& r, int done, int total) {
        if (bar) ShowProgress(static_cast<double>(done) / total, r.log);
        if (r.outcome == BatchLogResult::Outcome::kFailed) {
          if (bar) std::fprintf(stderr, "\n");
          std::fprintf(stderr, "  failed: %s\n", r.error.c_str());
        }
      });
  const std::string csv = args.output + "/summary.csv", markdown = args.output + "/summary.md";
  WriteBatchSummary(results, csv, markdown);
  int counts[3] = {0, 0, 0};
  for (const BatchLogResult& r : results) ++counts[static_cast<int>(r.outcome)];
  std::printf("  logs             %d estimated, %d up to date, %d failed\n", counts[0], counts[1],
              counts[2]);
  std::printf("  summary          %s, %s\n", csv.c_str(), markdown.c_str());
  if (counts[2] > 0) throw std::runtime_error(std::to_string(counts[2]) + " logs failed");
}

}  // namespace

Command AddBatchCommand(CLI::App* app) {
  CLI::App* batch = app->add_subcommand("batch", "Run a job over many logs, on all cores");
  batch->require_subcommand(1);
  CLI::App* sub = batch->add_subcommand(
      "estimate",
      "Estimate every log (files, or the *.csv and *.ulg of directories) into -o DIR: "
      "STEM.estimate.csv and STEM.report.txt per log, summary.csv and summary.md; logs "
      "whose outputs are complete, newer and made with the same options are skipped");
  auto args = std::make_shared<BatchArguments>();
  AddConfigOption(sub, &args->estimate.config);
  sub->add_option("logs", args->logs, "Flight logs or directories of them")->required();
  sub->add_option("-o,--output", args->output, "Output directory")->required();
  AddVehicleOptions(sub, &args->vehicle);
  AddEstimateOptions(sub, &args->estimate);
  AddChecked(sub, "-j,--threads", &args->threads, "Workers (0 = one per core)", kNonNegative);
  sub->add_flag("--no-resume", args->no_resume, "Estimate every log again");
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar");
  return {batch, [sub, args] {
            if (!sub->parsed()) return;
            ReadEstimateConfig(sub, &args->estimate);
            try {
              RunBatchEstimate(*args);
            } catch (const OptionError& error) {
              throw AsOptionError(error);
            }
          }};
}

}  // namespace proxima::cli
