#include "proxima/offline/batch_calibration.h"

#include <chrono>
#include <filesystem>
#include <mutex>

#include "batch_support.h"
#include "proxima/models/string_printf.h"
#include "proxima/offline/vehicle_file.h"

namespace proxima {
namespace {

// The parameters' columns: values, then their standard deviations.
std::string Header() {
  std::string header = "log,outcome,status";
  for (const char* kind : {"", "sigma_"}) {
    for (int i = 0; i < kNumCalibrationParameters; ++i) {
      header +=
          "," + std::string(kind) + CalibrationParameterName(static_cast<CalibrationParameter>(i));
    }
  }
  return header + ",reduced_chi_square,rms_position_m,vehicle_file,time_s,error";
}

std::string Signature(const BatchCalibrationOptions& o) {
  const LogFileCalibrationOptions& c = o.calibrate;
  std::string text = StringPrintf("mass %.17g, fit", c.vehicle.mass.value_or(0.0));
  for (const CalibrationParameter p : c.fit) text += " " + CalibrationParameterName(p);
  for (const auto& [p, v] : c.fixed) StringAppendF(&text, ", %d=%.17g", static_cast<int>(p), v);
  for (const auto& [p, v] : c.priors) {
    StringAppendF(&text, ", prior %d=%.17g,%.17g", static_cast<int>(p), v.first, v.second);
  }
  for (const auto& [p, v] : c.bounds) {
    StringAppendF(&text, ", bounds %d=%.17g,%.17g", static_cast<int>(p), v.first, v.second);
  }
  StringAppendF(&text,
                ", objective %s, algorithm %s, global %d, segment %.17g, shortcut %d, force %d",
                CalibrationObjectiveName(c.settings.objective).c_str(),
                CalibrationAlgorithmName(c.settings.algorithm).c_str(), c.settings.global_start,
                c.settings.segment_duration, c.hover_shortcut, o.force_write);
  return text + ", configuration " + internal::ConfigurationText(o.batch);
}

std::string Row(const BatchCalibrationResult& r) {
  std::string row = internal::CsvField(r.log) + "," + BatchOutcomeName(r.outcome) + "," +
                    internal::CsvField(r.status);
  for (const auto* array : {&r.values, &r.sigmas}) {
    for (const double v : *array) row += "," + StringPrintf("%.10g", v);
  }
  return row + "," + StringPrintf("%.6g", r.reduced_chi_square) + "," +
         StringPrintf("%.6g", r.rms_position_error) + "," + internal::CsvField(r.vehicle_file) +
         "," + StringPrintf("%.3f", r.seconds) + "," + internal::CsvField(r.error);
}

std::optional<BatchCalibrationResult> FromFields(const std::vector<std::string>& f) {
  constexpr std::size_t kFields = 3 + 2 * kNumCalibrationParameters + 5;
  if (f.size() != kFields) return std::nullopt;
  try {
    BatchCalibrationResult r;
    r.status = f[2];
    for (int i = 0; i < kNumCalibrationParameters; ++i) {
      r.values[i] = std::stod(f[3 + i]);
      r.sigmas[i] = std::stod(f[3 + kNumCalibrationParameters + i]);
    }
    std::size_t k = 3 + 2 * kNumCalibrationParameters;
    r.reduced_chi_square = std::stod(f[k++]);
    r.rms_position_error = std::stod(f[k++]);
    r.vehicle_file = f[k++];
    r.seconds = std::stod(f[k]);
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

BatchCalibrationResult Calibrate(const std::string& log, const BatchCalibrationOptions& options,
                                 const std::string& stem) {
  const auto start = std::chrono::steady_clock::now();
  const LogFileCalibration c = CalibrateLogFiles({log}, options.calibrate);
  BatchCalibrationResult r;
  r.status = CalibrationStatusName(c.result.status);
  r.values = c.result.values;
  r.sigmas = c.result.sigmas;
  r.reduced_chi_square = c.result.reduced_chi_square;
  r.rms_position_error = c.result.rms_position_error;
  const bool write = !c.ReasonNotToWrite(options.force_write);
  const std::string vehicle = stem + ".vehicle.yaml";
  std::filesystem::remove(vehicle);  // none from an earlier fit stays beside this report
  if (write) {
    internal::WriteWhole(vehicle, [&](const std::string& part) {
      WriteVehicleFile(part, c.Vehicle(), c.VehicleFileComments());
    });
    r.vehicle_file = vehicle;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  internal::WriteText(stem + ".report.txt", c.FullReport());
  return r;
}

}  // namespace

bool BatchCalibrationOptions::IsValid(std::string* error) const {
  if (!batch.IsValid(error)) return false;
  if (!calibrate.payloads.empty()) {
    *error = "payloads: each log is calibrated alone, without a payload";
    return false;
  }
  return true;
}

std::vector<BatchCalibrationResult> RunBatchCalibration(const std::vector<std::string>& logs,
                                                        const BatchCalibrationOptions& options,
                                                        const BatchProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  std::mutex lock;
  return internal::RunBatch<BatchCalibrationResult>(
      logs, options.batch,
      {Header(),
       Signature(options),
       {".report.txt"},
       Row,
       FromFields,
       [&](const std::string& log, const std::string& stem) {
         return Calibrate(log, options, stem);
       }},
      progress, &lock);
}

void WriteBatchCalibrationSummary(const std::vector<BatchCalibrationResult>& results,
                                  const std::string& csv_path, const std::string& markdown_path) {
  std::string md = "| log | outcome | status |";
  for (int i = 0; i < kNumCalibrationParameters; ++i) {
    md += " " + CalibrationParameterName(static_cast<CalibrationParameter>(i)) + " |";
  }
  md += " reduced chi-square | vehicle file | time [s] | error |\n|---|---|---|";
  for (int i = 0; i < kNumCalibrationParameters + 4; ++i) md += "---|";
  md += "\n";
  for (const BatchCalibrationResult& r : results) {
    StringAppendF(&md, "| %s | %s | %s |", internal::MarkdownCell(r.log).c_str(),
                  BatchOutcomeName(r.outcome).c_str(), r.status.c_str());
    for (int i = 0; i < kNumCalibrationParameters; ++i) {
      if (r.sigmas[i] > 0) {
        StringAppendF(&md, " %.5g +- %.2g |", r.values[i], r.sigmas[i]);
      } else {
        StringAppendF(&md, " %.5g |", r.values[i]);
      }
    }
    StringAppendF(&md, " %.3g | %s | %.2f | %s |\n", r.reduced_chi_square,
                  internal::MarkdownCell(r.vehicle_file).c_str(), r.seconds,
                  internal::MarkdownCell(r.error).c_str());
  }
  internal::WriteSummaryFiles<BatchCalibrationResult>(results, Header(), Row, md, csv_path,
                                                      markdown_path);
}

}  // namespace proxima
