#ifndef PROXIMA_APPS_CLI_INPUT_ERROR_H_
#define PROXIMA_APPS_CLI_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace proxima::cli {

/// A bad input file other than a log (vehicle or config YAML). The message
/// reads "file:line:column: rule broken".
class InputFileError : public std::runtime_error {
 public:
  InputFileError(const std::string& file, int line, int column,
                 const std::string& rule)
      : std::runtime_error(file + ":" + std::to_string(line) + ":" +
                           std::to_string(column) + ": " + rule) {}
};

/// Process exit codes of the proxima command line.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,     ///< the job ran and failed (e.g. an output not written)
  kExitUsage = 2,       ///< bad command line or option value
  kExitBadInput = 3,    ///< a malformed input file
};

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_INPUT_ERROR_H_
