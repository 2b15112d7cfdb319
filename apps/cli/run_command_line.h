#ifndef PROXIMA_APPS_CLI_RUN_COMMAND_LINE_H_
#define PROXIMA_APPS_CLI_RUN_COMMAND_LINE_H_

namespace proxima::cli {

/// Parses the command line, runs the command it names and returns the exit
/// code (exit_code.h); errors are printed on stderr. Declared apart from
/// commands.h so that main() does not compile the parser's headers again.
int RunCommandLine(int argc, char** argv);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_RUN_COMMAND_LINE_H_
