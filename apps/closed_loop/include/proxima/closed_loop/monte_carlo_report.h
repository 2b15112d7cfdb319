#ifndef PROXIMA_CLOSED_LOOP_MONTE_CARLO_REPORT_H_
#define PROXIMA_CLOSED_LOOP_MONTE_CARLO_REPORT_H_

#include <string>
#include <vector>

#include "proxima/closed_loop/monte_carlo.h"

namespace proxima {

/// How one controller's flights of a Monte Carlo ended.
struct MonteCarloRates {
  MonteCarloController controller;
  int flights = 0;
  /// Of the flights that ran: holds, touches, stuck, lost control (the
  /// FlightOutcome order, reversed); crashed: the flight threw.
  int holds = 0, touches = 0, stuck = 0, lost_control = 0, crashed = 0;
  int nan_values = 0;  ///< non-finite values in the logs
  int controller_fallbacks = 0;
  int estimator_failures = 0;
  /// count / flights, 0 without flights.
  double Rate(int count) const { return flights > 0 ? static_cast<double>(count) / flights : 0.0; }
};

/// The rates per controller, in the options' order.
std::vector<MonteCarloRates> MonteCarloRatesOf(const MonteCarloOptions& options,
                                               const MonteCarloResult& result);

/// The summary as Markdown: the rates per controller and the hold rate per
/// factor bin (BinMonteCarlo's bins).
std::string MonteCarloSummaryMarkdown(const MonteCarloOptions& options,
                                      const MonteCarloResult& result,
                                      const std::vector<MonteCarloBin>& bins);

/// Every flight, one row each (factors, outcome, errors); the bins.
/// Throw std::runtime_error naming a file they cannot write.
void WriteMonteCarloFlightsCsv(const MonteCarloResult& result, const std::string& path);
void WriteMonteCarloBinsCsv(const std::vector<MonteCarloBin>& bins, const std::string& path);

/// A Monte Carlo with its tables: what `proxima experiment monte-carlo` runs.
struct MonteCarloStudy {
  MonteCarloResult result;
  std::vector<MonteCarloBin> bins;     ///< BinMonteCarlo's, 4 per factor
  std::vector<MonteCarloRates> rates;  ///< per controller
  std::string summary;                 ///< MonteCarloSummaryMarkdown
  double seconds = 0.0;                ///< wall time of the flights
};

/// Flies the study (RunMonteCarlo) and, with an `output_dir`, writes
/// flights.csv, bins.csv and summary.md there (and logs/draw-NNN-CONTROLLER.csv of the
/// flights MonteCarloOptions::keep_failure_logs kept). Throws std::invalid_argument
/// for invalid options, std::runtime_error for a file it cannot write.
MonteCarloStudy RunMonteCarloStudy(const MonteCarloOptions& options,
                                   const std::string& output_dir = "");

}  // namespace proxima

#endif  // PROXIMA_CLOSED_LOOP_MONTE_CARLO_REPORT_H_
