#include "prediction_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "proxima/estimation/axis_kalman_update.h"
#include "proxima/estimation/box_search.h"
#include "proxima/models/constants.h"

namespace proxima::calibration_internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The levels as logarithms, in a fixed order, and back.
constexpr int kNumLevels = 10;
std::vector<double> LogLevels(const NuisanceNoiseLevels& l) {
  std::vector<double> v;
  for (const auto* level : {&l.position, &l.velocity, &l.force_white_noise, &l.force_random_walk,
                            &l.force_rate_random_walk}) {
    for (double x : *level) v.push_back(std::log(x));
  }
  return v;
}
NuisanceNoiseLevels Levels(const std::vector<double>& v) {
  NuisanceNoiseLevels l;
  int i = 0;
  for (auto* level : {&l.position, &l.velocity, &l.force_white_noise, &l.force_random_walk,
                      &l.force_rate_random_walk}) {
    for (double& x : *level) x = std::exp(v[i++]);
  }
  return l;
}

double Square(double x) { return x * x; }

// One axis' covariance on [p, v, F, dF] from one measurement to the next
// (dt) and its update with [p, v] measured. The force is white noise plus
// a random walk plus an integrated one (white noise on the force, on its
// rate and on the rate's rate).
class AxisRiccati {
 public:
  AxisRiccati(const NuisanceNoiseLevels& levels, int group, double mass)
      : r0_(Square(levels.position[group])),
        r1_(Square(levels.velocity[group])),
        white_(Square(levels.force_white_noise[group])),
        walk_(Square(levels.force_random_walk[group])),
        rate_walk_(Square(levels.force_rate_random_walk[group])),
        mass_(mass) {}

  void Start(double initial_force_sigma) {
    p_.setZero();
    p_(0, 0) = r0_;
    p_(1, 1) = r1_;
    p_(2, 2) = initial_force_sigma * initial_force_sigma;
    p_(3, 3) = initial_force_sigma * initial_force_sigma;  // per second
  }

  AxisUpdate Step(double dt) {
    const double m = mass_, m2 = mass_ * mass_;
    double h[8];  // powers of dt
    h[0] = 1.0;
    for (int i = 1; i < 8; ++i) h[i] = h[i - 1] * dt;
    Eigen::Matrix4d phi = Eigen::Matrix4d::Identity();
    phi(0, 1) = dt;
    phi(0, 2) = h[2] / (2.0 * m);
    phi(0, 3) = h[3] / (6.0 * m);
    phi(1, 2) = dt / m;
    phi(1, 3) = h[2] / (2.0 * m);
    phi(2, 3) = dt;
    // The white noises integrated over dt: on F itself, on F' (the random
    // walk) and on F'' (the random walk of the rate).
    Eigen::Matrix4d white = Eigen::Matrix4d::Zero(), walk = Eigen::Matrix4d::Zero(),
                    rate = Eigen::Matrix4d::Zero();
    white.topLeftCorner<2, 2>() << h[3] / (3.0 * m2), h[2] / (2.0 * m2), h[2] / (2.0 * m2), dt / m2;
    walk.topLeftCorner<3, 3>() << h[5] / (20.0 * m2), h[4] / (8.0 * m2), h[3] / (6.0 * m),
        h[4] / (8.0 * m2), h[3] / (3.0 * m2), h[2] / (2.0 * m), h[3] / (6.0 * m), h[2] / (2.0 * m),
        dt;
    rate << h[7] / (252.0 * m2), h[6] / (72.0 * m2), h[5] / (30.0 * m), h[4] / (24.0 * m),
        h[6] / (72.0 * m2), h[5] / (20.0 * m2), h[4] / (8.0 * m), h[3] / (6.0 * m),
        h[5] / (30.0 * m), h[4] / (8.0 * m), h[3] / 3.0, h[2] / 2.0, h[4] / (24.0 * m),
        h[3] / (6.0 * m), h[2] / 2.0, dt;
    p_ = phi * p_ * phi.transpose() + white_ * white + walk_ * walk + rate_walk_ * rate;
    PositionVelocityUpdate<4> update;
    AxisUpdate u;
    // Not positive definite: NaN gains, which fail the model's evaluation.
    if (!UpdateWithPositionAndVelocity(r0_, r1_, &p_, &update)) {
      update.gain.setConstant(std::nan(""));
      update.s00 = update.det = std::nan("");
    }
    const InnovationWhitening w = update.Whitening();
    u.w00 = w.w00;
    u.w10 = w.w10;
    u.w11 = w.w11;
    u.log_det = std::log(update.det);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 2; ++c) u.gain[r][c] = update.gain(r, c);
    }
    return u;
  }

 private:
  double r0_, r1_, white_, walk_, rate_walk_, mass_;
  Eigen::Matrix4d p_;
};

