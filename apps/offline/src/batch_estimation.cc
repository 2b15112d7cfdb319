#include "proxima/offline/batch_estimation.h"

#include <algorithm>
#include <filesystem>
#include <mutex>

#include "batch_support.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/models/string_printf.h"

namespace proxima {
namespace {

const char* const kHeader =
    "log,outcome,rows,steps,rate_hz,position_hz,tuning,force_model,solver_failures,resets,"
    "rms_fx,rms_fy,rms_fz,time_s,error";

// The options that decide an estimate, as text: a log is up to date only
// for the options it was estimated with.
std::string Signature(const BatchEstimationOptions& o) {
  const LogFileEstimationOptions& e = o.estimate;
  return StringPrintf(
      "preset %s, %s %s, rate %.17g, iterations %d, tune %d, force model %s, accelerometer %s, "
      "mass %.17g, limits %.17g %.17g %.17g %.17g %.17g, configuration %s",
      e.preset.c_str(), EstimatorKindName(e.estimator).c_str(), EstimationModeName(e.mode).c_str(),
      e.rate, e.iterations, e.tune, e.force_model ? ForceModelName(*e.force_model).c_str() : "auto",
      AccelerometerUseName(e.accelerometer).c_str(), e.vehicle.mass.value_or(0.0),
      e.limits.position, e.limits.velocity, e.limits.thrust_in_weights, e.limits.angle,
      e.limits.specific_force, internal::ConfigurationText(o.batch).c_str());
}

std::string Rms(const BatchLogResult& r, int axis) {
  return r.has_truth ? StringPrintf("%.6g", r.rms_error[axis]) : "";
}

std::string Row(const BatchLogResult& r) {
  return internal::CsvField(r.log) + "," + BatchOutcomeName(r.outcome) + "," +
         std::to_string(r.rows) + "," + std::to_string(r.steps) + "," +
         StringPrintf("%.2f", r.rate) + "," + StringPrintf("%.2f", r.position_rate) + "," +
         r.tuning + "," + r.force_model + "," + std::to_string(r.solver_failures) + "," +
         std::to_string(r.resets) + "," + Rms(r, 0) + "," + Rms(r, 1) + "," + Rms(r, 2) + "," +
         StringPrintf("%.3f", r.seconds) + "," + internal::CsvField(r.error);
}

// A row read back from a log's summary; nullopt for one not of this job.
std::optional<BatchLogResult> FromFields(const std::vector<std::string>& f) {
  if (f.size() != 15) return std::nullopt;
  try {
    BatchLogResult r;
    r.rows = std::stoul(f[2]);
    r.steps = std::stoi(f[3]);
    r.rate = std::stod(f[4]);
    r.position_rate = std::stod(f[5]);
    r.tuning = f[6];
    r.force_model = f[7];
    r.solver_failures = std::stoi(f[8]);
    r.resets = std::stoi(f[9]);
    r.has_truth = !f[10].empty();
    for (int i = 0; i < 3 && r.has_truth; ++i) r.rms_error[i] = std::stod(f[10 + i]);
    r.seconds = std::stod(f[13]);
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

BatchLogResult Estimate(const std::string& log, const LogFileEstimationOptions& options,
                        const std::string& stem) {
  const LogFileEstimate e = EstimateLogFile(log, options);
  const LogEstimationSummary& s = e.estimation->summary;
  BatchLogResult r;
  r.rows = e.prepared.log.num_rows();
  r.steps = s.steps;
  r.rate = s.rates.samples;
  r.position_rate = s.rates.position;
  r.tuning = e.tuning ? NoiseTuningStatusName(e.tuning->tuning.status) : "none";
  r.force_model = ForceModelName(e.estimator_options.model.force_model);
  r.solver_failures = s.solver_failures;
  r.resets = s.resets;
  r.has_truth = s.has_truth;
  std::copy(s.rms_error, s.rms_error + 3, r.rms_error);
  r.seconds = e.wall_time;
  internal::WriteWhole(stem + ".estimate.csv",
                       [&](const std::string& part) { WriteCsvLog(e.estimation->estimate, part); });
  internal::WriteText(stem + ".report.txt", e.FullReport());
  return r;
}

}  // namespace

bool BatchEstimationOptions::IsValid(std::string* error) const {
  if (!batch.IsValid(error)) return false;
  if (estimate.tune_only) {
    *error = "tune_only: a batch estimates";
    return false;
  }
  return estimate.IsValid(error);
}

std::vector<BatchLogResult> RunBatchEstimation(const std::vector<std::string>& logs,
                                               const BatchEstimationOptions& options,
                                               const BatchProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  std::mutex lock;
  LogFileEstimationOptions job = options.estimate;
  job.progress = nullptr;
  // The workers use the cores; a tuner's own threads would oversubscribe them.
  if (options.batch.threads != 1 && logs.size() > 1) job.parallel_tuning = false;
  if (options.estimate.configure) {
    job.configure = [&lock, configure = options.estimate.configure](EstimatorOptions* o) {
      std::lock_guard<std::mutex> hold(lock);
      configure(o);
    };
  }
  return internal::RunBatch<BatchLogResult>(
      logs, options.batch,
      {kHeader,
       Signature(options),
       {".estimate.csv", ".report.txt"},
       Row,
       FromFields,
       [&](const std::string& log, const std::string& stem) { return Estimate(log, job, stem); }},
      progress, &lock);
}

void WriteBatchSummary(const std::vector<BatchLogResult>& results, const std::string& csv_path,
                       const std::string& markdown_path) {
  std::string table =
      "| log | outcome | rows | steps | rate [Hz] | position [Hz] | tuning | force model | "
      "solver failures | RMS fx, fy, fz [N] | time [s] | error |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BatchLogResult& r : results) {
    const std::string rms = r.has_truth ? StringPrintf("%.4f, %.4f, %.4f", r.rms_error[0],
                                                       r.rms_error[1], r.rms_error[2])
                                        : "-";
    StringAppendF(&table, "| %s | %s | %zu | %d | %.1f | %.1f | %s | %s | %d | %s | %.2f | %s |\n",
                  internal::MarkdownCell(r.log).c_str(), BatchOutcomeName(r.outcome).c_str(),
                  r.rows, r.steps, r.rate, r.position_rate, r.tuning.c_str(), r.force_model.c_str(),
                  r.solver_failures, rms.c_str(), r.seconds,
                  internal::MarkdownCell(r.error).c_str());
  }
  internal::WriteSummaryFiles<BatchLogResult>(results, kHeader, Row, table, csv_path,
                                              markdown_path);
}

}  // namespace proxima
