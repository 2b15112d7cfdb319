// What every batch job shares: the workers, whole-file writes, the summary
// rows and the up-to-date check.
#ifndef PROXIMA_APPS_OFFLINE_SRC_BATCH_SUPPORT_H_
#define PROXIMA_APPS_OFFLINE_SRC_BATCH_SUPPORT_H_

#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "proxima/offline/batch.h"

namespace proxima::internal {

/// Calls work(i) for i in [0, count) on `threads` workers (0: one per
/// hardware thread).
void ForEachInParallel(std::size_t count, int threads,
                       const std::function<void(std::size_t)>& work);

/// Writes through a temporary file renamed at the end, so a file under its
/// final name is whole.
void WriteWhole(const std::string& path, const std::function<void(const std::string&)>& write);
void WriteText(const std::string& path, const std::string& text);

/// DIR/STEM of a log's outputs.
std::string OutputStem(const std::string& log, const std::string& dir);

/// A CSV field, quoted when it must be; a line split back into fields.
std::string CsvField(const std::string& text);
std::vector<std::string> SplitCsvLine(const std::string& line);
/// A markdown table cell (pipes escaped, one line).
std::string MarkdownCell(const std::string& text);

/// A log's summary file: `header`, its row, and the options beside it.
void WriteSummaryRow(const std::string& path, const std::string& header, const std::string& row,
                     const std::string& signature);
/// The row's fields when the summary and `outputs` are complete, newer
/// than the log and made with `signature`; else nullopt (run it again).
std::optional<std::vector<std::string>> CurrentSummaryRow(const std::string& log,
                                                          const std::vector<std::string>& outputs,
                                                          const std::string& summary,
                                                          const std::string& header,
                                                          const std::string& signature);

/// The contents of the settings' configuration files, one after the other.
std::string ConfigurationText(const BatchSettings& settings);

/// "N done, N up to date, N failed".
std::string OutcomeCounts(const std::vector<BatchOutcome>& outcomes);

/// Makes the output directory; std::runtime_error if it cannot.
void MakeOutputDirectory(const std::string& dir);

/// The batch loop: for each log, `kept` (the up-to-date row, if resuming)
/// or `run` (a row with its error when it throws), then `progress`. Rows in
/// the order of `logs`.
template <class Row>
std::vector<Row> RunBatch(const std::vector<std::string>& logs, const BatchSettings& settings,
                          const std::function<std::optional<Row>(const std::string&)>& kept,
                          const std::function<Row(const std::string&)>& run,
                          const BatchProgress& progress, std::mutex* lock) {
  MakeOutputDirectory(settings.output_dir);
  std::vector<Row> rows(logs.size());
  int done = 0;
  ForEachInParallel(logs.size(), settings.threads, [&](std::size_t i) {
    std::optional<Row> row;
    if (settings.resume) row = kept(logs[i]);
    try {
      if (!row) row = run(logs[i]);
    } catch (const std::exception& error) {
      row = Row{};
      row->outcome = BatchOutcome::kFailed;
      row->error = error.what();
    }
    rows[i] = *row;
    rows[i].log = logs[i];
    std::lock_guard<std::mutex> hold(*lock);
    ++done;
    if (progress) {
      progress(logs[i], rows[i].outcome, rows[i].error, done, static_cast<int>(logs.size()));
    }
  });
  return rows;
}

}  // namespace proxima::internal

#endif  // PROXIMA_APPS_OFFLINE_SRC_BATCH_SUPPORT_H_
