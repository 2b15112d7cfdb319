// The proxima command line: parses, loads options, calls the libraries,
// writes results. Exit codes are in input_error.h.
#include <cstdio>
#include <exception>
#include <vector>

#include <CLI/CLI.hpp>

#include "input_error.h"
#include "proxima/datasets/csv_log.h"
#include "estimate_command.h"
#include "simulate_command.h"

int main(int argc, char** argv) {
  using namespace proxima::cli;
  CLI::App app{
      "proxima: force estimation and NMPC for multirotors close to surfaces"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "proxima 0.1.0");
  const std::vector<Command> commands = {AddSimulateCommand(&app),
                                         AddEstimateCommand(&app)};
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
    std::fprintf(stderr, "proxima: error: %s\n", e.what());
    std::fprintf(stderr, "Run with --help for usage.\n");
    return kExitUsage;
  } catch (const proxima::LogFormatError& e) {
    std::fprintf(stderr, "proxima: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const InputFileError& e) {
    std::fprintf(stderr, "proxima: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "proxima: error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "proxima: error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}
