#include "proxima/estimation/noise_tuning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "axis_kalman_likelihood.h"
#include "proxima/estimation/box_search.h"
#include "proxima/models/constants.h"
#include "proxima/models/information.h"
#include "proxima/models/string_printf.h"
#include "tuning_findings.h"
#include "tuning_samples.h"

namespace proxima {
namespace {

using L = NoiseLevels;
constexpr int kN = NoiseLevels::kCount;
// 99.9 % quantile of the chi-square with 10 degrees of freedom (a whole
// measurement block [p, v, thrust, roll, pitch, yaw]).
constexpr double kChiSquare10Quantile999 = 29.588;
// A parameter closer than this to a bound (in ln) is on it.
constexpr double kOnBound = 1e-3;
// Finite-difference step of the Hessian, in ln: large enough that the
// differences of weakly identified levels stand above rounding.
constexpr double kHessianStep = 0.1;
// Curvature of the negative log-likelihood in ln below which a direction
// is flat: a 1-sigma factor beyond exp(1 / sqrt(0.01)) = e^10.
constexpr double kFlatCurvature = 0.01;
constexpr double kStartTimeConstant = 1.0;  // [s]

// The fitted drag per unit mass is searched in [0, this] [1/s]: real
// multirotors have 0.1 to 0.5 along the rotor plane and less across it; a
// fit on this ceiling explains something else (a set-point thrust's lag,
// a force the model lacks) and is not kept.
constexpr double kMaxDragPerMass = 1.0;
// A fitted drag coefficient is kept where it is more than this many
// standard deviations from zero.
constexpr double kDragSignificance = 2.0;
// A drag coefficient is fitted only where the flight's RMS speed along it
// is this many times the velocity's noise: on a hover the measured
// velocity is mostly noise, and a drag on it fits the noise.
constexpr double kDragExcitation = 10.0;

// The RMS speed of the samples' measured velocity along the rotor plane
// (0) and the body z axis (1) [m/s].
std::array<double, 2> DragSpeeds(const internal::TuningSamples& samples) {
  double sums[2] = {0.0, 0.0};
  int n = 0;
  for (const internal::TuningSamples::Sample& s : samples.samples()) {
    if (!s.has_velocity) continue;
    double axial = 0.0, squared = 0.0;
    for (int i = 0; i < 3; ++i) {
      axial += s.body_z[i] * s.velocity[i];
      squared += s.velocity[i] * s.velocity[i];
    }
    sums[0] += std::max(0.0, squared - axial * axial);
    sums[1] += axial * axial;
    ++n;
  }
  if (n == 0) return {0.0, 0.0};
  return {std::sqrt(sums[0] / n), std::sqrt(sums[1] / n)};
}

// A parameter vector: ln of the fitted levels, then ln(tau) for
// Gauss-Markov, then the fitted rotor drag components per unit mass
// (0 horizontal, 1 vertical) [1/s].
struct Parameterisation {
  std::vector<int> levels;
  bool time_constant = false;
  std::vector<int> drag_components;
  double mass = 1.0;

