#include "proxima/estimation/box_search.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlopt.hpp>

namespace proxima {
namespace {

struct Counted {
  const std::function<double(const std::vector<double>&)>& objective;
  int evaluations = 0;
};

}  // namespace

BoxSearchResult MinimiseInBox(const std::function<double(const std::vector<double>&)>& objective,
                              const std::vector<double>& lower, const std::vector<double>& upper,
                              const BoxSearchOptions& options, std::vector<double>* x) {
  if (x->size() != lower.size() || x->size() != upper.size() || x->empty()) {
    throw std::invalid_argument("MinimiseInBox needs a start and bounds of one size");
  }
  Counted counted{objective};
  BoxSearchResult result;
  result.value = 1e300;
  std::vector<double> steps = options.initial_steps;
  for (std::size_t pass = 0; pass < steps.size(); ++pass) {
    const double initial_step = steps[pass];
    const double before = result.value;
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(x->size()));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(
        [](const std::vector<double>& v, std::vector<double>&, void* data) {
          Counted& c = *static_cast<Counted*>(data);
          ++c.evaluations;
          const double value = c.objective(v);
          return std::isfinite(value) ? value : 1e300;
        },
        &counted);
    opt.set_xtol_abs(options.xtol);
    opt.set_ftol_abs(options.ftol);
    opt.set_initial_step(initial_step);
    opt.set_maxeval(std::max(1, options.max_evaluations - counted.evaluations));
    try {
      const nlopt::result status = opt.optimize(*x, result.value);
      if (status < 0) result.failure = "NLopt failed (result " + std::to_string(status) + ")";
    } catch (const nlopt::roundoff_limited&) {
      result.value = opt.last_optimum_value();
    } catch (const std::exception& e) {
      result.failure = std::string("NLopt: ") + e.what();
    }
    if (!result.failure.empty() || counted.evaluations >= options.max_evaluations) break;
    // After the listed radii, once more with the last while a pass gains.
    if (pass > 0 && pass + 1 == steps.size() && before - result.value > options.restart_gain) {
      steps.push_back(initial_step);
    }
  }
  result.evaluations = counted.evaluations;
  return result;
}

}  // namespace proxima
