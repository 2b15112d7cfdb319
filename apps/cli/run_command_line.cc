#include "run_command_line.h"

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "proxima/datasets/input_error.h"

namespace proxima::cli {

int RunCommandLine(int argc, char** argv) {
  CLI::App app{"proxima: force estimation and NMPC for multirotors close to surfaces"};
  const std::vector<Command> commands = AddCommands(&app);
  auto fail = [](int code, const char* what) {
    std::fprintf(stderr, "proxima: error: %s\n", what);
    if (code == kExitUsage) std::fprintf(stderr, "Run with --help for usage.\n");
    return code;
  };
  try {
    app.parse(argc, argv);
    for (const Command& command : commands) {
      if (command.app->parsed()) command.run();
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(kExitUsage, e.what());
  } catch (const proxima::InputError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::invalid_argument& e) {
    return fail(kExitUsage, e.what());
  } catch (const std::exception& e) {
    return fail(kExitFailure, e.what());
  }
  return kExitOk;
}

}  // namespace proxima::cli
