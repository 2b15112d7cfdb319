#ifndef PROXIMA_APPS_CLI_PLOT_SCRIPT_H_
#define PROXIMA_APPS_CLI_PLOT_SCRIPT_H_

#include <string>

namespace proxima::cli {

/// Runs apps/plot/`script` (from the sources in a build tree, else where it
/// is installed) on `argument` with `python` (empty: /usr/bin/python3, whose
/// Debian package has matplotlib). Throws std::runtime_error saying what
/// failed and that the tables are written (--no-figures skips this).
void RunPlotScript(const std::string& script, const std::string& python,
                   const std::string& argument);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_PLOT_SCRIPT_H_
