#ifndef PROXIMA_APPS_OFFLINE_SRC_BATCH_SUMMARY_H_
#define PROXIMA_APPS_OFFLINE_SRC_BATCH_SUMMARY_H_

#include <optional>
#include <string>
#include <vector>

#include "proxima/offline/batch_estimation.h"

namespace proxima::internal {

/// The summary CSV's header line and one log's row (no line break).
std::string SummaryHeader();
std::string SummaryRow(const BatchLogResult& result);
/// A log's STEM.summary.csv read back; nullopt when it is missing,
/// unfinished or not one (the log is then estimated again).
std::optional<BatchLogResult> ReadSummaryRow(const std::string& path);
/// The markdown table of a batch, after a line of counts.
std::string SummaryMarkdown(const std::vector<BatchLogResult>& results);

}  // namespace proxima::internal

#endif  // PROXIMA_APPS_OFFLINE_SRC_BATCH_SUMMARY_H_
