#ifndef PROXIMA_OFFLINE_BATCH_H_
#define PROXIMA_OFFLINE_BATCH_H_

#include <functional>
#include <string>
#include <vector>

namespace proxima {

/// The logs named by paths: a file as it is, a directory's *.csv and *.ulg
/// files (not recursive), sorted. Throws InputError for a path that does
/// not exist, a directory without logs, or two logs with the same stem
/// (their outputs would collide).
std::vector<std::string> FindLogs(const std::vector<std::string>& paths);

/// How one log of a batch went.
enum class BatchOutcome {
  kDone,      ///< the job ran and its outputs were written
  kUpToDate,  ///< its outputs were complete, newer and of these options: skipped
  kFailed,    ///< the job threw: the error is in the row, the batch went on
};
/// "done", "up_to_date", "failed".
std::string BatchOutcomeName(BatchOutcome outcome);
/// "N done, N up to date, N failed".
std::string BatchOutcomeCounts(const std::vector<BatchOutcome>& outcomes);

/// Where and how a batch runs, whatever its job.
struct BatchSettings {
  /// Each log's outputs go here as STEM.* (its summary row STEM.summary.csv
  /// written last, the mark that the log is complete, with the options it
  /// was made with in STEM.summary.csv.options), then the batch's
  /// summary.csv and summary.md.
  std::string output_dir;
  int threads = 0;  ///< workers; 0: one per hardware thread
  /// Skip a log whose outputs are complete, newer than the log and made with
  /// the same options.
  bool resume = true;
  /// Files the job's options come from (a config, a vehicle file): their
  /// contents are part of the options a log's outputs must have been made
  /// with.
  std::vector<std::string> configuration_files;

  bool IsValid(std::string* error) const;
};

/// Called after each log, from one thread at a time: the log, how it went,
/// its error if it failed, and the count done.
using BatchProgress = std::function<void(const std::string& log, BatchOutcome outcome,
                                         const std::string& error, int done, int total)>;

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_BATCH_H_
