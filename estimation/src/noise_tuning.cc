#include "proxima/estimation/noise_tuning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <nlopt.hpp>

#include "axis_kalman_likelihood.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

using L = NoiseLevels;
constexpr int kN = NoiseLevels::kCount;
// 99.9 % quantile of the chi-square with 10 degrees of freedom (a whole
// measurement block [p, v, thrust, roll, pitch, yaw]).
constexpr double kChiSquare10Quantile999 = 29.588;
// A level closer than this to a bound (in ln) is on it.
constexpr double kOnBound = 1e-3;
// Finite-difference step of the Hessian, in ln(level): large enough that the
// differences of weakly identified levels stand above rounding.
constexpr double kHessianStep = 0.1;
// Innovation check: the mean NIS of a channel outside [1/kNisFactor,
// kNisFactor], or a lag-1 autocorrelation beyond kMaxAutocorrelation, is
// inconsistent with the model.
constexpr double kNisFactor = 2.0;
constexpr double kMaxAutocorrelation = 0.5;
// Curvature of the negative log-likelihood in ln(level) below which a
// direction is flat: a 1-sigma factor beyond exp(1 / sqrt(0.01)) = e^10.
constexpr double kFlatCurvature = 0.01;

std::string Printed(const char* format, double a, double b = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

const char* const kChannelNames[6] = {"position x", "position y", "position z",
                                      "velocity x", "velocity y", "velocity z"};

struct Optimum {
  nlopt::result result = nlopt::FAILURE;
  std::string failure;
};

Optimum Maximise(const std::function<double(const std::vector<double>&)>& negative_log_likelihood,
                 const std::vector<double>& lower, const std::vector<double>& upper,
                 int max_evaluations, std::vector<double>* x) {
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(x->size()));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  using Function = std::function<double(const std::vector<double>&)>;
  opt.set_min_objective(
      [](const std::vector<double>& v, std::vector<double>&, void* data) {
        return (*static_cast<const Function*>(data))(v);
      },
      const_cast<Function*>(&negative_log_likelihood));
  opt.set_xtol_abs(1e-3);  // 0.1 % of a level
  opt.set_ftol_abs(1e-3);  // of the log-likelihood: far below its statistical spread
  opt.set_initial_step(0.5);
  opt.set_maxeval(max_evaluations);
  Optimum optimum;
  double value = 0.0;
  try {
    optimum.result = opt.optimize(*x, value);
  } catch (const nlopt::roundoff_limited&) {
    optimum.result = nlopt::ROUNDOFF_LIMITED;  // at the noise floor: keep x
  } catch (const std::exception& e) {
    optimum.failure = std::string("NLopt: ") + e.what();
  }
  return optimum;
}

}  // namespace

bool NoiseTuningOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    *error = message;
    return false;
  };
  if (!(mass > 0.0) || !std::isfinite(mass)) return fail("tuning needs a mass > 0 kg");
  if (!(linear_drag >= 0.0) || !std::isfinite(linear_drag)) {
    return fail("tuning needs a linear drag >= 0 N s/m");
  }
  if (!(dt > 0.0) || !(max_gap > 0.0)) return fail("tuning needs dt > 0 and max_gap > 0 s");
  if (max_samples < 100) return fail("tuning max_samples must be >= 100");
  if (!(chunk_duration > 0.0) || !(burn_in >= 0.0)) {
    return fail("tuning needs chunk_duration > 0 and burn_in >= 0 s");
  }
  if (min_samples < 10 || max_evaluations < 50) {
    return fail("tuning needs min_samples >= 10 and max_evaluations >= 50");
  }
  if (!(identifiability_factor > 1.0)) return fail("identifiability_factor must be > 1");
  return true;
}

NoiseTuningBounds DefaultNoiseTuningBounds(double mass) {
  const double weight = mass * kGravity;
  NoiseTuningBounds b;
  auto set = [&b](int level, double lower, double upper) {
    b.lower[level] = lower;
    b.upper[level] = upper;
  };
  set(L::kPositionXy, 2e-5, 1.0);
  set(L::kPositionZ, 2e-5, 1.0);
  set(L::kVelocityXy, 2e-4, 2.0);
  set(L::kVelocityZ, 2e-4, 2.0);
  set(L::kThrust, 1e-4 * weight, 0.5 * weight);
  set(L::kAttitude, 5e-5, 0.2);
  set(L::kPositionProcess, 1e-5, 0.05);
  set(L::kVelocityProcessXy, 5e-5, 1.0);
  set(L::kVelocityProcessZ, 5e-5, 1.0);
  set(L::kForceProcessXy, 1e-4 * weight, weight);
  set(L::kForceProcessZ, 1e-4 * weight, weight);
  return b;
}

