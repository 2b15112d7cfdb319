#ifndef PROXIMA_APPS_CLI_COMMANDS_H_
#define PROXIMA_APPS_CLI_COMMANDS_H_

#include <vector>

#include <CLI/CLI.hpp>

#include "command.h"

namespace proxima::cli {

/// Sets up the proxima command line on `app` (its subcommands, options,
/// version flag): what main parses, and what the parser's fuzz target
/// parses without running anything. The commands own the storage their
/// options write into: keep them alive while `app` parses.
std::vector<Command> AddCommands(CLI::App* app);

// The commands, one source file each.

/// Registers `proxima simulate`: one closed-loop flight under a ceiling.
Command AddSimulateCommand(CLI::App* app);
/// Registers `proxima estimate LOG -o OUT.csv`: the external force over a log.
Command AddEstimateCommand(CLI::App* app);
/// Registers `proxima batch estimate|calibrate LOG_OR_DIR... -o DIR`: many
/// logs on all cores, resumable, with one summary table.
Command AddBatchCommand(CLI::App* app);
/// `proxima calibrate LOG... -o VEHICLE.yaml`: fits mass and thrust
/// parameters to logged flights with NLopt.
Command AddCalibrateCommand(CLI::App* app);
/// `proxima info LOG`: what a PX4 ULog (or v1 CSV) log holds.
Command AddInfoCommand(CLI::App* app);
/// `proxima convert LOG.ulg -o LOG.csv`: a PX4 ULog as a v1 CSV.
Command AddConvertCommand(CLI::App* app);
/// `proxima experiment ceiling` (the paper's Section VI sweep, with tables,
/// logs and figures) and `proxima experiment monte-carlo`.
std::vector<Command> AddExperimentCommands(CLI::App* app);
/// `proxima experiment monte-carlo -o DIR`: closed-loop flights under
/// drawn faults (RunMonteCarlo), every flight's draw and outcome, rates per
/// controller and factor bin, a figure of the hold rate against each factor.
Command AddMonteCarloCommand(CLI::App* experiment);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_COMMANDS_H_
