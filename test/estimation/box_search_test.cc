#include "proxima/estimation/box_search.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace proxima {
namespace {

// Rosenbrock's valley: a pass with loose tolerances stops on its slow
// floor; passes that go on while they gain end lower in it, and no pass is
// started once one gains too little.
TEST(MinimiseInBox, RestartsWhileAPassGainsAndStopsWhenNone) {
  const auto rosenbrock = [](const std::vector<double>& v) {
    return 100.0 * std::pow(v[1] - v[0] * v[0], 2) + std::pow(1.0 - v[0], 2);
  };
  const std::vector<double> lower = {-2.0, -2.0}, upper = {2.0, 2.0};
  BoxSearchOptions once;
  once.initial_steps = {0.5, 0.05};
  once.xtol = once.ftol = 1e-2;
  std::vector<double> x_once = {-1.2, 1.0};
  const BoxSearchResult single = MinimiseInBox(rosenbrock, lower, upper, once, &x_once);
  BoxSearchOptions again = once;
  again.restart_gain = 1e-6;
  std::vector<double> x_again = {-1.2, 1.0};
  const BoxSearchResult repeated = MinimiseInBox(rosenbrock, lower, upper, again, &x_again);
  EXPECT_TRUE(single.failure.empty() && repeated.failure.empty());
  EXPECT_LT(repeated.value, 0.95 * single.value);
  EXPECT_GE(repeated.evaluations, single.evaluations);
  EXPECT_EQ(repeated.value, rosenbrock(x_again));
  EXPECT_LT(repeated.evaluations, again.max_evaluations);  // it stopped by itself
}

}  // namespace
}  // namespace proxima