// Whether two updates agree to rounding: the covariance has settled.
bool Settled(const AxisUpdate& a, const AxisUpdate& b) {
  auto close = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::abs(x) + 1e-300; };
  bool same = close(a.w00, b.w00) && close(a.w10, b.w10) && close(a.w11, b.w11);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 2; ++c) same = same && close(a.gain[r][c], b.gain[r][c]);
  }
  return same;
}

}  // namespace

NuisanceNoiseLevels InitialNoiseLevels(const CalibrationOptions& options, double mass) {
  const double walk =
      options.force_random_walk > 0.0 ? options.force_random_walk : 0.05 * mass * kGravity;
  NuisanceNoiseLevels l;
  l.position = {options.position_sigma, options.position_sigma};
  l.velocity = {options.velocity_sigma, options.velocity_sigma};
  l.force_white_noise = {0.1 * walk, 0.1 * walk};  // per sqrt(s) less
  l.force_random_walk = {walk, walk};
  l.force_rate_random_walk = {walk, walk};  // per second
  return l;
}

void ComputeFilterGains(const std::vector<Samples>& logs, const NuisanceNoiseLevels& levels,
                        double mass, FilterGains* gains, double initial_force_sigma_per_weight) {
  gains->resize(logs.size());
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const Samples& s = logs[l];
    const double m = mass + s.payload;
    AxisRiccati axes[2] = {{levels, 0, m}, {levels, 1, m}};
    auto& updates = (*gains)[l];
    updates.resize(s.pv.size());
    // Once the covariance has settled at a repeated interval, the update
    // repeats too: reuse it until the interval changes.
    double settled_dt[2] = {-1.0, -1.0};
    for (std::size_t n = 0; n < s.segments.size(); ++n) {
      const auto [first, last] = s.segments[n];
      if (n == 0 || s.segments[n - 1].second != first) {
        for (AxisRiccati& a : axes) a.Start(initial_force_sigma_per_weight * m * kGravity);
        settled_dt[0] = settled_dt[1] = -1.0;
      }
      for (std::size_t k = first; k < last; ++k) {
        const double dt = s.measured_t[k + 1] - s.measured_t[k];
        for (int g = 0; g < 2; ++g) {
          AxisUpdate& u = updates[k + 1][g];
          if (dt == settled_dt[g]) {
            u = updates[k][g];
            continue;
          }
          u = axes[g].Step(dt);
          const bool repeated = k > first && dt == s.measured_t[k] - s.measured_t[k - 1];
          settled_dt[g] = repeated && Settled(updates[k][g], u) ? dt : -1.0;
        }
      }
    }
  }
}

double NegativeLogLikelihood(const std::vector<Samples>& logs, const CalibrationOptions& options,
                             bool use_voltage, CeilingModel ceiling, const Parameters& theta,
                             const NuisanceNoiseLevels& levels, FilterGains* workspace) {
  FilterGains local;
  FilterGains& gains = workspace ? *workspace : local;
  ComputeFilterGains(logs, levels, theta[static_cast<int>(CalibrationParameter::kMass)], &gains);
  double cost = 0.0;
  const bool ok = ForEachResidual(logs, options, use_voltage, ceiling, theta.data(), &gains,
                                  [&](double r, int, int) { cost += 0.5 * r * r; });
  if (!ok || !std::isfinite(cost)) return kInfinity;
  // The determinants' half, once per axis (x and y share theirs).
  for (std::size_t l = 0; l < logs.size(); ++l) {
    for (const auto& [first, last] : logs[l].segments) {
      for (std::size_t k = first + 1; k <= last; ++k) {
        cost += gains[l][k][0].log_det + 0.5 * gains[l][k][1].log_det;
      }
    }
  }
  return cost;
}

