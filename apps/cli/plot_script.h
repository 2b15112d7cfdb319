#ifndef PROXIMA_APPS_CLI_PLOT_SCRIPT_H_
#define PROXIMA_APPS_CLI_PLOT_SCRIPT_H_

#include <string>

#include <CLI/CLI.hpp>

namespace proxima::cli {

/// Runs apps/plot/`script` (from the sources in a build tree, else where it
/// is installed) on `argument` with `python` (empty: /usr/bin/python3, whose
/// Debian package has matplotlib). Throws std::runtime_error saying what
/// failed and that the tables are written (--no-figures skips this).
void RunPlotScript(const std::string& script, const std::string& python,
                   const std::string& argument);

/// The options every experiment takes: `-j,--threads N` (flights in
/// parallel), `--no-figures` and `--python PATH`.
void AddExperimentRunOptions(CLI::App* app, int* threads, bool* no_figures, std::string* python);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_PLOT_SCRIPT_H_
