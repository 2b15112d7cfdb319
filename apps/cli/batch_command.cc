#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "calibrate_options.h"
#include "commands.h"
#include "estimate_options.h"
#include "log_input.h"
#include "number_checks.h"
#include "progress.h"
#include "proxima/offline/batch_calibration.h"
#include "proxima/offline/batch_estimation.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

// What every batch takes: the logs, -o DIR, the vehicle, the workers.
struct BatchArguments {
  std::vector<std::string> logs;
  LogInputArguments vehicle;  ///< its path unused: the logs are many
  std::string output, config;
  int threads = 0;
  bool no_resume = false;
  bool quiet = false;
};

CLI::App* AddBatchJob(CLI::App* batch, const char* name, const char* help,
                      const std::shared_ptr<BatchArguments>& args) {
  CLI::App* sub = batch->add_subcommand(name, help);
  AddConfigOption(sub, &args->config);
  sub->add_option("logs", args->logs, "Flight logs or directories of them")->required();
  sub->add_option("-o,--output", args->output, "Output directory")->required();
  AddVehicleOptions(sub, &args->vehicle);
  AddChecked(sub, "-j,--threads", &args->threads, "Workers (0 = one per core)", kNonNegative);
  sub->add_flag("--no-resume", args->no_resume, "Run every log again");
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar");
  return sub;
}

BatchSettings Settings(const BatchArguments& args, VehicleSource* vehicle) {
  *vehicle = VehicleSourceOf(args.vehicle);
  BatchSettings s;
  for (const std::string& file : {args.config, args.vehicle.vehicle_file}) {
    if (!file.empty()) s.configuration_files.push_back(file);
  }
  s.output_dir = args.output;
  s.threads = args.threads;
  s.resume = !args.no_resume;
  return s;
}

// The progress bar, and a line per log that failed.
BatchProgress Progress(const BatchArguments& args) {
  const bool bar = !args.quiet && StderrIsTerminal();
  return [bar](const std::string& log, BatchOutcome outcome, const std::string& error, int done,
               int total) {
    if (bar) ShowProgress(static_cast<double>(done) / total, log);
    if (outcome == BatchOutcome::kFailed) {
      if (bar) std::fprintf(stderr, "\n");
      std::fprintf(stderr, "  failed: %s\n", error.c_str());
    }
  };
}

// The counts and where the summary is; exit code 1 when a log failed.
template <class Row>
void Finish(const std::vector<Row>& rows, const std::string& dir) {
  std::vector<BatchOutcome> outcomes;
  for (const Row& r : rows) outcomes.push_back(r.outcome);
  std::printf("  logs             %s\n", BatchOutcomeCounts(outcomes).c_str());
  std::printf("  summary          %s/summary.csv, %s/summary.md\n", dir.c_str(), dir.c_str());
  const auto failed = std::count(outcomes.begin(), outcomes.end(), BatchOutcome::kFailed);
  if (failed > 0) throw std::runtime_error(std::to_string(failed) + " logs failed");
}

}  // namespace

Command AddBatchCommand(CLI::App* app) {
  CLI::App* batch = app->add_subcommand("batch", "Run a job over many logs, on all cores");
  batch->require_subcommand(1);
  auto estimate_args = std::make_shared<BatchArguments>();
  auto estimate = std::make_shared<EstimateOptionArguments>();
  CLI::App* estimate_sub = AddBatchJob(
      batch, "estimate",
      "Estimate every log (files, or the *.csv and *.ulg of directories) into -o DIR: "
      "STEM.estimate.csv and STEM.report.txt per log, summary.csv and summary.md; logs whose "
      "outputs are complete, newer and made with the same options are skipped",
      estimate_args);
  AddEstimateOptions(estimate_sub, estimate.get());
  auto calibrate_args = std::make_shared<BatchArguments>();
  auto calibrate = std::make_shared<CalibrateOptionArguments>();
  CLI::App* calibrate_sub = AddBatchJob(
      batch, "calibrate",
      "Calibrate each log on its own (one vehicle per log) into -o DIR: STEM.vehicle.yaml "
      "and STEM.report.txt per log, summary.csv and summary.md; resumable as estimate",
      calibrate_args);
  AddCalibrateOptions(calibrate_sub, calibrate.get());
  return {batch, [=] {
            if (estimate_sub->parsed()) {
              estimate->config = estimate_args->config;
              ReadEstimateConfig(estimate_sub, estimate.get());
              BatchEstimationOptions o;
              o.estimate = JobOptions(*estimate);
              o.batch = Settings(*estimate_args, &o.estimate.vehicle);
              const std::vector<std::string> logs = FindLogs(estimate_args->logs);
              std::printf("proxima batch estimate: %zu logs -> %s\n", logs.size(),
                          o.batch.output_dir.c_str());
              const auto rows = RunBatchEstimation(logs, o, Progress(*estimate_args));
              WriteBatchSummary(rows, o.batch.output_dir + "/summary.csv",
                                o.batch.output_dir + "/summary.md");
              Finish(rows, o.batch.output_dir);
            } else if (calibrate_sub->parsed()) {
              ApplyYamlConfig(calibrate_sub, calibrate_args->config);
              BatchCalibrationOptions o;
              o.calibrate = CalibrationJobOptions(*calibrate);
              o.force_write = calibrate->force_write;
              o.batch = Settings(*calibrate_args, &o.calibrate.vehicle);
              const std::vector<std::string> logs = FindLogs(calibrate_args->logs);
              std::printf("proxima batch calibrate: %zu logs -> %s\n", logs.size(),
                          o.batch.output_dir.c_str());
              const auto rows = RunBatchCalibration(logs, o, Progress(*calibrate_args));
              WriteBatchCalibrationSummary(rows, o.batch.output_dir + "/summary.csv",
                                           o.batch.output_dir + "/summary.md");
              Finish(rows, o.batch.output_dir);
            }
          }};
}

}  // namespace proxima::cli
