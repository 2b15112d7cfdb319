// The proxima command line: parses, loads options, calls the libraries,
// writes results. Exit codes are in run_command_line.h.
#include "run_command_line.h"

int main(int argc, char** argv) { return proxima::cli::RunCommandLine(argc, argv); }
