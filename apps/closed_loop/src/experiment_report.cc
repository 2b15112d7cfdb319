#include "proxima/closed_loop/experiment_report.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "proxima/datasets/csv_log.h"
#include "proxima/models/string_printf.h"

namespace proxima {
namespace {

std::string Number(double value) { return StringPrintf("%.6g", value); }

std::ofstream OpenOutput(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  return out;
}

void CloseOutput(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out) throw std::runtime_error("error while writing " + path);
}

std::string TimeColumns(const Percentiles& p) {
  return Number(p.median) + "," + Number(p.p99) + "," + Number(p.max);
}

// d / R of the rotor plane for a distance of the vehicle's top.
double DistanceRatio(const VehicleParameters& vehicle, double distance) {
  return (distance + vehicle.top_offset) / vehicle.rotor_radius;
}

std::string Milliseconds(const Percentiles& p) {
  if (p.count == 0) return "-";
  return StringPrintf("%.3f", 1e3 * p.median) + " / " + StringPrintf("%.3f", 1e3 * p.p99);
}

std::string Percent(double fraction) { return StringPrintf("%+.1f %%", 100.0 * fraction); }

const ExperimentAggregate* Find(const CeilingExperimentResult& result, ControllerKind controller,
                                double distance) {
  for (const ExperimentAggregate& a : result.aggregates) {
    if (a.variant == "baseline" && a.controller == controller && a.distance == distance) {
      return &a;
    }
  }
  return nullptr;
}

std::string StuckText(const ExperimentAggregate* a) {
  if (!a) return "not run";
  std::string text = "stuck in " + std::to_string(a->stuck_runs) + " of " +
                     std::to_string(a->runs) + " runs, " +
                     StringPrintf("%.2f", a->mean_contact_time) + " s of contact per run";
  if (a->lost_control_runs > 0) {
    text += ", lost control (tipped over) in " + std::to_string(a->lost_control_runs);
  }
  return text;
}

}  // namespace

std::string ExperimentLogName(const ExperimentRunKey& key) { return "logs/" + key.Stem() + ".csv"; }

void WriteExperimentSummary(const std::string& markdown, const std::string& path) {
  std::ofstream out = OpenOutput(path);
  out << "# Ceiling experiment\n\n" << markdown;
  CloseOutput(out, path);
}

void WriteExperimentRunsCsv(const CeilingExperimentResult& result, const std::string& path) {
  std::ofstream out = OpenOutput(path);
  out << "variant,controller,distance_m,seed,mean_position_error_m,std_position_error_m,"
         "mean_distance_error_m,std_distance_error_m,contact_time_s,ended_stuck,"
         "max_tilt_rad,lost_control,"
         "hold_power_w,hold_current_a,reference_power_w,reference_current_a,"
         "power_change,current_change,nmpc_median_s,nmpc_p99_s,nmpc_max_s,"
         "mhe_median_s,mhe_p99_s,mhe_max_s,controller_fallbacks,log\n";
  for (const ExperimentRun& r : result.runs) {
    const SimulationSummary& s = r.summary;
    out << r.key.variant << ',' << ControllerKindName(r.key.controller) << ','
        << Number(r.key.distance) << ',' << r.key.seed << ',' << Number(s.mean_position_error)
        << ',' << Number(s.std_position_error) << ',' << Number(s.mean_distance_error) << ','
        << Number(s.std_distance_error) << ',' << Number(s.contact_time) << ','
        << (s.ended_stuck ? 1 : 0) << ',' << Number(s.max_tilt) << ',' << (s.lost_control ? 1 : 0)
        << ',' << Number(s.mean_hold_power) << ',' << Number(s.mean_hold_current) << ','
        << Number(r.reference_power) << ',' << Number(r.reference_current) << ','
        << Number(r.power_change) << ',' << Number(r.current_change) << ','
        << TimeColumns(s.nmpc_time) << ',' << TimeColumns(s.mhe_time) << ','
        << s.controller_fallbacks << ',' << ExperimentLogName(r.key) << '\n';
  }
  CloseOutput(out, path);
}

void WriteExperimentAggregatesCsv(const CeilingExperimentResult& result,
                                  const VehicleParameters& vehicle, const std::string& path) {
  std::ofstream out = OpenOutput(path);
  out << "variant,controller,distance_m,distance_ratio,runs,mean_position_error_m,"
         "std_position_error_m,mean_distance_error_m,std_distance_error_m,"
         "mean_contact_time_s,stuck_runs,lost_control_runs,hold_power_w,hold_current_a,power_"
         "change,"
         "current_change,nmpc_median_s,nmpc_p99_s,nmpc_max_s,mhe_median_s,mhe_p99_s,"
         "mhe_max_s,controller_fallbacks\n";
  for (const ExperimentAggregate& a : result.aggregates) {
    out << a.variant << ',' << ControllerKindName(a.controller) << ',' << Number(a.distance) << ','
        << Number(DistanceRatio(vehicle, a.distance)) << ',' << a.runs << ','
        << Number(a.mean_position_error) << ',' << Number(a.std_position_error) << ','
        << Number(a.mean_distance_error) << ',' << Number(a.std_distance_error) << ','
        << Number(a.mean_contact_time) << ',' << a.stuck_runs << ',' << a.lost_control_runs << ','
        << Number(a.mean_power) << ',' << Number(a.mean_current) << ','
        << Number(a.mean_power_change) << ',' << Number(a.mean_current_change) << ','
        << TimeColumns(a.nmpc_time) << ',' << TimeColumns(a.mhe_time) << ','
        << a.controller_fallbacks << '\n';
  }
  CloseOutput(out, path);
}

