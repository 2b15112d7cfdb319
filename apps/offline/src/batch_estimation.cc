#include "proxima/offline/batch_estimation.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "batch_summary.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/input_error.h"
#include "proxima/models/string_printf.h"

namespace proxima {
namespace {

namespace fs = std::filesystem;

bool IsLogFile(const fs::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".csv" || ext == ".ulg";
}

struct OutputPaths {
  std::string estimate, report, summary;
};

OutputPaths OutputsOf(const std::string& log, const std::string& dir) {
  const std::string stem = (fs::path(dir) / fs::path(log).stem()).string();
  return {stem + ".estimate.csv", stem + ".report.txt", stem + ".summary.csv"};
}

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
      e.limits.specific_force, o.configuration.c_str());
}

// Writes through a temporary file, so a file under its final name is whole.
template <class Write>
void WriteWhole(const std::string& path, Write&& write) {
  const std::string part = path + ".part";
  write(part);
  fs::rename(part, path);
}

void WriteText(const std::string& path, const std::string& text) {
  WriteWhole(path, [&](const std::string& part) {
    std::ofstream out(part);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + part);
  });
}

// The summary row of a log whose outputs are complete, newer than the log
// and made with these options.
std::optional<BatchLogResult> UpToDate(const std::string& log, const OutputPaths& out,
                                       const std::string& signature) {
  std::error_code error;
  const auto log_time = fs::last_write_time(log, error);
  if (error) return std::nullopt;
  for (const std::string& path : {out.estimate, out.report, out.summary}) {
    const auto time = fs::last_write_time(path, error);
    if (error || time < log_time) return std::nullopt;
  }
  std::ifstream in(out.summary + ".options");
  std::string written;
  if (!std::getline(in, written) || written != signature) return std::nullopt;
  std::optional<BatchLogResult> row = internal::ReadSummaryRow(out.summary);
  if (!row || row->outcome == BatchLogResult::Outcome::kFailed) return std::nullopt;
  row->outcome = BatchLogResult::Outcome::kUpToDate;
  row->log = log;
  return row;
}

BatchLogResult Estimate(const std::string& log, const LogFileEstimationOptions& options,
                        const OutputPaths& out, const std::string& signature) {
  BatchLogResult r;
  r.log = log;
  try {
    const LogFileEstimate e = EstimateLogFile(log, options);
    const LogEstimationSummary& s = e.estimation->summary;
    r.outcome = BatchLogResult::Outcome::kEstimated;
    r.rows = e.prepared.log.num_rows();
    r.steps = s.steps;
    r.rate = s.rates.samples;
    r.position_rate = s.rates.position;
    r.tuning = e.tuning ? NoiseTuningStatusName(e.tuning->tuning.status) : "none";
    r.force_model = ForceModelName(e.estimator_options.force_model);
    r.solver_failures = s.solver_failures;
    r.resets = s.resets;
    r.has_truth = s.has_truth;
    std::copy(s.rms_error, s.rms_error + 3, r.rms_error);
    r.seconds = e.wall_time;
    WriteWhole(out.estimate,
               [&](const std::string& part) { WriteCsvLog(e.estimation->estimate, part); });
    WriteText(out.report, e.FullReport());
    WriteText(out.summary + ".options", signature + "\n");
    // Last: the mark that this log's outputs are complete.
    WriteText(out.summary, internal::SummaryHeader() + "\n" + internal::SummaryRow(r) + "\n");
  } catch (const std::exception& error) {
    r.outcome = BatchLogResult::Outcome::kFailed;
    r.error = error.what();
  }
  return r;
}

}  // namespace

std::vector<std::string> FindLogs(const std::vector<std::string>& paths) {
  std::vector<std::string> logs;
  for (const std::string& path : paths) {
    std::error_code error;
    if (fs::is_directory(path, error)) {
      std::vector<std::string> found;
      for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
        if (entry.is_regular_file() && IsLogFile(entry.path())) found.push_back(entry.path());
      }
      if (found.empty()) throw InputError(path, 0, 0, "a directory without *.csv or *.ulg logs");
      std::sort(found.begin(), found.end());
      logs.insert(logs.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(path, error)) {
      logs.push_back(path);
    } else {
      throw InputError(path, 0, 0, "no such file or directory");
    }
  }
  std::map<std::string, std::string> by_stem;
  for (const std::string& log : logs) {
    const auto [it, added] = by_stem.emplace(fs::path(log).stem().string(), log);
    if (!added) {
      throw InputError(log, 0, 0,
                       "has the same name as " + it->second +
                           ": their outputs would overwrite each other (rename one)");
    }
  }
  return logs;
}

std::string BatchOutcomeName(BatchLogResult::Outcome outcome) {
  switch (outcome) {
    case BatchLogResult::Outcome::kEstimated:
      return "estimated";
    case BatchLogResult::Outcome::kUpToDate:
      return "up_to_date";
    case BatchLogResult::Outcome::kFailed:
      break;
  }
  return "failed";
}

bool BatchEstimationOptions::IsValid(std::string* error) const {
  if (output_dir.empty()) {
    *error = "output_dir: must name a directory";
    return false;
  }
  if (threads < 0) {
    *error = "threads: must be >= 0 (0 = one per hardware thread)";
    return false;
  }
  if (estimate.tune_only) {
    *error = "tune_only: a batch estimates";
    return false;
  }
  return estimate.IsValid(error);
}

std::vector<BatchLogResult> RunBatchEstimation(
    const std::vector<std::string>& logs, const BatchEstimationOptions& options,
    const std::function<void(const BatchLogResult&, int, int)>& on_log) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  std::error_code made;
  fs::create_directories(options.output_dir, made);
  if (!fs::is_directory(options.output_dir)) {
    throw std::runtime_error("cannot make the output directory " + options.output_dir);
  }
  const std::string signature = Signature(options);
  std::mutex lock;
  LogFileEstimationOptions job = options.estimate;
  job.progress = nullptr;
  if (options.estimate.configure) {
    job.configure = [&lock, configure = options.estimate.configure](EstimatorOptions* o) {
      std::lock_guard<std::mutex> hold(lock);
      configure(o);
    };
  }
  std::vector<BatchLogResult> results(logs.size());
  std::atomic<std::size_t> next{0};
  int done = 0;
  auto work = [&] {
    for (std::size_t i = next++; i < logs.size(); i = next++) {
      const OutputPaths out = OutputsOf(logs[i], options.output_dir);
      std::optional<BatchLogResult> kept;
      if (options.resume) kept = UpToDate(logs[i], out, signature);
      results[i] = kept ? *kept : Estimate(logs[i], job, out, signature);
      std::lock_guard<std::mutex> hold(lock);
      ++done;
      if (on_log) on_log(results[i], done, static_cast<int>(logs.size()));
    }
  };
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t workers = std::min<std::size_t>(
      logs.size(), options.threads > 0 ? static_cast<unsigned>(options.threads) : hardware);
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return results;
}

void WriteBatchSummary(const std::vector<BatchLogResult>& results, const std::string& csv_path,
                       const std::string& markdown_path) {
  std::string csv = internal::SummaryHeader() + "\n";
  for (const BatchLogResult& r : results) csv += internal::SummaryRow(r) + "\n";
  WriteText(csv_path, csv);
  WriteText(markdown_path, internal::SummaryMarkdown(results));
}

}  // namespace proxima
