#include "log_commands.h"

#include <cstdio>
#include <memory>
#include <string>

#include "log_input.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/read_flight_log.h"
#include "proxima/datasets/ulog.h"

namespace proxima::cli {
namespace {

struct InfoArguments {
  std::string path;
  bool all_topics = false;
  bool messages = false;
};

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

void PrintULogInfo(const InfoArguments& args, const ULogFile& ulog) {
  std::printf("proxima info: %s (ULog version %d)\n", args.path.c_str(), ulog.version);
  std::printf("  vehicle          %s on %s", InfoText(ulog, "sys_name").c_str(),
              InfoText(ulog, "ver_hw").c_str());
  if (const auto it = ulog.info.find("ver_sw_release"); it != ulog.info.end()) {
    std::printf(", PX4 %s", ReleaseText(it->second.number).c_str());
  }
  std::printf("\n  time             start %.3f s after boot, duration %.1f s\n",
              1e-6 * static_cast<double>(ulog.start_timestamp), ulog.Duration());
  int dropped_ms = 0;
  for (const auto& d : ulog.dropouts) dropped_ms += d.duration_ms;
  std::printf("  dropouts         %zu (%d ms in total); %d sync markers%s\n", ulog.dropouts.size(),
              dropped_ms, ulog.sync_messages,
              ulog.appended_offsets.empty() ? "" : "; has appended data");
  std::printf("  contents         %zu parameters (%zu changed in flight), %zu logged messages\n",
              ulog.parameters.size(), ulog.parameter_changes.size(), ulog.logged_strings.size());
  for (const ULogProblem& p : ulog.problems) {
    std::printf("  problem          byte %llu: %s\n", static_cast<unsigned long long>(p.offset),
                p.what.c_str());
  }
  std::printf("  %-40s %8s %10s %9s\n", "topic (instance)", "fields", "samples", "rate Hz");
  std::size_t empty = 0;
  for (const ULogTopic& t : ulog.topics) {
    if (t.samples == 0 && !args.all_topics) {
      ++empty;
      continue;
    }
    const std::string name = t.name + " (" + std::to_string(t.multi_id) + ")";
    std::printf("  %-40s %8zu %10zu %9.1f\n", name.c_str(), t.fields.size(), t.samples, t.Rate());
  }
  if (empty > 0) std::printf("  (%zu subscribed topics without data; --all lists them)\n", empty);
  std::printf("  key parameters  ");
  for (const char* name : {"THR_MDL_FAC", "MPC_THR_HOVER", "MPC_THR_MIN", "MPC_THR_MAX",
                           "MPC_USE_HTE", "BAT_N_CELLS", "MPC_Z_P", "MPC_Z_VEL_P_ACC"}) {
    if (const auto v = ulog.Parameter(name)) std::printf(" %s=%g", name, *v);
  }
  std::printf("\n");
  if (args.messages) {
    for (const ULogLoggedString& s : ulog.logged_strings) {
      std::printf("  [%9.3f s] level %d: %s\n", 1e-6 * static_cast<double>(s.timestamp), s.level,
                  s.text.c_str());
    }
  }
}

void PrintCsvInfo(const InfoArguments& args) {
  CsvReadOptions read_options;
  read_options.throttle_may_replace_thrust = true;
  const FlightLog log = ReadCsvLog(args.path, read_options);
  const std::vector<double>& t = log.Column("t");
  const double duration = t.back() - t.front();
  std::printf("proxima info: %s (v1 CSV)\n", args.path.c_str());
  std::printf("  rows             %zu over %.2f s (%.1f Hz mean)\n", log.num_rows(), duration,
              duration > 0.0 ? (log.num_rows() - 1) / duration : 0.0);
  std::printf("  columns         ");
  for (const std::string& name : log.column_names()) std::printf(" %s", name.c_str());
  std::printf("\n");
  for (const auto& [key, value] : log.metadata()) {
    std::printf("  %-16s %s\n", key.c_str(), value.c_str());
  }
}

void RunInfo(const InfoArguments& args) {
  if (IsULogFile(args.path)) {
    ULogReadOptions read;
    read.decode_topics = std::vector<std::string>{};  // counts only
    PrintULogInfo(args, ReadULog(args.path, read));
  } else {
    PrintCsvInfo(args);
  }
}

struct ConvertArguments {
  LogInputArguments input;
  std::string output;
};

void RunConvert(const ConvertArguments& args) {
  PreparedLog loaded = LoadLog(args.input, /*need_thrust=*/false);
  if (loaded.mass) loaded.log.SetMetadata("mass_kg", std::to_string(*loaded.mass));
  WriteCsvLog(loaded.log, args.output);
  std::printf("proxima convert: %s -> %s (%zu rows, %zu columns)\n", args.input.path.c_str(),
              args.output.c_str(), loaded.log.num_rows(), loaded.log.column_names().size());
  for (const std::string& note : loaded.notes) std::printf("  %s\n", note.c_str());
  if (!loaded.log.HasColumn("thrust")) {
    std::printf(
        "  no thrust column: throttle only (give --vehicle with a thrust model, "
        "or --mass to use the log's hover throttle)\n");
  }
}

}  // namespace

Command AddInfoCommand(CLI::App* app) {
  CLI::App* sub = app->add_subcommand(
      "info", "What a log holds: topics, rates, parameters (PX4 ULog) or columns (CSV)");
  auto args = std::make_shared<InfoArguments>();
  sub->add_option("log", args->path, "PX4 ULog or v1 CSV")->required()->check(CLI::ExistingFile);
  sub->add_flag("--all", args->all_topics, "Also list subscribed topics without data");
  sub->add_flag("--messages", args->messages, "Print the logged text messages");
  return {sub, [args] { RunInfo(*args); }};
}

Command AddConvertCommand(CLI::App* app) {
  CLI::App* sub =
      app->add_subcommand("convert", "Convert a PX4 ULog (or a v1 CSV) to a v1 CSV flight log");
  auto args = std::make_shared<ConvertArguments>();
  sub->add_option("log", args->input.path, "PX4 ULog (.ulg) or v1 CSV")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "v1 CSV to write")->required();
  AddVehicleOptions(sub, &args->input);
  return {sub, [args] { RunConvert(*args); }};
}

}  // namespace proxima::cli
