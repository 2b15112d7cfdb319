// Runs the proxima command line of this build from a test (PROXIMA_CLI).
#ifndef PROXIMA_TEST_APPS_CLI_RUNNER_H_
#define PROXIMA_TEST_APPS_CLI_RUNNER_H_

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace proxima {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

inline CommandResult Proxima(const std::string& arguments) {
  const std::string command = std::string(PROXIMA_CLI) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  CommandResult run{-1, ""};
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    run.output.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

inline std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace proxima

#endif  // PROXIMA_TEST_APPS_CLI_RUNNER_H_
