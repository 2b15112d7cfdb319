#include "plot_script.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "number_checks.h"

namespace proxima::cli {
namespace {

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The script next to the sources (build tree) or where it is installed.
std::string PlotScript(const std::string& name) {
  for (const char* dir : {PROXIMA_SOURCE_PLOT_DIR, PROXIMA_INSTALLED_PLOT_DIR}) {
    const std::filesystem::path script = std::filesystem::path(dir) / name;
    if (std::filesystem::exists(script)) return script.string();
  }
  throw std::runtime_error(name + " not found in " + PROXIMA_SOURCE_PLOT_DIR + " or " +
                           PROXIMA_INSTALLED_PLOT_DIR +
                           " (run with --no-figures to skip the "
                           "figures)");
}

}  // namespace

void RunPlotScript(const std::string& script, const std::string& python,
                   const std::string& argument) {
  std::string interpreter = python;
  if (interpreter.empty()) {
    // Debian's interpreter has python3-matplotlib; a pyenv one may not.
    interpreter = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  }
  const std::string command =
      ShellQuote(interpreter) + " " + ShellQuote(PlotScript(script)) + " " + ShellQuote(argument);
  if (std::system(command.c_str()) != 0) {
    throw std::runtime_error("drawing the figures failed (" + command +
                             "); the tables and logs are written; install "
                             "python3-matplotlib or run with --no-figures");
  }
}

void AddExperimentRunOptions(CLI::App* app, int* threads, bool* no_figures, std::string* python) {
  AddChecked(app, "-j,--threads", threads, "Flights in parallel (0 = one per hardware thread)",
             kNonNegative);
  app->add_flag("--no-figures", *no_figures, "Write tables and logs only");
  app->add_option("--python", *python,
                  "Python interpreter with matplotlib for the figures "
                  "(default /usr/bin/python3)");
}

}  // namespace proxima::cli
