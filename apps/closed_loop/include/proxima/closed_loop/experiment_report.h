#ifndef PROXIMA_CLOSED_LOOP_EXPERIMENT_REPORT_H_
#define PROXIMA_CLOSED_LOOP_EXPERIMENT_REPORT_H_

#include <functional>
#include <string>

#include "proxima/closed_loop/ceiling_experiment.h"

namespace proxima {

/// Where a run's log goes, relative to the output folder: logs/STEM.csv.
std::string ExperimentLogName(const ExperimentRunKey& key);

/// Every run, one row each (references included), with its log's file name.
void WriteExperimentRunsCsv(const CeilingExperimentResult& result, const std::string& path);

/// The statistics per (variant, controller, distance).
void WriteExperimentAggregatesCsv(const CeilingExperimentResult& result,
                                  const VehicleParameters& vehicle, const std::string& path);

/// The summary as Markdown: the aggregate table and the paper's claims
/// against what the baseline measured. Printed and written as summary.md.
std::string ExperimentSummaryMarkdown(const CeilingExperimentOptions& options,
                                      const CeilingExperimentResult& result);

/// Writes that summary under a "# Ceiling experiment" title.
void WriteExperimentSummary(const std::string& markdown, const std::string& path);

/// Flies the sweep (RunCeilingExperiment) and writes into `output_dir`
/// every flight's log as it lands (ExperimentLogName), then runs.csv,
/// aggregates.csv and summary.md (ExperimentSummaryMarkdown, returned in
/// *summary when given). `progress(done, total, stem)` after each flight.
/// Throws as RunCeilingExperiment, and std::runtime_error for a file it
/// cannot write.
CeilingExperimentResult RunCeilingExperimentInto(
    const CeilingExperimentOptions& options, const std::string& output_dir,
    const std::function<void(int done, int total, const std::string& stem)>& progress = {},
    std::string* summary = nullptr);

}  // namespace proxima

#endif  // PROXIMA_CLOSED_LOOP_EXPERIMENT_REPORT_H_
