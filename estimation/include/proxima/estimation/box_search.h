#ifndef PROXIMA_ESTIMATION_BOX_SEARCH_H_
#define PROXIMA_ESTIMATION_BOX_SEARCH_H_

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace proxima {

/// How MinimiseInBox searches.
struct BoxSearchOptions {
  /// One BOBYQA pass per initial trust-region radius, each from where the
  /// last stopped: a second, smaller one goes on where the first stopped
  /// early in the flat valley of a weakly identified parameter.
  std::vector<double> initial_steps = {0.5};
  /// After those passes, more with the last radius while a pass after the
  /// first lowers the objective by more than this: BOBYQA's stopping tests
  /// are on one step, and a pass can stop while a slow descent goes on
  /// (infinity: none).
  double restart_gain = std::numeric_limits<double>::infinity();
  double xtol = 1e-3;          ///< absolute, per parameter
  double ftol = 1e-3;          ///< absolute, of the objective
  int max_evaluations = 1000;  ///< over every pass
};

/// What MinimiseInBox found; x holds its point.
struct BoxSearchResult {
  double value = 0.0;
  int evaluations = 0;
  std::string failure;  ///< NLopt's reason when it failed; empty otherwise
};

/// Minimises a smooth objective over the box [lower, upper] from `x` with
/// NLopt's BOBYQA (derivative-free, Powell's quadratic models): the search
/// of both noise-model fits over log-levels. A non-finite value counts as
/// 1e300; a round-off stop (the objective's noise floor) keeps the point.
BoxSearchResult MinimiseInBox(const std::function<double(const std::vector<double>&)>& objective,
                              const std::vector<double>& lower, const std::vector<double>& upper,
                              const BoxSearchOptions& options, std::vector<double>* x);

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_BOX_SEARCH_H_
