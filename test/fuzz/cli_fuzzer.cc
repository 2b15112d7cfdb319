// libFuzzer target: the command-line parser (every subcommand, its options
// and their validators) must never crash on any arguments; it parses only,
// and runs nothing. The input is the arguments, one per line.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> arguments;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(in, line);) arguments.push_back(line);
  // CLI11 takes them in reverse order, as its vector overload documents.
  std::vector<std::string> reversed(arguments.rbegin(), arguments.rend());
  CLI::App app;
  // The commands own the storage the options write into: keep them.
  const std::vector<proxima::cli::Command> commands = proxima::cli::AddCommands(&app);
  try {
    app.parse(reversed);
  } catch (const CLI::Error&) {  // parse errors, --help and --version
  }
  return 0;
}