std::array<double, 2> InnovationRms(const std::vector<Samples>& logs,
                                    const CalibrationOptions& options, bool use_voltage,
                                    CeilingModel ceiling, const Parameters& theta,
                                    const FilterGains& gains) {
  // The residuals come per log, segment, sample and axis as (n0, n1): walk
  // the gains in the same order to undo the whitening.
  std::vector<const AxisUpdate*> order;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    for (const auto& [first, last] : logs[l].segments) {
      for (std::size_t k = first + 1; k <= last; ++k) {
        for (int i = 0; i < 3; ++i) order.push_back(&gains[l][k][i == 2]);
      }
    }
  }
  std::size_t next = 0;
  double e0 = 0.0, sums[2] = {0.0, 0.0};
  ForEachResidual(logs, options, use_voltage, ceiling, theta.data(), &gains,
                  [&](double r, int kind, int) {
                    const AxisUpdate& a = *order[next];
                    if (kind == 0) {
                      e0 = r / a.w00;
                      sums[0] += e0 * e0;
                    } else {
                      const double e1 = (r - a.w10 * e0) / a.w11;
                      sums[1] += e1 * e1;
                      ++next;
                    }
                  });
  const double n = std::max<double>(1.0, static_cast<double>(order.size()));
  return {std::sqrt(sums[0] / n), std::sqrt(sums[1] / n)};
}

std::optional<FittedNoiseLevels> FitNoiseLevels(const std::vector<Samples>& logs,
                                                const CalibrationOptions& options, bool use_voltage,
                                                CeilingModel ceiling, const Parameters& theta,
                                                const NuisanceNoiseLevels& start, bool explore,
                                                std::string* message) {
  FilterGains workspace;
  auto cost = [&](const std::vector<double>& v) {
    return NegativeLogLikelihood(logs, options, use_voltage, ceiling, theta, Levels(v), &workspace);
  };
  const double weight = theta[static_cast<int>(CalibrationParameter::kMass)] * kGravity;
  // Floors and ceilings far outside any motion capture, GPS or vehicle.
  const double force_floor = std::log(1e-5 * weight), force_ceiling = std::log(10.0 * weight);
  std::vector<double> lower = {std::log(1e-6), std::log(1e-6), std::log(1e-5), std::log(1e-5)};
  std::vector<double> upper = {std::log(10.0), std::log(10.0), std::log(10.0), std::log(10.0)};
  lower.resize(kNumLevels, force_floor);
  upper.resize(kNumLevels, force_ceiling);
  std::vector<double> from = LogLevels(start);
  for (int i = 0; i < kNumLevels; ++i) from[i] = std::clamp(from[i], lower[i], upper[i]);
  const double before = cost(from);
  // A force that wanders and one that drifts smoothly explain a gust
  // about equally well: the likelihood has a mode for each, so `explore`
  // also starts from either extreme of the two levels and keeps the best.
  std::vector<std::vector<double>> starts = {from};
  if (explore) {
    for (double shift : {-3.0, 3.0}) {
      std::vector<double> x = from;
      for (int walk = 6; walk < 8; ++walk) {  // the walk, then its rate's two after it
        x[walk] = std::clamp(x[walk] + shift, lower[walk], upper[walk]);
        x[walk + 2] = std::clamp(x[walk + 2] - shift, lower[walk + 2], upper[walk + 2]);
      }
      starts.push_back(x);
    }
  }
  std::vector<double> best = from;
  double best_value = before;
  BoxSearchOptions search;
  // Levels to 1 % and the log-likelihood to a thousandth: finer does not
  // move the parameters.
  search.xtol = 1e-2;
  search.ftol = 1e-3;
  search.max_evaluations = 600;
  for (std::vector<double>& x : starts) {
    const BoxSearchResult found = MinimiseInBox(cost, lower, upper, search, &x);
    if (!found.failure.empty()) {
      *message = "the noise levels: " + found.failure;
      return std::nullopt;
    }
    if (found.value < best_value) {
      best_value = found.value;
      best = x;
    }
  }
  return FittedNoiseLevels{Levels(best), before - best_value};
}

}  // namespace proxima::calibration_internal
