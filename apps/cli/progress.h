#ifndef PROXIMA_APPS_CLI_PROGRESS_H_
#define PROXIMA_APPS_CLI_PROGRESS_H_

#include <string>

namespace proxima::cli {

/// True when stderr is a terminal (progress bars are drawn only then).
bool StderrIsTerminal();

/// Redraws a progress bar on stderr: fraction in [0, 1] and an optional
/// label after it; ends the line at 1.
void ShowProgress(double fraction, const std::string& label = "");

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_PROGRESS_H_
