#include "monte_carlo_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "flight_options.h"
#include "number_checks.h"
#include "plot_script.h"
#include "proxima/closed_loop/monte_carlo.h"
#include "text_format.h"
#include "yaml_config.h"

namespace proxima::cli {
namespace {

struct MonteCarloArguments {
  FlightArguments flight;
  int draws = MonteCarloOptions{}.draws;
  int seed = 1;
  std::vector<std::string> controllers = {"pid", "force-nmpc"};
  int threads = 0;
  std::string output = "monte-carlo";
  std::string config;
  bool no_figures = false;
  std::string python;
};

void WriteFlights(const MonteCarloResult& result, const std::string& path) {
  std::ofstream out(path);
  out << "draw,controller";
  for (int f = 0; f < kMonteCarloFactors; ++f) out << "," << MonteCarloFactorName(f);
  out << ",outcome,mean_position_error_m,mean_distance_error_m,contact_time_s,max_tilt_rad,"
         "controller_fallbacks,estimator_failures,nan_count,error\n";
  for (const MonteCarloFlight& f : result.flights) {
    out << f.draw << "," << ControllerKindName(f.controller);
    for (double v : f.factors) out << "," << Format("%.6g", v);
    const SimulationSummary& s = f.summary;
    out << "," << FlightOutcomeName(f.outcome) << "," << Format("%.6g", s.mean_position_error)
        << "," << Format("%.6g", s.mean_distance_error) << "," << Format("%.4g", s.contact_time)
        << "," << Format("%.4g", s.max_tilt) << "," << s.controller_fallbacks << ","
        << s.estimator_failures << "," << f.nan_count << ",\"" << f.error << "\"\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

void WriteBins(const std::vector<MonteCarloBin>& bins, const std::string& path) {
  std::ofstream out(path);
  out << "factor,bin,low,high,controller,flights,holds\n";
  for (const MonteCarloBin& b : bins) {
    out << MonteCarloFactorName(b.factor) << "," << b.bin << "," << Format("%.6g", b.low) << ","
        << Format("%.6g", b.high) << "," << ControllerKindName(b.controller) << "," << b.flights
        << "," << b.holds << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

// Rates per controller, the bins where the Force-NMPC holds less often
// than the PID, and the solver and NaN counts.
std::string Summary(const MonteCarloOptions& o, const MonteCarloResult& result,
                    const std::vector<MonteCarloBin>& bins) {
  std::ostringstream md;
  md << "# Monte Carlo: " << result.flights.size() << " flights (" << o.draws << " draws x "
     << o.controllers.size() << " controllers, seed " << o.seed << ")\n\n";
  md << "| controller | holds | touches | stuck | lost control | crashed | NaN values | "
        "NMPC fallbacks | estimator failures |\n|---|---|---|---|---|---|---|---|---|\n";
  for (ControllerKind c : o.controllers) {
    int n = 0, outcome[4] = {0, 0, 0, 0}, crashed = 0, nans = 0, fallbacks = 0, failures = 0;
    for (const MonteCarloFlight& f : result.flights) {
      if (f.controller != c) continue;
      ++n;
      if (!f.error.empty()) {
        ++crashed;
        continue;
      }
      ++outcome[static_cast<int>(f.outcome)];
      nans += f.nan_count;
      fallbacks += f.summary.controller_fallbacks;
      failures += f.summary.estimator_failures;
    }
    auto rate = [n](int k) { return Format("%.0f %%", 100.0 * k / std::max(n, 1)); };
    md << "| " << ControllerKindName(c) << " | " << rate(outcome[3]) << " | " << rate(outcome[2])
       << " | " << rate(outcome[1]) << " | " << rate(outcome[0]) << " | " << crashed << " | "
       << nans << " | " << fallbacks << " | " << failures << " |\n";
  }
  md << "\nHold rate per factor bin (holds / flights):\n\n| factor | bin |";
  for (ControllerKind c : o.controllers) md << " " << ControllerKindName(c) << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < o.controllers.size(); ++i) md << "---|";
  md << "\n";
  for (std::size_t i = 0; i < bins.size(); i += o.controllers.size()) {
    md << "| " << MonteCarloFactorName(bins[i].factor) << " | " << Format("%.3g", bins[i].low)
       << " to " << Format("%.3g", bins[i].high) << " |";
    for (std::size_t c = 0; c < o.controllers.size(); ++c) {
      md << " " << bins[i + c].holds << " / " << bins[i + c].flights << " |";
    }
    md << "\n";
  }
  return md.str();
}

void RunMonteCarloCommand(const MonteCarloArguments& args) {
  MonteCarloOptions o;
  o.base = ResolveFlightOptions(args.flight);
  o.draws = args.draws;
  o.seed = static_cast<std::uint64_t>(args.seed);
  o.controllers.clear();
  for (const std::string& name : args.controllers)
    o.controllers.push_back(ParseControllerKind(name));
  o.threads = args.threads;
  std::string error;
  if (!o.IsValid(&error)) throw CLI::ValidationError("experiment monte-carlo", error);
  const std::filesystem::path dir(args.output);
  std::filesystem::create_directories(dir);
  std::printf("proxima experiment monte-carlo: %d draws x %zu controllers -> %s\n", o.draws,
              o.controllers.size(), args.output.c_str());
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  const MonteCarloResult result = RunMonteCarlo(o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<MonteCarloBin> bins = BinMonteCarlo(o, result);
  WriteFlights(result, (dir / "flights.csv").string());
  WriteBins(bins, (dir / "bins.csv").string());
  const std::string summary = Summary(o, result, bins);
  std::ofstream(dir / "summary.md") << summary;
  std::printf("\n%s\n  %zu flights in %.1f s; flights.csv, bins.csv, summary.md in %s\n",
              summary.c_str(), result.flights.size(), seconds, args.output.c_str());
  std::fflush(stdout);
  if (!args.no_figures) RunPlotScript("plot_monte_carlo.py", args.python, args.output);
}

}  // namespace

Command AddMonteCarloCommand(CLI::App* experiment) {
  CLI::App* sub = experiment->add_subcommand(
      "monte-carlo",
      "Closed-loop flights under drawn faults: mass and thrust errors, ceiling strength, "
      "motion-capture latency, drops and outliers, motor lag, distance; outcomes per "
      "controller and factor");
  auto args = std::make_shared<MonteCarloArguments>();
  args->flight.options.force_switch_time = 1.0;  // on the hover, before the climb
  AddConfigOption(sub, &args->config);
  sub->add_option("-o,--output", args->output, "Directory for the tables and the figure")
      ->capture_default_str();
  sub->add_option("--draws", args->draws, "Draws of the factors (each flown by every controller)")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "Seed of the draws")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--controllers", args->controllers, "Controllers to fly")
      ->delimiter(',')
      ->check(CLI::IsMember(ControllerKindNames()))
      ->capture_default_str();
  AddExperimentRunOptions(sub, &args->threads, &args->no_figures, &args->python);
  AddFlightOptions(sub, &args->flight);
  return {sub, [sub, args] {
            ApplyYamlConfig(sub, args->config);
            RunMonteCarloCommand(*args);
          }};
}

}  // namespace proxima::cli