std::string NoiseTuningStatusName(NoiseTuningStatus status) {
  switch (status) {
    case NoiseTuningStatus::kOk:
      return "ok";
    case NoiseTuningStatus::kPoorlyIdentified:
      return "poorly_identified";
    case NoiseTuningStatus::kInconsistent:
      return "inconsistent";
    case NoiseTuningStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

NoiseTuningResult TuneNoiseLevels(const std::vector<double>& times,
                                  const std::vector<TuningMeasurement>& measurements,
                                  const NoiseLevels& start,
                                  const NoiseTuningOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (times.size() != measurements.size()) {
    throw std::invalid_argument("tuning needs one time per measurement");
  }
  for (size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]) || !measurements[k].allFinite()) {
      throw std::invalid_argument("tuning sample " + std::to_string(k) + " is not finite");
    }
  }
  NoiseTuningResult result;
  result.samples = static_cast<int>(times.size());
  result.levels = start;
  result.log_sigma.fill(std::nan(""));
  const internal::AxisKalmanLikelihood likelihood(times, measurements, options);
  const auto& runs = likelihood.likelihood_runs();
  result.segments = static_cast<int>(likelihood.segments().size());
  result.samples_used = likelihood.CountedSamples(runs);
  auto finish = [&](NoiseTuningResult& r) {
    r.solve_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    return r;
  };
  if (result.samples_used < options.min_samples) {
    result.messages.push_back("only " + std::to_string(result.samples_used) +
                              " samples to tune on (after the first " +
                              Printed("%.1f", options.burn_in) +
                              " s of each segment); needs " +
                              std::to_string(options.min_samples));
    return finish(result);
  }

  const NoiseTuningBounds bounds = DefaultNoiseTuningBounds(options.mass);
  std::vector<double> lower(kN), upper(kN), x(kN);
  for (int i = 0; i < kN; ++i) {
    lower[i] = std::log(bounds.lower[i]);
    upper[i] = std::log(bounds.upper[i]);
    x[i] = std::clamp(std::log(start[i]), lower[i], upper[i]);
  }
  auto levels_of = [](const std::vector<double>& v) {
    NoiseLevels l;
    for (int i = 0; i < kN; ++i) l[i] = std::exp(v[i]);
    return l;
  };
  const std::function<double(const std::vector<double>&)> cost =
      [&](const std::vector<double>& v) {
        ++result.evaluations;
        const double ll = likelihood.LogLikelihood(levels_of(v), runs);
        return std::isfinite(ll) ? -ll : std::numeric_limits<double>::max();
      };
  result.initial_log_likelihood = -cost(x);
  const Optimum optimum = Maximise(cost, lower, upper, options.max_evaluations, &x);
  const double best = cost(x);
  if (!optimum.failure.empty() ||
      (optimum.result < 0 && optimum.result != nlopt::ROUNDOFF_LIMITED) ||
      best == std::numeric_limits<double>::max()) {
    result.messages.push_back(optimum.failure.empty() ? "the likelihood could not be maximised"
                                                      : optimum.failure);
    return finish(result);
  }
  result.levels = levels_of(x);
  result.log_likelihood = -best;

  // Uncertainty: the inverse Hessian of the negative log-likelihood over the
  // levels inside their bounds (central differences in ln).
  std::vector<int> free;
  for (int i = 0; i < kN; ++i) {
    if (x[i] <= lower[i] + kOnBound) result.on_bound[i] = -1;
    else if (x[i] >= upper[i] - kOnBound) result.on_bound[i] = 1;
    else free.push_back(i);
  }
  const int nf = static_cast<int>(free.size());
  Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(nf, nf);
  auto shifted = [&](int a, double da, int b, double db) {
    std::vector<double> v = x;
    if (a >= 0) v[free[a]] += da;
    if (b >= 0) v[free[b]] += db;
    return cost(v);
  };
  const double h = kHessianStep;
  std::vector<double> plus(nf), minus(nf);
  for (int a = 0; a < nf; ++a) {
    plus[a] = shifted(a, h, -1, 0.0);
    minus[a] = shifted(a, -h, -1, 0.0);
    hessian(a, a) = (plus[a] - 2.0 * best + minus[a]) / (h * h);
  }
  for (int a = 0; a < nf; ++a) {
    for (int b = a + 1; b < nf; ++b) {
      const double pp = shifted(a, h, b, h), mm = shifted(a, -h, b, -h);
      hessian(a, b) = hessian(b, a) =
          (pp + mm - plus[a] - minus[a] - plus[b] - minus[b] + 2.0 * best) / (2.0 * h * h);
    }
  }
  // Covariance = H^-1 on the directions the data fix; a level with weight in
  // a flat direction (curvature below kFlatCurvature) is not identifiable.
  result.correlation = Eigen::MatrixXd::Constant(kN, kN, std::nan(""));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(hessian);
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(nf, nf);
  std::vector<bool> flat(nf, false);
  for (int e = 0; e < nf; ++e) {
    const double curvature = eigen.eigenvalues()[e];
    const Eigen::VectorXd direction = eigen.eigenvectors().col(e);
    if (curvature > kFlatCurvature) {
      covariance += direction * direction.transpose() / curvature;
      continue;
    }
    for (int a = 0; a < nf; ++a) flat[a] = flat[a] || std::abs(direction[a]) > 0.1;
  }
  for (int a = 0; a < nf; ++a) {
    result.log_sigma[free[a]] = flat[a] ? std::numeric_limits<double>::infinity()
                                        : std::sqrt(std::max(0.0, covariance(a, a)));
    for (int b = 0; b < nf; ++b) {
      if (flat[a] || flat[b]) continue;
      result.correlation(free[a], free[b]) =
          covariance(a, b) / std::sqrt(covariance(a, a) * covariance(b, b));
    }
  }

  // Findings, worst status last.
  NoiseTuningStatus status = NoiseTuningStatus::kOk;
  auto raise = [&status](NoiseTuningStatus s) { status = std::max(status, s); };
  const double max_log_sigma = std::log(options.identifiability_factor);
  for (int a = 0; a < nf; ++a) {
    const int i = free[a];
    if (!(result.log_sigma[i] > max_log_sigma)) continue;
    int partner = -1;
    for (int b = 0; b < nf; ++b) {
      if (b != a && (partner < 0 || std::abs(result.correlation(i, free[b])) >
                                        std::abs(result.correlation(i, partner)))) {
        partner = free[b];
      }
    }
    std::string message =
        std::string(L::Name(i)) +
        (std::isinf(result.log_sigma[i])
             ? " not identifiable (the likelihood is flat along it)"
             : " poorly identified (a factor " +
                   Printed("%.2g", std::exp(result.log_sigma[i])) + " at 1 sigma)");
    if (partner >= 0 && std::isfinite(result.correlation(i, partner))) {
      message += "; correlated " + Printed("%+.2f", result.correlation(i, partner)) +
                 " with " + L::Name(partner);
    }
    result.messages.push_back(message);
    raise(NoiseTuningStatus::kPoorlyIdentified);
  }
  for (int i = 0; i < kN; ++i) {
    if (result.on_bound[i] == 0) continue;
    const bool floor = result.on_bound[i] < 0;
    const std::string message =
        std::string(L::Name(i)) + " on its " + (floor ? "floor " : "ceiling ") +
        Printed("%.3g ", floor ? bounds.lower[i] : bounds.upper[i]) + L::Unit(i) +
        (floor ? ": the data say it is smaller; the floor keeps the estimator well posed"
               : ": the data ask for more noise than is physical (units, outliers?)");
    if (floor) {
      result.notes.push_back(message);
    } else {
      result.messages.push_back(message);
      raise(NoiseTuningStatus::kPoorlyIdentified);
    }
  }
  // The innovation check over every sample.
  likelihood.LogLikelihood(result.levels, likelihood.segments(), &result);
  for (int c = 0; c < 6; ++c) {
    const InnovationCheck& check = result.innovations[c];
    if (check.nis > kNisFactor || check.nis < 1.0 / kNisFactor) {
      result.messages.push_back(std::string(kChannelNames[c]) +
                                " innovations have a normalised variance of " +
                                Printed("%.2f", check.nis) + " (1 expected)");
      raise(NoiseTuningStatus::kInconsistent);
    }
    if (std::abs(check.autocorrelation) > kMaxAutocorrelation) {
      result.messages.push_back(std::string(kChannelNames[c]) +
                                " innovations are correlated (lag-1 " +
                                Printed("%+.2f", check.autocorrelation) +
                                "): the noise is not white, the levels are approximate");
      raise(NoiseTuningStatus::kInconsistent);
    }
  }
  result.status = status;
  return finish(result);
}

EstimatorOptions TunedEstimatorOptions(const EstimatorOptions& base,
                                       const NoiseTuningResult& result) {
  if (!result.usable()) {
    throw std::invalid_argument("the noise tuning failed: its levels are not usable");
  }
  EstimatorOptions tuned = WithNoiseLevels(base, result.levels);
  tuned.loss = RobustLoss::kHuber;
  tuned.loss_scale = std::sqrt(kChiSquare10Quantile999);
  return tuned;
}

}  // namespace proxima
