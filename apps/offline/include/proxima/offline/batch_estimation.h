#ifndef PROXIMA_OFFLINE_BATCH_ESTIMATION_H_
#define PROXIMA_OFFLINE_BATCH_ESTIMATION_H_

#include <string>
#include <vector>

#include "proxima/offline/batch.h"
#include "proxima/offline/log_file_estimation.h"

namespace proxima {

struct BatchEstimationOptions {
  /// Each log's job; `configure` is called under a lock (it may read a
  /// shared config), `progress` is not used (the batch reports per log).
  LogFileEstimationOptions estimate;
  /// Per log: STEM.estimate.csv (the table), STEM.report.txt (FullReport),
  /// STEM.summary.csv (its row).
  BatchSettings batch;

  bool IsValid(std::string* error) const;
};

/// One log of a batch estimate: its summary row.
struct BatchLogResult {
  std::string log;
  BatchOutcome outcome = BatchOutcome::kFailed;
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

/// Estimates every log on the batch's workers (EstimateLogFile), writing
/// each one's outputs as it finishes; a log that fails is recorded with its
/// error and the others go on. Rows in the order of `logs`. Throws
/// std::invalid_argument for invalid options and std::runtime_error if the
/// output directory cannot be made.
std::vector<BatchLogResult> RunBatchEstimation(const std::vector<std::string>& logs,
                                               const BatchEstimationOptions& options,
                                               const BatchProgress& progress = {});

/// The summary table: CSV (one row per log) and markdown, after the counts.
/// Throws std::runtime_error naming a file it cannot write.
void WriteBatchSummary(const std::vector<BatchLogResult>& results, const std::string& csv_path,
                       const std::string& markdown_path);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_BATCH_ESTIMATION_H_
