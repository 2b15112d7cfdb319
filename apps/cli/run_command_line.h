#ifndef PROXIMA_APPS_CLI_RUN_COMMAND_LINE_H_
#define PROXIMA_APPS_CLI_RUN_COMMAND_LINE_H_

namespace proxima::cli {

/// Process exit codes of the proxima command line.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,   ///< the job ran and failed (e.g. an output not written)
  kExitUsage = 2,     ///< bad command line or option value
  kExitBadInput = 3,  ///< a malformed input file
};

/// Parses the command line, runs the command it names and returns the exit
/// code (ExitCode); errors are printed on stderr. Declared apart from
/// commands.h so that main() does not compile the parser's headers again.
int RunCommandLine(int argc, char** argv);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_RUN_COMMAND_LINE_H_
