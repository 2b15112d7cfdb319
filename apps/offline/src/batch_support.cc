#include "batch_support.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "proxima/datasets/input_error.h"
#include "proxima/models/string_printf.h"

namespace proxima {

namespace fs = std::filesystem;

std::vector<std::string> FindLogs(const std::vector<std::string>& paths) {
  std::vector<std::string> logs;
  for (const std::string& path : paths) {
    std::error_code error;
    if (fs::is_directory(path, error)) {
      std::vector<std::string> found;
      for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
        const std::string ext = entry.path().extension().string();
        if (entry.is_regular_file() && (ext == ".csv" || ext == ".ulg")) {
          found.push_back(entry.path());
        }
      }
      if (found.empty()) throw InputError(path, 0, 0, "a directory without *.csv or *.ulg logs");
      std::sort(found.begin(), found.end());
      logs.insert(logs.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(path, error)) {
      logs.push_back(path);
    } else {
      throw InputError(path, 0, 0, "no such file or directory");
    }
  }
  std::map<std::string, std::string> by_stem;
  for (const std::string& log : logs) {
    const auto [it, added] = by_stem.emplace(fs::path(log).stem().string(), log);
    if (!added) {
      throw InputError(log, 0, 0,
                       "has the same name as " + it->second +
                           ": their outputs would overwrite each other (rename one)");
    }
  }
  return logs;
}

std::string BatchOutcomeName(BatchOutcome outcome) {
  switch (outcome) {
    case BatchOutcome::kDone:
      return "done";
    case BatchOutcome::kUpToDate:
      return "up_to_date";
    case BatchOutcome::kFailed:
      break;
  }
  return "failed";
}

std::string BatchOutcomeCounts(const std::vector<BatchOutcome>& outcomes) {
  int counts[3] = {0, 0, 0};
  for (const BatchOutcome o : outcomes) ++counts[static_cast<int>(o)];
  return StringPrintf("%d done, %d up to date, %d failed", counts[0], counts[1], counts[2]);
}

bool BatchSettings::IsValid(std::string* error) const {
  if (output_dir.empty()) {
    *error = "output_dir: must name a directory";
    return false;
  }
  if (threads < 0) {
    *error = "threads: must be >= 0 (0 = one per hardware thread)";
    return false;
  }
  return true;
}

namespace internal {

void WriteWhole(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string part = path + ".part";
  write(part);
  fs::rename(part, path);
}

void WriteText(const std::string& path, const std::string& text) {
  WriteWhole(path, [&](const std::string& part) {
    std::ofstream out(part);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + part);
  });
}

void MakeOutputDirectory(const std::string& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (!fs::is_directory(dir)) throw std::runtime_error("cannot make the output directory " + dir);
}

std::string OutputStem(const std::string& log, const std::string& dir) {
  return (fs::path(dir) / fs::path(log).stem()).string();
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? "\"\"" : std::string(1, c);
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

std::string MarkdownCell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? "\\|" : c == '\n' ? " " : std::string(1, c);
  return out;
}

void WriteSummaryRow(const std::string& path, const std::string& header, const std::string& row,
                     const std::string& signature) {
  WriteText(path + ".options", signature + "\n");
  WriteText(path, header + "\n" + row + "\n");  // last: the mark of a complete log
}

std::optional<std::vector<std::string>> CurrentSummaryRow(const std::string& log,
                                                          const std::vector<std::string>& outputs,
                                                          const std::string& summary,
                                                          const std::string& header,
                                                          const std::string& signature) {
  std::error_code error;
  const auto log_time = fs::last_write_time(log, error);
  if (error) return std::nullopt;
  std::vector<std::string> files = outputs;
  files.push_back(summary);
  for (const std::string& path : files) {
    const auto time = fs::last_write_time(path, error);
    if (error || time < log_time) return std::nullopt;
  }
  std::ifstream options(summary + ".options");
  std::string written;
  if (!std::getline(options, written) || written != signature) return std::nullopt;
  std::ifstream in(summary);
  std::string first, line;
  if (!std::getline(in, first) || first != header || !std::getline(in, line)) return std::nullopt;
  return SplitCsvLine(line);
}

std::string ConfigurationText(const BatchSettings& settings) {
  std::string text;
  for (const std::string& path : settings.configuration_files) {
    std::ifstream in(path);
    text += path + ":\n" +
            std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return text;
}

}  // namespace internal
}  // namespace proxima
