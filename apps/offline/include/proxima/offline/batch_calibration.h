#ifndef PROXIMA_OFFLINE_BATCH_CALIBRATION_H_
#define PROXIMA_OFFLINE_BATCH_CALIBRATION_H_

#include <string>
#include <vector>

#include "proxima/offline/batch.h"
#include "proxima/offline/log_file_calibration.h"

namespace proxima {

/// Each log calibrated on its own (a fleet: one vehicle per log).
struct BatchCalibrationOptions {
  LogFileCalibrationOptions calibrate;
  /// Per log: STEM.vehicle.yaml (a usable fit), STEM.report.txt
  /// (FullReport), STEM.summary.csv (its row).
  BatchSettings batch;
  bool force_write = false;  ///< write the vehicle file of a poor fit too

  bool IsValid(std::string* error) const;
};

/// One log of a batch calibration: its summary row.
struct BatchCalibrationResult {
  std::string log;
  BatchOutcome outcome = BatchOutcome::kFailed;
  std::string status;  ///< CalibrationStatusName
  std::array<double, kNumCalibrationParameters> values{}, sigmas{};
  double reduced_chi_square = 0.0;
  double rms_position_error = 0.0;  ///< [m]
  std::string vehicle_file;         ///< written, or empty
  double seconds = 0.0;
  std::string error;
};

/// Calibrates every log on the batch's workers (CalibrateLogFiles of that
/// log alone); a fit the data cannot support is its status, a log that
/// throws is recorded with its error; the others go on. Throws as
/// RunBatchEstimation.
std::vector<BatchCalibrationResult> RunBatchCalibration(const std::vector<std::string>& logs,
                                                        const BatchCalibrationOptions& options,
                                                        const BatchProgress& progress = {});

/// The summary table as CSV and markdown.
void WriteBatchCalibrationSummary(const std::vector<BatchCalibrationResult>& results,
                                  const std::string& csv_path, const std::string& markdown_path);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_BATCH_CALIBRATION_H_
