// What every batch job shares: the workers, whole-file writes, the summary
// rows and the up-to-date check.
#ifndef PROXIMA_APPS_OFFLINE_SRC_BATCH_SUPPORT_H_
#define PROXIMA_APPS_OFFLINE_SRC_BATCH_SUPPORT_H_

#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "proxima/models/parallel_for.h"
#include "proxima/offline/batch.h"

namespace proxima::internal {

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

/// Makes the output directory; std::runtime_error if it cannot.
void MakeOutputDirectory(const std::string& dir);

/// What a batch does to each log, for RunBatch.
template <class Row>
struct BatchJob {
  std::string header;     ///< of its summary rows
  std::string signature;  ///< its options as text (a log is up to date only for these)
  /// Its outputs beside STEM.summary.csv, as suffixes of STEM (".report.txt").
  std::vector<std::string> outputs;
  /// A row as summary text, and one read back (nullopt: not of this job).
  std::function<std::string(const Row&)> to_text;
  std::function<std::optional<Row>(const std::vector<std::string>&)> from_fields;
  /// Runs on a log, writing its outputs to STEM + suffix.
  std::function<Row(const std::string& log, const std::string& stem)> run;
};

/// The batch loop: for each log, its up-to-date row when resuming, else the
/// job's (a row with its error when it throws) with its summary row written
/// last; then `progress` under `lock`. Rows in the order of `logs`.
template <class Row>
std::vector<Row> RunBatch(const std::vector<std::string>& logs, const BatchSettings& settings,
                          const BatchJob<Row>& job, const BatchProgress& progress,
                          std::mutex* lock) {
  MakeOutputDirectory(settings.output_dir);
  std::vector<Row> rows(logs.size());
  int done = 0;
  ParallelFor(logs.size(), settings.threads, [&](std::size_t i) {
    const std::string stem = OutputStem(logs[i], settings.output_dir);
    std::optional<Row> row;
    if (settings.resume) {
      std::vector<std::string> outputs;
      for (const std::string& suffix : job.outputs) outputs.push_back(stem + suffix);
      const auto fields =
          CurrentSummaryRow(logs[i], outputs, stem + ".summary.csv", job.header, job.signature);
      if (fields && fields->size() > 1 && (*fields)[1] == BatchOutcomeName(BatchOutcome::kDone)) {
        row = job.from_fields(*fields);
      }
      if (row) row->outcome = BatchOutcome::kUpToDate;
    }
    try {
      if (!row) {
        row = job.run(logs[i], stem);
        row->log = logs[i];
        row->outcome = BatchOutcome::kDone;
        WriteSummaryRow(stem + ".summary.csv", job.header, job.to_text(*row), job.signature);
      }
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

/// Writes the batch's summary.csv (the header, a row each) and summary.md
/// (a line of counts, then `table`, the markdown table).
template <class Row>
void WriteSummaryFiles(const std::vector<Row>& rows, const std::string& header,
                       const std::function<std::string(const Row&)>& to_text,
                       const std::string& table, const std::string& csv_path,
                       const std::string& markdown_path) {
  std::string csv = header + "\n";
  std::vector<BatchOutcome> outcomes;
  for (const Row& r : rows) {
    csv += to_text(r) + "\n";
    outcomes.push_back(r.outcome);
  }
  WriteText(csv_path, csv);
  WriteText(markdown_path, std::to_string(rows.size()) + " logs: " + BatchOutcomeCounts(outcomes) +
                               "\n\n" + table);
}

}  // namespace proxima::internal

#endif  // PROXIMA_APPS_OFFLINE_SRC_BATCH_SUPPORT_H_
