#ifndef PROXIMA_APPS_CLI_MONTE_CARLO_COMMAND_H_
#define PROXIMA_APPS_CLI_MONTE_CARLO_COMMAND_H_

#include "command.h"

namespace proxima::cli {

/// `proxima experiment monte-carlo -o DIR`: closed-loop flights under
/// drawn faults (RunMonteCarlo), every flight's draw and outcome, rates per
/// controller and factor bin, a figure of the hold rate against each factor.
Command AddMonteCarloCommand(CLI::App* experiment);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_MONTE_CARLO_COMMAND_H_
