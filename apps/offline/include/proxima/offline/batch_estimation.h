#ifndef PROXIMA_OFFLINE_BATCH_ESTIMATION_H_
#define PROXIMA_OFFLINE_BATCH_ESTIMATION_H_

#include <functional>
#include <string>
#include <vector>

#include "proxima/offline/log_file_estimation.h"

namespace proxima {

/// The logs named by paths: a file as it is, a directory's *.csv and *.ulg
/// files (not recursive), sorted. Throws InputError for a path that does
/// not exist, a directory without logs, or two logs with the same stem
/// (their outputs would collide).
std::vector<std::string> FindLogs(const std::vector<std::string>& paths);

struct BatchEstimationOptions {
  /// Each log's job; `configure` is called under a lock (it may read a
  /// shared config), `progress` is not used (the batch reports per log).
  LogFileEstimationOptions estimate;
  /// What `configure` does, as text (e.g. the config file's contents): with
  /// the other options, what a log's outputs must have been made with to be
  /// up to date.
  std::string configuration;
  /// Where each log's outputs go: STEM.estimate.csv (the table),
  /// STEM.report.txt (FullReport) and STEM.summary.csv (its summary row,
  /// written last: the mark that the log is complete, with the options it
  /// was made with in STEM.summary.csv.options).
  std::string output_dir;
  int threads = 0;  ///< workers; 0: one per hardware thread
  /// Skip a log whose outputs are complete and newer than the log.
  bool resume = true;

  bool IsValid(std::string* error) const;
};

/// One log of a batch: its summary row.
struct BatchLogResult {
  enum class Outcome { kEstimated, kUpToDate, kFailed };
  std::string log;
  Outcome outcome = Outcome::kFailed;
  std::size_t rows = 0;
  int steps = 0;
  double rate = 0.0;           ///< estimator updates [Hz]
  double position_rate = 0.0;  ///< [Hz]
  std::string tuning;          ///< its status, or "none"
  std::string force_model;
  int solver_failures = 0;
  int resets = 0;
  bool has_truth = false;
  double rms_error[3] = {0.0, 0.0, 0.0};  ///< [N], where the log has truth
  double seconds = 0.0;                   ///< wall time of its job
  std::string error;                      ///< why it failed
};
/// "estimated", "up_to_date", "failed".
std::string BatchOutcomeName(BatchLogResult::Outcome outcome);

/// Estimates every log on options.threads workers (EstimateLogFile), writing
/// each one's outputs as it finishes; a log that fails is recorded with its
/// error and the others go on. `on_log` is called after each log, from one
/// thread at a time, with the count done. Results are in the order of
/// `logs`. Throws std::invalid_argument for invalid options and
/// std::runtime_error if the output directory cannot be made.
std::vector<BatchLogResult> RunBatchEstimation(
    const std::vector<std::string>& logs, const BatchEstimationOptions& options,
    const std::function<void(const BatchLogResult&, int done, int total)>& on_log = {});

/// The summary table: CSV (one row per log) and markdown, with the counts.
/// Throws std::runtime_error naming a file it cannot write.
void WriteBatchSummary(const std::vector<BatchLogResult>& results, const std::string& csv_path,
                       const std::string& markdown_path);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_BATCH_ESTIMATION_H_
