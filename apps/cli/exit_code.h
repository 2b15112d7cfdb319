#ifndef PROXIMA_APPS_CLI_EXIT_CODE_H_
#define PROXIMA_APPS_CLI_EXIT_CODE_H_

namespace proxima::cli {

/// Process exit codes of the proxima command line.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,   ///< the job ran and failed (e.g. an output not written)
  kExitUsage = 2,     ///< bad command line or option value
  kExitBadInput = 3,  ///< a malformed input file
};

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_EXIT_CODE_H_
