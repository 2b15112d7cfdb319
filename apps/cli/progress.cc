#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace proxima::cli {

bool StderrIsTerminal() { return isatty(fileno(stderr)) != 0; }

void ShowProgress(double fraction, const std::string& label) {
  const int width = 40;
  const int filled = static_cast<int>(fraction * width + 0.5);
  // \033[K clears what a longer label left behind.
  std::fprintf(stderr, "\r  [%s%s] %3.0f %% %s\033[K", std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), 100.0 * fraction, label.c_str());
  if (fraction >= 1.0) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace proxima::cli
