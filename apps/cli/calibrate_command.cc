#include "commands.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "calibrate_options.h"
#include "estimate_options.h"
#include "log_input.h"
#include "number_checks.h"
#include "proxima/calibration/calibration.h"
#include "proxima/offline/log_file_calibration.h"
#include "proxima/offline/vehicle_file.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct CalibrateArguments {
  std::vector<std::string> logs;
  std::string vehicle_file;
  double mass = 0.0;
  std::string output;
  std::string config;
  std::vector<double> payloads;
  CalibrateOptionArguments fit;
};

void RunCalibrate(const CalibrateArguments& args) {
  if (!args.payloads.empty() && args.payloads.size() != args.logs.size()) {
    throw CLI::ValidationError(
        "--payload", "give one payload per log (" + std::to_string(args.logs.size()) + ")");
  }
  std::vector<PreparedLog> loaded;
  for (const std::string& path : args.logs) {
    loaded.push_back(LoadLog({path, args.vehicle_file, args.mass}, /*need_thrust=*/false));
    for (const std::string& note : loaded.back().notes)
      std::fprintf(stderr, "  %s\n", note.c_str());
  }
  LogFileCalibrationOptions o = CalibrationJobOptions(args.fit);
  if (!loaded.front().mass &&
      std::find(o.fit.begin(), o.fit.end(), CalibrationParameter::kMass) == o.fit.end()) {
    throw CLI::ValidationError(
        "--mass",
        "the vehicle mass is unknown: give --mass KG, --vehicle FILE.yaml or a "
        "'# mass_kg:' line, or fit it (--fit mass) with a prior or a second log "
        "with a known --payload");
  }
  o.payloads = args.payloads;
  LogFileCalibration c;
  try {
    c = CalibratePreparedLogs(loaded, args.logs, o);
  } catch (const OptionError& e) {
    throw AsOptionError(e);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("calibrate", e.what());
  }
  std::fputs(c.FullReport().c_str(), stdout);
  if (const auto why = c.ReasonNotToWrite(args.fit.force_write)) {
    const bool poor = c.result.status == CalibrationStatus::kPoorFit;
    throw std::runtime_error(*why + (poor ? " (--force-write writes it anyway)" : ""));
  }
  WriteVehicleFile(args.output, c.Vehicle(), c.VehicleFileComments());
  std::printf("  vehicle file   %s (proxima estimate --vehicle, proxima simulate --vehicle)\n",
              args.output.c_str());
}

}  // namespace

Command AddCalibrateCommand(CLI::App* app) {
  CLI::App* sub =
      app->add_subcommand("calibrate", "Fit mass and thrust parameters to logged flights (NLopt)");
  auto args = std::make_shared<CalibrateArguments>();
  AddConfigOption(sub, &args->config);
  sub->add_option("logs", args->logs, "Flight logs (v1 CSV or PX4 ULog) with throttle")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Vehicle YAML to write")->required();
  sub->add_option("--vehicle", args->vehicle_file,
                  "Starting vehicle YAML (mass, geometry, a first thrust model)")
      ->check(CLI::ExistingFile);
  sub->add_option("--mass", args->mass, "Known vehicle mass [kg]")->check(kPositive);
  sub->add_option("--payload", args->payloads,
                  "Payload each log carried on top of the mass, one per log [kg]")
      ->delimiter(',');
  AddCalibrateOptions(sub, &args->fit);
  return {sub, [sub, args] {
            ApplyYamlConfig(sub, args->config);
            RunCalibrate(*args);
          }};
}

}  // namespace proxima::cli
