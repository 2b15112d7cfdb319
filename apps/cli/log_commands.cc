#include "commands.h"

#include <cstdio>
#include <memory>
#include <string>

#include "log_input.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/log_info.h"

namespace proxima::cli {
namespace {

struct InfoArguments {
  std::string path;
  bool all_topics = false;
  bool messages = false;
};

void RunInfo(const InfoArguments& args) {
  LogInfoOptions o;
  o.all_topics = args.all_topics;
  o.messages = args.messages;
  std::fputs(LogInfoReport(args.path, o).c_str(), stdout);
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
