#include "log_input.h"

#include <cmath>
#include <fstream>

#include "input_error.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/flight_log_schema.h"
#include "proxima/datasets/ulog.h"
#include "proxima/datasets/ulog_flight_log.h"
#include "proxima/models/constants.h"
#include "text_format.h"
#include "vehicle_file.h"

namespace proxima::cli {
namespace {

FlightLog ReadULogWithNotes(const std::string& path, std::vector<std::string>* notes) {
  ULogReadOptions read;
  read.decode_topics = ULogTopicsForFlightLog();
  const ULogFile ulog = ReadULog(path, read);
  for (const ULogProblem& problem : ulog.problems) {
    notes->push_back("warning: " + path + ": byte " + std::to_string(problem.offset) + ": " +
                     problem.what);
  }
  ULogConversionSummary summary;
  FlightLog log = ULogToFlightLog(ulog, path, {}, &summary);
  notes->push_back("ULog: " + std::to_string(summary.rows) +
                   " rows at vehicle_local_position, throttle from " + summary.thrust_source +
                   (summary.battery_source.empty() ? ", no battery data"
                                                   : ", battery from " + summary.battery_source));
  if (summary.dropped_stale + summary.dropped_time + summary.dropped_non_finite > 0) {
    notes->push_back("ULog: dropped " + std::to_string(summary.dropped_stale) +
                     " rows without a fresh attitude or throttle, " +
                     std::to_string(summary.dropped_time) + " with non-increasing time, " +
                     std::to_string(summary.dropped_non_finite) + " with NaN position");
  }
  if (summary.rows_position_invalid > 0) {
    notes->push_back("warning: PX4 flagged the position estimate invalid in " +
                     std::to_string(summary.rows_position_invalid) + " of " +
                     std::to_string(summary.rows) +
                     " rows (columns xy_valid, z_valid, v_xy_valid, v_z_valid)");
  }
  return log;
}

void AddThrust(const ThrustModel& model, FlightLog* log) {
  const std::vector<double>& throttle = log->Column("throttle");
  const std::vector<double>* voltage = log->HasColumn("voltage") ? &log->Column("voltage") : nullptr;
  std::vector<double> thrust(throttle.size());
  for (std::size_t r = 0; r < throttle.size(); ++r) {
    const double v = voltage ? (*voltage)[r] : 0.0;
    thrust[r] = model.Thrust(throttle[r], std::isfinite(v) ? v : 0.0);
  }
  log->SetColumn("thrust", std::move(thrust));
}

// The thrust model to turn throttle into newtons, if there is one.
std::optional<ThrustModel> ThrustModelFor(const LoadedLog& loaded, std::string* note) {
  if (loaded.vehicle.thrust_model.IsSet()) {
    *note = "thrust from the thrust model of the vehicle file";
    return loaded.vehicle.thrust_model;
  }
  const std::optional<double> hover = loaded.log.MetadataNumber(kHoverThrottleMetadataKey);
  if (!loaded.mass || !hover || !(*hover > 0.0 && *hover < 1.0)) return std::nullopt;
  const double u_hover = *hover;
  ThrustModel model;
  model.max_thrust = *loaded.mass * kGravity / u_hover;
  model.curve = 0.0;
  *note = "thrust from the hover throttle " + Format("%.3f", u_hover) + " (" +
          loaded.log.Metadata("hover_throttle_source").value_or("log") +
          "): F = m g u / u_hover = " + Format("%.2f", model.max_thrust) +
          " N x u; calibrate for better (proxima calibrate)";
  return model;
}

}  // namespace

bool IsULogFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof(magic));
  return LooksLikeULog(std::string_view(magic, static_cast<std::size_t>(in.gcount())));
}

void AddVehicleOptions(CLI::App* app, LogInputArguments* args) {
  app->add_option("--vehicle", args->vehicle_file,
                  "Vehicle YAML (mass, drag, thrust model), e.g. from proxima calibrate")
      ->check(CLI::ExistingFile);
  app->add_option("--mass", args->mass, "Vehicle mass, overrides --vehicle [kg]")
      ->check(CLI::PositiveNumber);
}

LoadedLog LoadLog(const LogInputArguments& args, bool need_thrust) {
  LoadedLog loaded;
  if (IsULogFile(args.path)) {
    loaded.log = ReadULogWithNotes(args.path, &loaded.notes);
  } else {
    CsvReadOptions read_options;
    read_options.throttle_may_replace_thrust = true;
    loaded.log = ReadCsvLog(args.path, read_options);
  }
  if (!args.vehicle_file.empty()) {
    loaded.vehicle = ReadVehicleFile(args.vehicle_file);
    loaded.vehicle_given = true;
  }
  if (args.mass > 0.0) {
    loaded.mass = args.mass;
    loaded.mass_source = "--mass";
  } else if (loaded.vehicle_given) {
    loaded.mass = loaded.vehicle.mass;
    loaded.mass_source = args.vehicle_file;
  } else if (const auto m = loaded.log.MetadataNumber(kMassMetadataKey)) {
    loaded.mass = *m;
    loaded.mass_source = "the log's # mass_kg line";
  }
  if (!loaded.log.HasColumn("thrust")) {
    std::string note;
    if (const std::optional<ThrustModel> model = ThrustModelFor(loaded, &note)) {
      AddThrust(*model, &loaded.log);
      loaded.notes.push_back(note);
    } else if (need_thrust) {
      throw InputFileError(args.path, 0, 0,
                           "log has 'throttle' but no 'thrust' column: give a thrust model "
                           "(throttle_max_thrust, throttle_curve) with --vehicle, e.g. the "
                           "output of proxima calibrate, or (for a PX4 log with a hover "
                           "throttle) the mass with --mass");
    }
  }
  return loaded;
}

}  // namespace proxima::cli