std::string ExperimentSummaryMarkdown(const CeilingExperimentOptions& options,
                                      const CeilingExperimentResult& result) {
  const VehicleParameters& vehicle = options.base.plant.vehicle;
  std::ostringstream md;
  md << "| variant | controller | distance | d/R | position error [mm] | "
        "distance error [mm] | contact [s] | stuck | lost control | power [W] | power | current | "
        "NMPC median / p99 [ms] | MHE median / p99 [ms] |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ExperimentAggregate& a : result.aggregates) {
    md << "| " << a.variant << " | " << ControllerKindName(a.controller) << " | "
       << DistanceName(a.distance) << " | "
       << StringPrintf("%.2f", DistanceRatio(vehicle, a.distance)) << " | "
       << StringPrintf("%.1f", 1e3 * a.mean_position_error) << " ± "
       << StringPrintf("%.1f", 1e3 * a.std_position_error) << " | "
       << StringPrintf("%+.1f", 1e3 * a.mean_distance_error) << " ± "
       << StringPrintf("%.1f", 1e3 * a.std_distance_error) << " | "
       << StringPrintf("%.2f", a.mean_contact_time) << " | " << a.stuck_runs << "/" << a.runs
       << " | " << a.lost_control_runs << "/" << a.runs << " | "
       << StringPrintf("%.1f", a.mean_power) << " | " << Percent(a.mean_power_change) << " | "
       << Percent(a.mean_current_change) << " | " << Milliseconds(a.nmpc_time) << " | "
       << Milliseconds(a.mhe_time) << " |\n";
  }
  md << "\nError: of the centre of mass against the reference (Euclidean, as the "
        "paper's Fig. 6) and of the top-to-ceiling distance (true minus commanded), "
        "mean ± standard deviation over the hold windows of all seeds. Stuck: "
        "within 1 mm of the ceiling for 90 % of the last second. Lost control: "
        "tilted beyond 1 rad at some time. Power and "
        "current: while holding, against the same flight with the ceiling effect "
        "switched off (the vehicle far from any ceiling).\n";

  // The paper's claims are of its closest distance, 1 cm: the closest one
  // flown from there up (or the closest of all below it).
  double closest = *std::min_element(options.distances.begin(), options.distances.end());
  for (double d : options.distances) {
    if (d >= kPaperClosestDistance && (closest < kPaperClosestDistance || d < closest)) closest = d;
  }
  md << "\n## The paper's claims at " << DistanceName(closest) << " (baseline)\n\n";
  md << "- PID sticks to the ceiling: " << StuckText(Find(result, ControllerKind::kPid, closest))
     << ".\n";
  md << "- Nominal NMPC sticks: " << StuckText(Find(result, ControllerKind::kNmpc, closest))
     << ".\n";
  const ExperimentAggregate* force = Find(result, ControllerKind::kForceNmpc, closest);
  md << "- Force-NMPC holds without sticking: " << StuckText(force);
  if (force) {
    md << "; position error " << StringPrintf("%.1f", 1e3 * force->mean_position_error) << " ± "
       << StringPrintf("%.1f", 1e3 * force->std_position_error) << " mm";
  }
  md << ".\n";
  if (force) {
    md << "- Power down by up to 12.5 % (current 15.8 %): Force-NMPC power "
       << Percent(force->mean_power_change) << ", current " << Percent(force->mean_current_change)
       << ".\n";
    md << "- Solve times (paper: NMPC 1.98 ms, NMHE 3.35 ms on its onboard computer): "
          "NMPC median "
       << StringPrintf("%.3f", 1e3 * force->nmpc_time.median) << " ms (p99 "
       << StringPrintf("%.3f", 1e3 * force->nmpc_time.p99) << "), MHE median "
       << StringPrintf("%.3f", 1e3 * force->mhe_time.median) << " ms (p99 "
       << StringPrintf("%.3f", 1e3 * force->mhe_time.p99) << "), with "
       << (options.threads > 0 ? std::to_string(options.threads) : std::string("all"))
       << " flights in parallel.\n";
  }
  return md.str();
}

CeilingExperimentResult RunCeilingExperimentInto(
    const CeilingExperimentOptions& options, const std::string& output_dir,
    const std::function<void(int, int, const std::string&)>& progress, std::string* summary) {
  std::string error;  // before any directory is made
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const std::filesystem::path dir(output_dir);
  std::filesystem::create_directories(dir / "logs");
  const CeilingExperimentResult result = RunCeilingExperiment(
      options, [&](const ExperimentRun& run, const SimulationResult& flight, int done, int total) {
        WriteCsvLog(flight.log, (dir / ExperimentLogName(run.key)).string());
        if (progress) progress(done, total, run.key.Stem());
      });
  WriteExperimentRunsCsv(result, (dir / "runs.csv").string());
  WriteExperimentAggregatesCsv(result, options.base.plant.vehicle,
                               (dir / "aggregates.csv").string());
  const std::string markdown = ExperimentSummaryMarkdown(options, result);
  WriteExperimentSummary(markdown, (dir / "summary.md").string());
  if (summary) *summary = markdown;
  return result;
}

}  // namespace proxima