  NoiseLevels LevelsOf(const std::vector<double>& v, NoiseLevels base) const {
    for (size_t j = 0; j < levels.size(); ++j) base[levels[j]] = std::exp(v[j]);
    return base;
  }
  double TimeConstantOf(const std::vector<double>& v) const {
    return time_constant ? std::exp(v[levels.size()]) : kStartTimeConstant;
  }
  size_t FirstDrag() const { return levels.size() + (time_constant ? 1 : 0); }
  RotorDrag DragOf(const std::vector<double>& v, RotorDrag base) const {
    for (size_t j = 0; j < drag_components.size(); ++j) {
      (drag_components[j] == 0 ? base.horizontal : base.vertical) = mass * v[FirstDrag() + j];
    }
    return base;
  }
};

// One force model's likelihood over its parameter vector.
struct Candidate : Parameterisation {
  ForceModel model = ForceModel::kRandomWalk;
  std::vector<double> x, lower, upper;
  // Negative log-likelihood over the likelihood's runs, or with `check`
  // over every sample, filling the innovation check.
  std::function<double(const std::vector<double>&, NoiseTuningResult* check)> cost;
  double log_likelihood = -std::numeric_limits<double>::infinity();
  int evaluations = 0;
  std::string failure;
};

// Where a candidate's levels sit: -1 on the floor, +1 on the ceiling.
internal::LevelBounds LevelBoundsOf(const Candidate& c) {
  internal::LevelBounds bounds{};
  for (size_t j = 0; j < c.levels.size(); ++j) {
    if (c.x[j] <= c.lower[j] + kOnBound) bounds[c.levels[j]] = -1;
    if (c.x[j] >= c.upper[j] - kOnBound) bounds[c.levels[j]] = 1;
  }
  return bounds;
}

std::vector<int> LevelsOnCeiling(const Candidate& c) {
  const internal::LevelBounds bounds = LevelBoundsOf(c);
  std::vector<int> levels;
  for (int i = 0; i < kN; ++i) {
    if (bounds[i] > 0) levels.push_back(i);
  }
  return levels;
}

// The likelihood of a model with NA states per axis; `make(tau)` builds it.
// The drag components listed are fitted from `start_drag`.
template <int NA, int NB, class MakeModel>
Candidate MakeCandidate(ForceModel model, const internal::TuningSamples& samples,
                        const NoiseTuningOptions& options, const NoiseLevels& start,
                        const std::vector<int>& drag_components, const RotorDrag& start_drag,
                        MakeModel make) {
  Candidate c;
  c.model = model;
  c.mass = options.mass;
  for (int i = 0; i < kN; ++i) {
    const bool rate = i == L::kForceRateProcessXy || i == L::kForceRateProcessZ;
    const bool held = std::find(options.held_levels.begin(), options.held_levels.end(), i) !=
                      options.held_levels.end();
    if ((!rate || NA == 4) && !held) c.levels.push_back(i);
  }
  c.time_constant = model == ForceModel::kGaussMarkov;
  const NoiseTuningBounds bounds = DefaultNoiseTuningBounds(options.mass);
  for (int i : c.levels) {
    c.lower.push_back(std::log(bounds.lower[i]));
    c.upper.push_back(std::log(bounds.upper[i]));
    c.x.push_back(std::clamp(std::log(start[i]), c.lower.back(), c.upper.back()));
  }
  if (c.time_constant) {
    c.lower.push_back(std::log(bounds.min_time_constant));
    c.upper.push_back(std::log(bounds.max_time_constant));
    c.x.push_back(std::log(kStartTimeConstant));
  }
  c.drag_components = drag_components;
  for (int component : drag_components) {
    c.lower.push_back(0.0);
    c.upper.push_back(kMaxDragPerMass);
    const double k = component == 0 ? start_drag.horizontal : start_drag.vertical;
    c.x.push_back(std::clamp(k / options.mass, 0.0, kMaxDragPerMass));
  }
  auto likelihood = std::make_shared<internal::AxisKalmanLikelihood<NA, NB>>(samples, options);
  // The discretisation is redone only when tau changes.
  auto discretised = std::make_shared<double>(std::nan(""));
  const Parameterisation parameters = c;
  c.cost = [likelihood, discretised, parameters, make, start, drag = options.drag, &samples](
               const std::vector<double>& v, NoiseTuningResult* check) {
    const double tau = parameters.TimeConstantOf(v);
    if (tau != *discretised) {
      if (!likelihood->SetModel(make(tau))) return std::numeric_limits<double>::max();
      *discretised = tau;
    }
    const double ll =
        likelihood->LogLikelihood(parameters.LevelsOf(v, start), parameters.DragOf(v, drag),
                                  check ? samples.segments() : samples.likelihood_runs(), check);
    return std::isfinite(ll) ? -ll : std::numeric_limits<double>::max();
  };
  return c;
}

// The candidate of a force model (its functor and states per axis).
Candidate MakeModelCandidate(ForceModel model, const internal::TuningSamples& samples,
                             const NoiseTuningOptions& options, const NoiseLevels& start,
                             const std::vector<int>& drag_components = {},
                             const RotorDrag& start_drag = {}) {
  switch (model) {
    case ForceModel::kForceRate:
      return MakeCandidate<4, 0>(model, samples, options, start, drag_components, start_drag,
                                 [](double) { return ForceRateModel(); });
    case ForceModel::kGaussMarkov:
      return MakeCandidate<3, 0>(model, samples, options, start, drag_components, start_drag,
                                 [](double tau) { return GaussMarkovForceModel{tau}; });
    case ForceModel::kRandomWalk:
      break;
  }
  // The accelerometer's model has the random walk only (IsValid).
  if (options.accelerometer) {
    return MakeCandidate<3, 1>(model, samples, options, start, drag_components, start_drag,
                               [](double) { return TranslationalModel(); });
  }
  return MakeCandidate<3, 0>(model, samples, options, start, drag_components, start_drag,
                             [](double) { return TranslationalModel(); });
}

// Maximises a candidate's likelihood from its start, then from there with
// a small trust region, then once more with the large radius and the small
// one from the point found, and again while the small one gains more than
// a tenth of a likelihood unit: BOBYQA's runs can stop early in the flat
// valleys of weakly identified levels (on a Force-NMPC flight's force-rate
// fit, whose attitude level the data barely fix, the second large step
// gained 9.7 units and kept the force-rate level off its floor); then
// puts levels left near a bound onto it where that is as likely.
void Maximise(int max_evaluations, Candidate* c) {
  BoxSearchOptions search;
  search.initial_steps = {0.5, 0.05, 0.5, 0.05};
  search.restart_gain = 0.1;
  search.xtol = 1e-3;  // 0.1 % of a level
  search.ftol = 1e-3;  // of the log-likelihood: far below its statistical spread
  search.max_evaluations = std::max(1, max_evaluations - c->evaluations);
  const BoxSearchResult found =
      MinimiseInBox([c](const std::vector<double>& v) { return c->cost(v, nullptr); }, c->lower,
                    c->upper, search, &c->x);
  c->evaluations += found.evaluations;
  c->failure = found.failure;
  double best = c->cost(c->x, nullptr);
  ++c->evaluations;
  // A parameter the search left within the Hessian's step of a bound goes
  // onto it where the bound is as likely (within ftol): in a flat valley
  // BOBYQA stops wherever its last step fell, and whether such a level
  // reads "on its floor" or "poorly identified" should not hang on that.
  for (size_t j = 0; j < c->x.size() && best != std::numeric_limits<double>::max(); ++j) {
    for (const double bound : {c->lower[j], c->upper[j]}) {
      const double distance = std::abs(c->x[j] - bound);
      if (distance == 0.0 || distance >= kHessianStep) continue;
      std::vector<double> v = c->x;
      v[j] = bound;
      const double at_bound = c->cost(v, nullptr);
      ++c->evaluations;
      if (at_bound <= best + search.ftol) {
        c->x = std::move(v);
        best = at_bound;
      }
    }
  }
  if (best == std::numeric_limits<double>::max()) {
    if (c->failure.empty()) c->failure = "the likelihood could not be evaluated";
  } else {
    c->log_likelihood = -best;
  }
}

// Maximise, and for the force-rate model once more from the point found
// with the force's random walk moved to its rate's (the force's level on
// its floor, the rate's at least the force's over kForceRateNoiseTime, as
// WithForceModel converts), keeping the better: the model explains a
// wandering force two ways, the likelihood has a basin for each, and
// BOBYQA ends in the one nearer its start (on a Force-NMPC flight's z axis
// the force's walk, 9.7 likelihood units below the rate's).
void MaximiseCandidate(int max_evaluations, Candidate* c) {
  Maximise(max_evaluations, c);
  if (c->model != ForceModel::kForceRate || !c->failure.empty()) return;
  auto index_of = [c](int level) {
    const auto it = std::find(c->levels.begin(), c->levels.end(), level);
    return it == c->levels.end() ? -1 : static_cast<int>(it - c->levels.begin());
  };
  Candidate rate_basin = *c;
  bool moved = false;
  for (const auto& [force_level, rate_level] :
       {std::pair{L::kForceProcessXy, L::kForceRateProcessXy},
        std::pair{L::kForceProcessZ, L::kForceRateProcessZ}}) {
    const int force = index_of(force_level), rate = index_of(rate_level);
    if (force < 0 || rate < 0 || c->x[force] <= c->lower[force] + kOnBound) continue;
    const double converted = c->x[force] - std::log(kForceRateNoiseTime);
    rate_basin.x[rate] =
        std::clamp(std::max(c->x[rate], converted), c->lower[rate], c->upper[rate]);
    rate_basin.x[force] = c->lower[force];
    moved = true;
  }
  if (!moved) return;
  rate_basin.evaluations = 0;
  Maximise(max_evaluations - c->evaluations, &rate_basin);
  c->evaluations += rate_basin.evaluations;
  if (rate_basin.failure.empty() && rate_basin.log_likelihood > c->log_likelihood) {
    c->x = rate_basin.x;
    c->log_likelihood = rate_basin.log_likelihood;
  }
}

// The inverse Hessian of the negative log-likelihood over the parameters
// inside their bounds (central differences in ln), as log-sigmas and
// correlations of the result's levels; flat directions give infinity.
void Uncertainty(Candidate& c, NoiseTuningResult* result) {
  const int n = static_cast<int>(c.x.size());
  std::vector<int> free;
  std::vector<int> on_bound(n, 0);
  for (int j = 0; j < n; ++j) {
    if (c.x[j] <= c.lower[j] + kOnBound)
      on_bound[j] = -1;
    else if (c.x[j] >= c.upper[j] - kOnBound)
      on_bound[j] = 1;
    else
      free.push_back(j);
  }
  const int nf = static_cast<int>(free.size());
  const double best = -c.log_likelihood, h = kHessianStep;
  auto shifted = [&](int a, double da, int b, double db) {
    std::vector<double> v = c.x;
    if (a >= 0) v[free[a]] += da;
    if (b >= 0) v[free[b]] += db;
    ++c.evaluations;
    return c.cost(v, nullptr);
  };
  Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(nf, nf);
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
  FlatDirectionRule rule;
  rule.min_curvature = kFlatCurvature;
  const InformationAnalysis analysis = AnalyseInformation(hessian, rule);
  const Eigen::MatrixXd& covariance = analysis.covariance;
  const std::vector<bool>& flat = analysis.flat;
  // Parameter j of the candidate is level c.levels[j], tau (index kN here)
  // or a drag component (kN + 1 + component).
  const int first_drag = static_cast<int>(c.FirstDrag());
  auto level_of = [&c, first_drag](int j) {
    if (j < static_cast<int>(c.levels.size())) return c.levels[j];
    return j < first_drag ? kN : kN + 1 + c.drag_components[j - first_drag];
  };
  result->correlation = Eigen::MatrixXd::Constant(kN, kN, std::nan(""));
  result->log_sigma.fill(std::nan(""));
  result->drag_sigma.fill(std::nan(""));
  result->on_bound = LevelBoundsOf(c);
  for (int a = 0; a < nf; ++a) {
    const int i = level_of(free[a]);
    const double sigma = flat[a] ? std::numeric_limits<double>::infinity()
                                 : std::sqrt(std::max(0.0, covariance(a, a)));
    if (i == kN) {
      result->time_constant_log_sigma = sigma;
      continue;
    }
    if (i > kN) {
      result->drag_sigma[i - kN - 1] = c.mass * sigma;
      continue;
    }
    result->log_sigma[i] = sigma;
    for (int b = 0; b < nf; ++b) {
      const int k = level_of(free[b]);
      if (flat[a] || flat[b] || k >= kN) continue;
      result->correlation(i, k) = covariance(a, b) / std::sqrt(covariance(a, a) * covariance(b, b));
    }
  }
}

// Fits the rotor drag with the chosen model's levels, from its maximum:
// the coefficients the flight excites (kDragExcitation), then again
// without those within kDragSignificance sigmas of zero or on the search's
// ceiling. Returns the fit where the drag lowers the BIC below `chosen`'s
// (its uncertainty then in `result`), else nullopt; either way `result`
// gets a note of what was left out and why.
std::optional<Candidate> FitDrag(const Candidate& chosen, const internal::TuningSamples& samples,
                                 const NoiseTuningOptions& options, const NoiseLevels& first,
                                 double log_n, NoiseTuningResult* result) {
  const char* const names[2] = {"horizontal", "vertical"};
  const double held[2] = {options.drag.horizontal, options.drag.vertical};
  auto bic = [log_n](const Candidate& c) {
    return -2.0 * c.log_likelihood + static_cast<double>(c.x.size()) * log_n;
  };
  auto add = [](std::string* list, const std::string& item) {
    *list += (list->empty() ? "" : ", ") + item;
  };
  NoiseLevels levels = chosen.LevelsOf(chosen.x, first);
  // The components left out: not excited by the flight, within 2 sigma of
  // zero, or on the search's ceiling (which explains something else: a
  // set-point thrust's lag, a force the model lacks).
  std::string unexcited, unidentified, implausible, found;
  std::vector<int> components;
  const std::array<double, 2> speeds = DragSpeeds(samples);
  const double velocity_noise = std::max(levels[L::kVelocityXy], levels[L::kVelocityZ]);
  for (int component : {0, 1}) {
    if (speeds[component] >= kDragExcitation * velocity_noise) {
      components.push_back(component);
    } else {
      add(&unexcited,
          StringPrintf("%s (RMS speed along it %.2g m/s)", names[component], speeds[component]));
    }
  }
  std::optional<Candidate> accepted;
  NoiseTuningResult with_drag;
  while (!components.empty()) {
    Candidate c =
        MakeModelCandidate(chosen.model, samples, options, levels, components, options.drag);
    if (c.time_constant) c.x[c.levels.size()] = chosen.x[chosen.levels.size()];
    MaximiseCandidate(options.max_evaluations, &c);
    result->evaluations += c.evaluations;
    if (!c.failure.empty()) {
      result->notes.push_back("rotor drag not fitted (" + c.failure + ")");
      return std::nullopt;
    }
    with_drag = *result;
    const int evaluations_before = c.evaluations;
    Uncertainty(c, &with_drag);
    result->evaluations += c.evaluations - evaluations_before;
    std::vector<int> identified;
    found.clear();
    for (size_t j = 0; j < components.size(); ++j) {
      const int component = components[j];
      const double k = c.mass * c.x[c.FirstDrag() + j], sigma = with_drag.drag_sigma[component];
      if (c.x[c.FirstDrag() + j] >= kMaxDragPerMass - kOnBound) {
        add(&implausible, names[component]);
      } else if (std::isfinite(sigma) && k > kDragSignificance * sigma) {
        identified.push_back(component);
        add(&found, StringPrintf("%s %.3g N s/m (+- %.2g, 1 sigma)", names[component], k, sigma));
      } else {
        add(&unidentified,
            StringPrintf("%s (held at %.3g N s/m)", names[component], held[component]));
      }
    }
    if (identified.size() < components.size()) {
      components = identified;
      levels = c.LevelsOf(c.x, first);
      continue;
    }
    if (const std::vector<int> ceiling = LevelsOnCeiling(c); !ceiling.empty()) {
      result->notes.push_back("rotor drag " + found + " puts " +
                              internal::DescribeLevels(ceiling, c.LevelsOf(c.x, first)) +
                              " on the ceiling: not in the model");
    } else if (bic(c) < bic(chosen)) {
      accepted = std::move(c);
    } else {
      result->notes.push_back("rotor drag " + found + " does not lower the BIC: not in the model");
    }
    break;
  }
  if (accepted) {
    with_drag.evaluations = result->evaluations;
    with_drag.notes = result->notes;
    *result = std::move(with_drag);
    result->notes.push_back("rotor drag fitted: " + found);
  }
  if (!implausible.empty()) {
    result->notes.push_back(StringPrintf(
        "rotor drag %s on the search's ceiling (%.3g N s/m, 1/s times the mass): not a rotor "
        "drag, left out",
        implausible.c_str(), kMaxDragPerMass * options.mass));
  }
  if (!unidentified.empty()) {
    result->notes.push_back("rotor drag " + unidentified + " not identifiable on this log");
  }
  if (!unexcited.empty()) {
    result->notes.push_back(StringPrintf(
        "rotor drag %s not excited by this flight (under %.0f times the velocity's noise, %.2g "
        "m/s): held at the vehicle's",
        unexcited.c_str(), kDragExcitation, velocity_noise));
  }
  return accepted;
}

}  // namespace

bool NoiseTuningOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    *error = message;
    return false;
  };
  if (!(mass > 0.0) || !std::isfinite(mass)) return fail("tuning needs a mass > 0 kg");
  if (accelerometer) {
    for (double level :
         {accelerometer->specific_force, accelerometer->bias_walk, accelerometer->initial_bias}) {
      if (!(level > 0.0) || !std::isfinite(level)) {
        return fail("tuning needs accelerometer noise levels > 0");
      }
    }
    for (ForceModel model : force_models) {
      if (const std::string conflict = EstimatorModel{model, true}.Conflict(); !conflict.empty()) {
        return fail(conflict);
      }
    }
  }
  if (!drag.IsValid(error)) return false;
  if (!(dt > 0.0) || !(max_gap > 0.0)) return fail("tuning needs dt > 0 and max_gap > 0 s");
  if (max_samples < 100) return fail("tuning max_samples must be >= 100");
  if (!(chunk_duration > 0.0) || !(burn_in >= 0.0)) {
    return fail("tuning needs chunk_duration > 0 and burn_in >= 0 s");
  }
  if (min_samples < 10 || max_evaluations < 50) {
    return fail("tuning needs min_samples >= 10 and max_evaluations >= 50");
  }
  if (!(identifiability_factor > 1.0)) return fail("identifiability_factor must be > 1");
  if (force_models.empty()) return fail("tuning needs at least one force model");
  for (int level : held_levels) {
    if (level < 0 || level >= L::kCount) {
      return fail("held level " + std::to_string(level) + " is not a NoiseLevels::Level");
    }
  }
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
  set(L::kForceRateProcessXy, 1e-5 * weight, 10.0 * weight);
  set(L::kForceRateProcessZ, 1e-5 * weight, 10.0 * weight);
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
                                  const NoiseLevels& start, const NoiseTuningOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (times.size() != measurements.size()) {
    throw std::invalid_argument("tuning needs one time per measurement");
  }
  for (size_t k = 0; k < times.size(); ++k) {
    // Position, velocity or specific force may be absent (all three NaN):
    // between a multi-rate log's fixes, without an accelerometer. The
    // inputs must be finite.
    const TuningMeasurement& y = measurements[k];
    auto block = [&y](int first) {
      const auto b = y.segment<3>(first);
      return b.allFinite() || b.array().isNaN().all();
    };
    if (!std::isfinite(times[k]) || !y.segment<4>(6).allFinite() || !block(0) || !block(3) ||
        !block(10)) {
      throw std::invalid_argument(
          "tuning sample " + std::to_string(k) +
          " is not finite (an absent position, velocity or specific force is all NaN)");
    }
  }
  NoiseTuningResult result;
  result.samples = static_cast<int>(times.size());
  result.levels = start;
  result.drag = options.drag;
  result.log_sigma.fill(std::nan(""));
  result.drag_sigma.fill(std::nan(""));
  const internal::TuningSamples samples(times, measurements, options);
  result.segments = static_cast<int>(samples.segments().size());
  result.samples_used = samples.CountedSamples(samples.likelihood_runs());
  auto finish = [&]() {
    result.solve_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    return result;
  };
  if (result.samples_used < options.min_samples) {
    result.messages.push_back(StringPrintf(
        "only %d samples to tune on (after the first %.1f s of each segment); needs %d",
        result.samples_used, options.burn_in, options.min_samples));
    return finish();
  }

  // One candidate per force model, the force rate's levels started from
  // the force's (as WithForceModel) where the start has none.
  NoiseLevels first = start;
  if (!(first[L::kForceRateProcessXy] > 0.0)) {
    first[L::kForceRateProcessXy] = start[L::kForceProcessXy] / kForceRateNoiseTime;
    first[L::kForceRateProcessZ] = start[L::kForceProcessZ] / kForceRateNoiseTime;
  }
  std::vector<Candidate> candidates;
  for (const ForceModel model : options.force_models) {
    candidates.push_back(MakeModelCandidate(model, samples, options, first));
  }
  result.initial_log_likelihood = -candidates.front().cost(candidates.front().x, nullptr);
  // The random walk first where other models are fitted too: they nest it
  // (the force rate with its rate's walk on the floor, Gauss-Markov with a
  // long tau), so they start from its maximum, the rate's level on its
  // floor and tau on its ceiling: far fewer evaluations than from the
  // preset (the force rate's second basin is still tried, MaximiseCandidate).
  std::vector<Candidate*> pending;
  for (Candidate& c : candidates) pending.push_back(&c);
  const auto random_walk =
      std::find_if(candidates.begin(), candidates.end(),
                   [](const Candidate& c) { return c.model == ForceModel::kRandomWalk; });
  if (random_walk != candidates.end() && candidates.size() > 1) {
    MaximiseCandidate(options.max_evaluations, &*random_walk);
    pending.erase(std::find(pending.begin(), pending.end(), &*random_walk));
    if (random_walk->failure.empty()) {
      NoiseLevels nested = random_walk->LevelsOf(random_walk->x, first);
      const NoiseTuningBounds bounds = DefaultNoiseTuningBounds(options.mass);
      for (int rate : {L::kForceRateProcessXy, L::kForceRateProcessZ}) {
        nested[rate] = bounds.lower[rate];
      }
      for (Candidate* c : pending) {
        const int evaluations = c->evaluations;
        *c = MakeModelCandidate(c->model, samples, options, nested);
        c->evaluations = evaluations;
        if (c->time_constant) c->x[c->levels.size()] = c->upper[c->levels.size()];
      }
    }
  }
  if (options.parallel && pending.size() > 1) {
    std::vector<std::future<void>> fits;
    for (Candidate* c : pending) {
      fits.push_back(std::async(std::launch::async,
                                [c, &options] { MaximiseCandidate(options.max_evaluations, c); }));
    }
    for (auto& f : fits) f.get();
  } else {
    for (Candidate* c : pending) MaximiseCandidate(options.max_evaluations, c);
  }

  // The lowest BIC of the models that fit: none with a level on its ceiling.
  const double log_n = std::log(static_cast<double>(result.samples_used));
  for (Candidate& c : candidates) {
    ForceModelFit fit;
    fit.model = c.model;
    fit.fitted = c.failure.empty();
    fit.log_likelihood = c.log_likelihood;
    fit.parameters = static_cast<int>(c.x.size());
    fit.bic = -2.0 * c.log_likelihood + fit.parameters * log_n;
    if (fit.fitted) {
      fit.levels_on_ceiling = LevelsOnCeiling(c);
      NoiseTuningResult check;
      c.cost(c.x, &check);
      ++c.evaluations;
      fit.innovations = check.innovations;
      fit.consistent = internal::JudgeInnovations(check.innovations, LevelBoundsOf(c)).consistent();
    }
    result.fits.push_back(fit);
    result.evaluations += c.evaluations;
  }
  const internal::ForceModelChoice choice =
      internal::ChooseForceModel(result.fits, DefaultNoiseTuningBounds(options.mass));
  if (choice.index < 0) {
    // Every optimisation failed (the first one's reason), or no fit fits.
    const bool any_fitted = std::any_of(result.fits.begin(), result.fits.end(),
                                        [](const ForceModelFit& f) { return f.fitted; });
    result.messages.push_back(any_fitted ? choice.failure : candidates.front().failure);
    return finish();
  }
  Candidate* chosen = &candidates[choice.index];
  result.notes.insert(result.notes.end(), choice.notes.begin(), choice.notes.end());
  const int evaluations_before = chosen->evaluations;
  Uncertainty(*chosen, &result);
  result.evaluations += chosen->evaluations - evaluations_before;
  std::optional<Candidate> with_drag;
  if (options.fit_drag) {
    with_drag = FitDrag(*chosen, samples, options, first, log_n, &result);
    if (with_drag) chosen = &*with_drag;
  }
  result.force_model = chosen->model;
  result.force_time_constant = chosen->TimeConstantOf(chosen->x);
  result.levels = chosen->LevelsOf(chosen->x, first);
  result.drag = chosen->DragOf(chosen->x, options.drag);
  result.log_likelihood = chosen->log_likelihood;
  chosen->cost(chosen->x, &result);  // the innovation check over every sample
  result.status = internal::Findings(chosen->levels, options, &result);
  return finish();
}

EstimatorOptions TunedEstimatorOptions(const EstimatorOptions& base,
                                       const NoiseTuningResult& result) {
  if (!result.usable()) {
    throw std::invalid_argument("the noise tuning failed: its levels are not usable");
  }
  EstimatorOptions with_model = WithForceModel(base, result.force_model);
  with_model.force_time_constant = result.force_time_constant;
  EstimatorOptions tuned = WithNoiseLevels(with_model, result.levels);
  tuned.loss = RobustLoss::kHuber;
  tuned.loss_scale = std::sqrt(kChiSquare10Quantile999);
  return tuned;
}

}  // namespace proxima
