// `proxima info`: what a log holds.
#include "proxima/datasets/log_info.h"

#include <cstdint>
#include <cstdio>

#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/read_flight_log.h"
#include "proxima/datasets/ulog.h"
#include "proxima/models/string_printf.h"

namespace proxima {
namespace {

// PX4's ver_sw_release: 0xMMmmppTT, TT 255 release, >= 192 rc, >= 128 beta,
// >= 64 alpha, else a development build.
std::string ReleaseText(double value) {
  const auto v = static_cast<std::uint32_t>(value);
  const unsigned type = v & 0xff;
  const char* kind = type == 255   ? ""
                     : type >= 192 ? " rc"
                     : type >= 128 ? " beta"
                     : type >= 64  ? " alpha"
                                   : " dev";
  return "v" + std::to_string(v >> 24) + "." + std::to_string((v >> 16) & 0xff) + "." +
         std::to_string((v >> 8) & 0xff) + kind;
}

std::string InfoText(const ULogFile& ulog, const char* key) {
  const auto it = ulog.info.find(key);
  if (it == ulog.info.end()) return "-";
  return it->second.is_number ? std::to_string(it->second.number) : it->second.text;
}

std::string ULogInfo(const std::string& path, const LogInfoOptions& args, const ULogFile& ulog) {
  std::string text;
  StringAppendF(&text, "proxima info: %s (ULog version %d)\n", path.c_str(), ulog.version);
  StringAppendF(&text, "  vehicle          %s on %s", InfoText(ulog, "sys_name").c_str(),
                InfoText(ulog, "ver_hw").c_str());
  if (const auto it = ulog.info.find("ver_sw_release"); it != ulog.info.end()) {
    StringAppendF(&text, ", PX4 %s", ReleaseText(it->second.number).c_str());
  }
  StringAppendF(&text, "\n  time             start %.3f s after boot, duration %.1f s\n",
                1e-6 * static_cast<double>(ulog.start_timestamp), ulog.Duration());
  int dropped_ms = 0;
  for (const auto& d : ulog.dropouts) dropped_ms += d.duration_ms;
  StringAppendF(&text, "  dropouts         %zu (%d ms in total); %d sync markers%s\n",
                ulog.dropouts.size(), dropped_ms, ulog.sync_messages,
                ulog.appended_offsets.empty() ? "" : "; has appended data");
  StringAppendF(&text,
                "  contents         %zu parameters (%zu changed in flight), %zu logged messages\n",
                ulog.parameters.size(), ulog.parameter_changes.size(), ulog.logged_strings.size());
  for (const ULogProblem& p : ulog.problems) {
    StringAppendF(&text, "  problem          byte %llu: %s\n",
                  static_cast<unsigned long long>(p.offset), p.what.c_str());
  }
  StringAppendF(&text, "  %-40s %8s %10s %9s\n", "topic (instance)", "fields", "samples",
                "rate Hz");
  std::size_t empty = 0;
  for (const ULogTopic& t : ulog.topics) {
    if (t.samples == 0 && !args.all_topics) {
      ++empty;
      continue;
    }
    const std::string name = t.name + " (" + std::to_string(t.multi_id) + ")";
    StringAppendF(&text, "  %-40s %8zu %10zu %9.1f\n", name.c_str(), t.fields.size(), t.samples,
                  t.Rate());
  }
  if (empty > 0)
    StringAppendF(&text, "  (%zu subscribed topics without data; --all lists them)\n", empty);
  StringAppendF(&text, "  key parameters  ");
  for (const char* name : {"THR_MDL_FAC", "MPC_THR_HOVER", "MPC_THR_MIN", "MPC_THR_MAX",
                           "MPC_USE_HTE", "BAT_N_CELLS", "MPC_Z_P", "MPC_Z_VEL_P_ACC"}) {
    if (const auto v = ulog.Parameter(name)) StringAppendF(&text, " %s=%g", name, *v);
  }
  StringAppendF(&text, "\n");
  if (args.messages) {
    for (const ULogLoggedString& s : ulog.logged_strings) {
      StringAppendF(&text, "  [%9.3f s] level %d: %s\n", 1e-6 * static_cast<double>(s.timestamp),
                    s.level, s.text.c_str());
    }
  }
  return text;
}

std::string CsvInfo(const std::string& path) {
  std::string text;
  CsvReadOptions read_options;
  read_options.throttle_may_replace_thrust = true;
  const FlightLog log = ReadCsvLog(path, read_options);
  const std::vector<double>& t = log.Column("t");
  const double duration = t.back() - t.front();
  StringAppendF(&text, "proxima info: %s (v1 CSV)\n", path.c_str());
  StringAppendF(&text, "  rows             %zu over %.2f s (%.1f Hz mean)\n", log.num_rows(),
                duration, duration > 0.0 ? (log.num_rows() - 1) / duration : 0.0);
  StringAppendF(&text, "  columns         ");
  for (const std::string& name : log.column_names()) StringAppendF(&text, " %s", name.c_str());
  StringAppendF(&text, "\n");
  for (const auto& [key, value] : log.metadata()) {
    StringAppendF(&text, "  %-16s %s\n", key.c_str(), value.c_str());
  }
  return text;
}

}  // namespace

std::string LogInfoReport(const std::string& path, const LogInfoOptions& options) {
  if (!IsULogFile(path)) return CsvInfo(path);
  ULogReadOptions read;
  read.decode_topics = std::vector<std::string>{};  // counts only
  return ULogInfo(path, options, ReadULog(path, read));
}

}  // namespace proxima
