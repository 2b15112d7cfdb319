#ifndef PROXIMA_APPS_CLI_NUMBER_CHECKS_H_
#define PROXIMA_APPS_CLI_NUMBER_CHECKS_H_

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace proxima::cli {

/// Option checks that say the rule in words ("must be > 0, got -1"), where
/// CLI11's own print the range's limit (1.8e308).
inline CLI::Validator NumberCheck(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        double value = 0.0;
        try {
          std::size_t used = 0;
          value = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        const bool ok = std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0);
        return ok ? std::string()
                  : std::string(allow_zero ? "must be >= 0" : "must be > 0") + ", got " + text;
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}
inline const CLI::Validator kPositive = NumberCheck(false);
inline const CLI::Validator kNonNegative = NumberCheck(true);

/// `name VALUE` bound to *value, with its default in the help.
template <class T>
CLI::Option* AddValue(CLI::App* app, const std::string& name, T* value, const std::string& help) {
  return app->add_option(name, *value, help)->capture_default_str();
}

/// The same, checked.
template <class T>
CLI::Option* AddChecked(CLI::App* app, const std::string& name, T* value, const std::string& help,
                        const CLI::Validator& check) {
  return AddValue(app, name, value, help)->check(check);
}

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_NUMBER_CHECKS_H_
