// The Monte Carlo's tables and rates, for every front end.
#include "proxima/closed_loop/monte_carlo_report.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "proxima/datasets/csv_log.h"
#include "proxima/models/string_printf.h"

namespace proxima {

void WriteMonteCarloFlightsCsv(const MonteCarloResult& result, const std::string& path) {
  std::ofstream out(path);
  out << "draw,controller";
  for (int f = 0; f < kMonteCarloFactors; ++f) out << "," << MonteCarloFactorName(f);
  out << ",outcome,mean_position_error_m,mean_distance_error_m,contact_time_s,max_tilt_rad,"
         "controller_fallbacks,estimator_failures,nan_count,error\n";
  for (const MonteCarloFlight& f : result.flights) {
    out << f.draw << "," << MonteCarloControllerName(f.controller);
    for (double v : f.factors) out << "," << StringPrintf("%.6g", v);
    const SimulationSummary& s = f.summary;
    out << "," << FlightOutcomeName(f.outcome) << "," << StringPrintf("%.6g", s.mean_position_error)
        << "," << StringPrintf("%.6g", s.mean_distance_error) << ","
        << StringPrintf("%.4g", s.contact_time) << "," << StringPrintf("%.4g", s.max_tilt) << ","
        << s.controller_fallbacks << "," << s.estimator_failures << "," << f.nan_count << ",\""
        << f.error << "\"\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

void WriteMonteCarloBinsCsv(const std::vector<MonteCarloBin>& bins, const std::string& path) {
  std::ofstream out(path);
  out << "factor,bin,low,high,controller,flights,holds\n";
  for (const MonteCarloBin& b : bins) {
    out << MonteCarloFactorName(b.factor) << "," << b.bin << "," << StringPrintf("%.6g", b.low)
        << "," << StringPrintf("%.6g", b.high) << "," << MonteCarloControllerName(b.controller)
        << "," << b.flights << "," << b.holds << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::vector<MonteCarloRates> MonteCarloRatesOf(const MonteCarloOptions& options,
                                               const MonteCarloResult& result) {
  std::vector<MonteCarloRates> rates;
  for (const MonteCarloController& c : options.controllers) {
    MonteCarloRates r;
    r.controller = c;
    for (const MonteCarloFlight& f : result.flights) {
      if (f.controller != c) continue;
      ++r.flights;
      if (!f.error.empty()) {
        ++r.crashed;
        continue;
      }
      switch (f.outcome) {
        case FlightOutcome::kHolds:
          ++r.holds;
          break;
        case FlightOutcome::kTouches:
          ++r.touches;
          break;
        case FlightOutcome::kStuck:
          ++r.stuck;
          break;
        case FlightOutcome::kLostControl:
          ++r.lost_control;
          break;
      }
      r.nan_values += f.nan_count;
      r.controller_fallbacks += f.summary.controller_fallbacks;
      r.estimator_failures += f.summary.estimator_failures;
    }
    rates.push_back(r);
  }
  return rates;
}

std::string MonteCarloSummaryMarkdown(const MonteCarloOptions& o, const MonteCarloResult& result,
                                      const std::vector<MonteCarloBin>& bins) {
  std::string md =
      StringPrintf("# Monte Carlo: %zu flights (%d draws x %zu controllers, seed %llu)\n\n",
                   result.flights.size(), o.draws, o.controllers.size(),
                   static_cast<unsigned long long>(o.seed));
  md +=
      "| controller | holds | touches | stuck | lost control | crashed | NaN values | "
      "NMPC fallbacks | estimator failures |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const MonteCarloRates& r : MonteCarloRatesOf(o, result)) {
    // Percentages of every flight (crashed ones too), as counted before.
    auto rate = [&r](int k) { return StringPrintf("%.0f %%", 100.0 * k / std::max(r.flights, 1)); };
    StringAppendF(&md, "| %s | %s | %s | %s | %s | %d | %d | %d | %d |\n",
                  MonteCarloControllerName(r.controller).c_str(), rate(r.holds).c_str(),
                  rate(r.touches).c_str(), rate(r.stuck).c_str(), rate(r.lost_control).c_str(),
                  r.crashed, r.nan_values, r.controller_fallbacks, r.estimator_failures);
  }
  md += "\nHold rate per factor bin (holds / flights):\n\n| factor | bin |";
  for (const MonteCarloController& c : o.controllers)
    md += " " + MonteCarloControllerName(c) + " |";
  md += "\n|---|---|";
  for (std::size_t i = 0; i < o.controllers.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t i = 0; i < bins.size(); i += o.controllers.size()) {
    StringAppendF(&md, "| %s | %s to %s |", MonteCarloFactorName(bins[i].factor),
                  StringPrintf("%.3g", bins[i].low).c_str(),
                  StringPrintf("%.3g", bins[i].high).c_str());
    for (std::size_t c = 0; c < o.controllers.size(); ++c) {
      StringAppendF(&md, " %d / %d |", bins[i + c].holds, bins[i + c].flights);
    }
    md += "\n";
  }
  return md;
}

MonteCarloStudy RunMonteCarloStudy(const MonteCarloOptions& options,
                                   const std::string& output_dir) {
  MonteCarloStudy study;
  const auto start = std::chrono::steady_clock::now();
  study.result = RunMonteCarlo(options);
  study.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  study.bins = BinMonteCarlo(options, study.result);
  study.rates = MonteCarloRatesOf(options, study.result);
  study.summary = MonteCarloSummaryMarkdown(options, study.result, study.bins);
  if (!output_dir.empty()) {
    const std::filesystem::path dir(output_dir);
    std::filesystem::create_directories(dir);
    WriteMonteCarloFlightsCsv(study.result, (dir / "flights.csv").string());
    WriteMonteCarloBinsCsv(study.bins, (dir / "bins.csv").string());
    std::ofstream summary(dir / "summary.md");
    if (!(summary << study.summary)) throw std::runtime_error("cannot write " + output_dir);
    for (const MonteCarloFlight& flight : study.result.flights) {
      if (flight.log.num_rows() == 0) continue;
      std::filesystem::create_directories(dir / "logs");
      WriteCsvLog(flight.log, (dir / "logs" /
                               StringPrintf("draw-%03d-%s.csv", flight.draw,
                                            MonteCarloControllerName(flight.controller).c_str()))
                                  .string());
    }
  }
  return study;
}

}  // namespace proxima
