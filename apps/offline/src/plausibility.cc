#include "proxima/offline/plausibility.h"

#include <cmath>
#include <cstdio>

namespace proxima {

bool PlausibilityLimits::IsValid(std::string* error) const {
  const std::pair<const char*, double> limits[] = {{"position", position},
                                                   {"velocity", velocity},
                                                   {"thrust", thrust_in_weights},
                                                   {"angle", angle},
                                                   {"specific force", specific_force}};
  for (const auto& [name, value] : limits) {
    if (!(value > 0.0)) {
      *error = std::string("the plausible ") + name + " limit must be > 0";
      return false;
    }
  }
  return true;
}

std::string DescribeSkipped(const SkippedSamples& skipped, std::size_t ranges) {
  const std::vector<std::size_t>& rows = skipped.rows;
  std::string text = std::to_string(rows.size()) +
                     (rows.size() == 1 ? " sample with " : " samples with ") + skipped.what + ": " +
                     skipped.action + ", data row" + (rows.size() == 1 ? " " : "s ");
  std::size_t listed = 0;
  for (std::size_t i = 0; i < rows.size();) {
    std::size_t j = i;
    while (j + 1 < rows.size() && rows[j + 1] == rows[j] + 1) ++j;
    if (listed == ranges) {
      text += ", ...";
      break;
    }
    text += (listed ? ", " : "") + std::to_string(rows[i]) +
            (j > i ? "-" + std::to_string(rows[j]) : "");
    ++listed;
    i = j + 1;
  }
  return text;
}

}  // namespace proxima
