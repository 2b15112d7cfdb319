// The batch's summary rows: one CSV row per log (also each log's own
// STEM.summary.csv, read back when a batch resumes) and the markdown table.
#include "batch_summary.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "proxima/models/string_printf.h"

namespace proxima::internal {
namespace {

const char* const kHeader =
    "log,outcome,rows,steps,rate_hz,position_hz,tuning,force_model,solver_failures,resets,"
    "rms_fx,rms_fy,rms_fz,time_s,error";
constexpr int kFields = 15;

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string Quoted(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    out += c == '"' ? "\"\"" : std::string(1, c);
  }
  return out + "\"";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::string Rms(const BatchLogResult& r, int axis) {
  return r.has_truth ? StringPrintf("%.6g", r.rms_error[axis]) : "";
}

BatchLogResult::Outcome ParseOutcome(const std::string& name) {
  for (const auto outcome :
       {BatchLogResult::Outcome::kEstimated, BatchLogResult::Outcome::kUpToDate,
        BatchLogResult::Outcome::kFailed}) {
    if (BatchOutcomeName(outcome) == name) return outcome;
  }
  throw std::invalid_argument("unknown outcome '" + name + "'");
}

}  // namespace

std::string SummaryHeader() { return kHeader; }

std::string SummaryRow(const BatchLogResult& r) {
  return Quoted(r.log) + "," + BatchOutcomeName(r.outcome) + "," + std::to_string(r.rows) + "," +
         std::to_string(r.steps) + "," + StringPrintf("%.2f", r.rate) + "," +
         StringPrintf("%.2f", r.position_rate) + "," + r.tuning + "," + r.force_model + "," +
         std::to_string(r.solver_failures) + "," + std::to_string(r.resets) + "," + Rms(r, 0) +
         "," + Rms(r, 1) + "," + Rms(r, 2) + "," + StringPrintf("%.3f", r.seconds) + "," +
         Quoted(r.error);
}

std::optional<BatchLogResult> ReadSummaryRow(const std::string& path) {
  std::ifstream in(path);
  std::string header, line;
  if (!std::getline(in, header) || header != kHeader || !std::getline(in, line)) {
    return std::nullopt;
  }
  const std::vector<std::string> f = SplitCsvLine(line);
  if (f.size() != kFields) return std::nullopt;
  try {
    BatchLogResult r;
    r.log = f[0];
    r.outcome = ParseOutcome(f[1]);
    r.rows = std::stoul(f[2]);
    r.steps = std::stoi(f[3]);
    r.rate = std::stod(f[4]);
    r.position_rate = std::stod(f[5]);
    r.tuning = f[6];
    r.force_model = f[7];
    r.solver_failures = std::stoi(f[8]);
    r.resets = std::stoi(f[9]);
    r.has_truth = !f[10].empty();
    for (int i = 0; i < 3 && r.has_truth; ++i) r.rms_error[i] = std::stod(f[10 + i]);
    r.seconds = std::stod(f[13]);
    r.error = f[14];
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // an unfinished or foreign file: estimate again
  }
}

std::string SummaryMarkdown(const std::vector<BatchLogResult>& results) {
  int counts[3] = {0, 0, 0};
  for (const BatchLogResult& r : results) ++counts[static_cast<int>(r.outcome)];
  std::string text = StringPrintf(
      "%zu logs: %d estimated, %d up to date, %d failed\n\n"
      "| log | outcome | rows | steps | rate [Hz] | position [Hz] | tuning | force model | "
      "solver failures | RMS fx, fy, fz [N] | time [s] | error |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      results.size(), counts[0], counts[1], counts[2]);
  auto cell = [](std::string s) {
    std::string out;
    for (const char c : s) out += c == '|' ? "\\|" : c == '\n' ? " " : std::string(1, c);
    return out;
  };
  for (const BatchLogResult& r : results) {
    const std::string rms = r.has_truth ? StringPrintf("%.4f, %.4f, %.4f", r.rms_error[0],
                                                       r.rms_error[1], r.rms_error[2])
                                        : "-";
    StringAppendF(&text, "| %s | %s | %zu | %d | %.1f | %.1f | %s | %s | %d | %s | %.2f | %s |\n",
                  cell(r.log).c_str(), BatchOutcomeName(r.outcome).c_str(), r.rows, r.steps, r.rate,
                  r.position_rate, r.tuning.c_str(), r.force_model.c_str(), r.solver_failures,
                  rms.c_str(), r.seconds, cell(r.error).c_str());
  }
  return text;
}

}  // namespace proxima::internal
