// Drives NLopt over the calibration objective and turns the optimum into
// values, uncertainty and an identifiability verdict.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <ceres/jet.h>
#include <Eigen/LU>
#include <nlopt.hpp>

#include "calibration_objective.h"
#include "prediction_error.h"
#include "proxima/datasets/hover_throttle.h"
#include "proxima/models/constants.h"
#include "proxima/models/information.h"
#include "proxima/models/name_table.h"
#include "proxima/models/thrust_model.h"

namespace proxima {
namespace {

using calibration_internal::FilterGains;
using calibration_internal::ForEachResidual;
using calibration_internal::Samples;
using Jet = ceres::Jet<double, kNumCalibrationParameters>;

constexpr double kIdentifiabilityRatio = 1e-9;  // of the smallest to the largest eigenvalue
// A fitted parameter whose 1-sigma uncertainty exceeds this share of its
// value is not determined by the logs.
constexpr double kMaxRelativeSigma = 0.5;
// The hover shortcut ignores samples closer to a ceiling than this, where
// the ceiling adds up to 0.5 % of thrust (momentum form, alpha 1.6, rotors
// of 12 cm) [m].
constexpr double kHoverMinCeilingDistance = 0.4;
// Prediction error: noise-level and parameter fits alternate until the
// levels raise the log-likelihood by less than this (half a unit: the
// levels' own 1-sigma region), at most kMaxNoiseRounds times.
constexpr double kNoiseLevelsSettled = 0.5;
constexpr int kMaxNoiseRounds = 10;

const NameTable<CalibrationParameter> kParameterNames = {
    {"mass", CalibrationParameter::kMass},
    {"max_thrust", CalibrationParameter::kMaxThrust},
    {"thrust_curve", CalibrationParameter::kThrustCurve},
    {"drag_horizontal", CalibrationParameter::kDragHorizontal},
    {"drag_vertical", CalibrationParameter::kDragVertical},
    {"ceiling_alpha", CalibrationParameter::kCeilingAlpha}};
const NameTable<CalibrationObjective> kObjectiveNames = {
    {"output-error", CalibrationObjective::kOutputError},
    {"equation-error", CalibrationObjective::kEquationError},
    {"prediction-error", CalibrationObjective::kPredictionError}};
const NameTable<CalibrationAlgorithm> kAlgorithmNames = {{"slsqp", CalibrationAlgorithm::kSlsqp},
                                                         {"lbfgs", CalibrationAlgorithm::kLbfgs},
                                                         {"bobyqa", CalibrationAlgorithm::kBobyqa}};

int Index(CalibrationParameter p) { return static_cast<int>(p); }
std::string NameOfParameter(int index) {
  return NameOf(static_cast<CalibrationParameter>(index), kParameterNames);
}

// The parameters as Jets, one derivative direction each.
void ParameterJets(const std::array<double, kNumCalibrationParameters>& theta, Jet* jets) {
  for (int i = 0; i < kNumCalibrationParameters; ++i) jets[i] = Jet(theta[i], i);
}

// The objective over the free parameters, scaled to O(1) for NLopt.
class Objective {
 public:
  Objective(const std::vector<Samples>& logs, const CalibrationOptions& options,
            std::vector<int> free, bool use_voltage, CeilingModel ceiling)
      : logs_(logs),
        options_(options),
        free_(std::move(free)),
        use_voltage_(use_voltage),
        ceiling_(ceiling) {
    for (int i = 0; i < kNumCalibrationParameters; ++i) theta_[i] = options.parameters[i].value;
    for (int i : free_) {
      const ParameterSpec& s = options.parameters[i];
      const double typical = std::abs(s.value) > 1e-6
                                 ? std::abs(s.value)
                                 : 0.1 * std::max(std::abs(s.lower), std::abs(s.upper));
      scale_.push_back(std::max(typical, 1e-6));
    }
  }

  std::vector<double> Scaled(const std::array<double, kNumCalibrationParameters>& theta) const {
    std::vector<double> x;
    for (std::size_t j = 0; j < free_.size(); ++j) x.push_back(theta[free_[j]] / scale_[j]);
    return x;
  }
  std::array<double, kNumCalibrationParameters> Theta(const std::vector<double>& x) const {
    std::array<double, kNumCalibrationParameters> theta = theta_;
    for (std::size_t j = 0; j < free_.size(); ++j) theta[free_[j]] = x[j] * scale_[j];
    return theta;
  }
  const std::vector<double>& scale() const { return scale_; }
  // The prediction-error objective's filter (nullptr for the others); a
  // new one rescales the cost.
  void SetFilter(const FilterGains* filter) {
    filter_ = filter;
    normalizer_ = 0.0;
  }

  // 1/2 sum r^2 (data and priors) relative to its value at the first
  // point (SLSQP stalls on costs of 1e6), the gradient in scaled variables.
  double operator()(const std::vector<double>& x, std::vector<double>& gradient) {
    ++evaluations_;
    const double cost = Cost(x, gradient);
    if (normalizer_ == 0.0) normalizer_ = cost > 0.0 && cost < kHuge ? cost : 1.0;
    for (double& g : gradient) g /= normalizer_;
    return cost / normalizer_;
  }

  double Cost(const std::vector<double>& x, std::vector<double>& gradient) const {
    const std::array<double, kNumCalibrationParameters> theta = Theta(x);
    if (gradient.empty()) {
      double cost = 0.0;
      const bool ok = ForEachResidual(logs_, options_, use_voltage_, ceiling_, theta.data(),
                                      filter_, [&](double r, int, int) { cost += 0.5 * r * r; });
      return ok ? cost + PriorCost(theta, nullptr) : kHuge;
    }
    Jet jets[kNumCalibrationParameters];
    ParameterJets(theta, jets);
    double cost = 0.0;
    Eigen::Matrix<double, kNumCalibrationParameters, 1> g =
        Eigen::Matrix<double, kNumCalibrationParameters, 1>::Zero();
    const bool ok = ForEachResidual(logs_, options_, use_voltage_, ceiling_, jets, filter_,
                                    [&](const Jet& r, int, int) {
                                      cost += 0.5 * r.a * r.a;
                                      g += r.a * r.v;
                                    });
    cost += PriorCost(theta, &g);
    for (std::size_t j = 0; j < free_.size(); ++j) gradient[j] = ok ? g[free_[j]] * scale_[j] : 0.0;
    return ok ? cost : kHuge;
  }

  // Over the free parameters (unscaled): the Gauss-Newton information
  // J^T J (priors included), and the spread of the per-segment scores
  // sum_seg (sum r grad r)(sum r grad r)^T for the cluster-robust
  // covariance; the data's sum of squares and count per residual kind.
  void Information(const std::array<double, kNumCalibrationParameters>& theta,
                   Eigen::MatrixXd* information, Eigen::MatrixXd* score_spread, double sums[2],
                   int counts[2]) const {
    using Matrix = Eigen::Matrix<double, kNumCalibrationParameters, kNumCalibrationParameters>;
    using Vector = Eigen::Matrix<double, kNumCalibrationParameters, 1>;
    Jet jets[kNumCalibrationParameters];
    ParameterJets(theta, jets);
    Matrix h = Matrix::Zero(), spread = Matrix::Zero();
    Vector score = Vector::Zero();
    int current = 0;
    ForEachResidual(logs_, options_, use_voltage_, ceiling_, jets, filter_,
                    [&](const Jet& r, int kind, int segment) {
                      if (segment != current) {
                        spread += score * score.transpose();
                        score.setZero();
                        current = segment;
                      }
                      h += r.v * r.v.transpose();
                      score += r.a * r.v;
                      sums[kind] += r.a * r.a;
                      ++counts[kind];
                    });
    spread += score * score.transpose();
    const int n = static_cast<int>(free_.size());
    information->resize(n, n);
    score_spread->resize(n, n);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        (*information)(a, b) = h(free_[a], free_[b]);
        (*score_spread)(a, b) = spread(free_[a], free_[b]);
      }
      const double sigma = options_.parameters[free_[a]].prior_sigma;
      if (sigma > 0.0) (*information)(a, a) += 1.0 / (sigma * sigma);
    }
  }

  int evaluations() const { return evaluations_; }

 private:
  static constexpr double kHuge = 1e300;

  double PriorCost(const std::array<double, kNumCalibrationParameters>& theta,
                   Eigen::Matrix<double, kNumCalibrationParameters, 1>* g) const {
    double cost = 0.0;
    for (int i : free_) {
      const ParameterSpec& s = options_.parameters[i];
      if (s.prior_sigma <= 0.0) continue;
      const double r = (theta[i] - s.value) / s.prior_sigma;
      cost += 0.5 * r * r;
      if (g) (*g)[i] += r / s.prior_sigma;
    }
    return cost;
  }

  const std::vector<Samples>& logs_;
  const CalibrationOptions& options_;
  std::vector<int> free_;
  bool use_voltage_;
  CeilingModel ceiling_;
  const FilterGains* filter_ = nullptr;
  std::array<double, kNumCalibrationParameters> theta_{};
  std::vector<double> scale_;
  int evaluations_ = 0;
  double normalizer_ = 0.0;
};

nlopt::algorithm LocalAlgorithm(CalibrationAlgorithm a) {
  switch (a) {
    case CalibrationAlgorithm::kSlsqp:
      return nlopt::LD_SLSQP;
    case CalibrationAlgorithm::kLbfgs:
      return nlopt::LD_LBFGS;
    case CalibrationAlgorithm::kBobyqa:
      return nlopt::LN_BOBYQA;
  }
  return nlopt::LD_SLSQP;
}

// Every NLopt outcome as a status and a message (as Drake's nlopt_solver).
CalibrationStatus StatusOf(nlopt::result r, std::string* message) {
  switch (r) {
    case nlopt::SUCCESS:
      *message = "NLopt: success";
      return CalibrationStatus::kConverged;
    case nlopt::STOPVAL_REACHED:
      *message = "NLopt: stopval reached";
      return CalibrationStatus::kConverged;
    case nlopt::FTOL_REACHED:
      *message = "NLopt: function tolerance reached";
      return CalibrationStatus::kConverged;
    case nlopt::XTOL_REACHED:
      *message = "NLopt: parameter tolerance reached";
      return CalibrationStatus::kConverged;
    case nlopt::MAXEVAL_REACHED:
      *message = "NLopt: evaluation limit reached";
      return CalibrationStatus::kIterationLimit;
    case nlopt::MAXTIME_REACHED:
      *message = "NLopt: time limit reached";
      return CalibrationStatus::kTimeLimit;
    case nlopt::FAILURE:
      *message = "NLopt: generic failure";
      return CalibrationStatus::kFailure;
    case nlopt::INVALID_ARGS:
      *message = "NLopt: invalid arguments";
      return CalibrationStatus::kFailure;
    case nlopt::OUT_OF_MEMORY:
      *message = "NLopt: out of memory";
      return CalibrationStatus::kFailure;
    case nlopt::ROUNDOFF_LIMITED:
      *message = "NLopt: roundoff limited";
      return CalibrationStatus::kFailure;
    case nlopt::FORCED_STOP:
      *message = "NLopt: forced stop";
      return CalibrationStatus::kFailure;
    default:
      break;
  }
  *message = "NLopt: unknown result " + std::to_string(static_cast<int>(r));
  return CalibrationStatus::kFailure;
}

// Runs one optimiser from x; returns the status, x updated in place.
CalibrationStatus Optimise(nlopt::algorithm algorithm, Objective& objective,
                           const CalibrationOptions& options, const std::vector<double>& lower,
                           const std::vector<double>& upper, int max_evaluations, double max_time,
                           std::vector<double>& x, std::string* message) {
  nlopt::opt opt(algorithm, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective([](const std::vector<double>& v, std::vector<double>& g,
                           void* data) { return (*static_cast<Objective*>(data))(v, g); },
                        &objective);
  opt.set_xtol_rel(options.relative_tolerance);
  opt.set_ftol_rel(1e-14);
  opt.set_maxeval(max_evaluations);
  opt.set_maxtime(max_time);
  double value = 0.0;
  try {
    return StatusOf(opt.optimize(x, value), message);
  } catch (const nlopt::roundoff_limited&) {
    *message = "NLopt: roundoff limited (the last point is kept)";
    return CalibrationStatus::kConverged;  // at the noise floor of the cost
  } catch (const nlopt::forced_stop&) {
    *message = "NLopt: forced stop";
  } catch (const std::bad_alloc&) {
    *message = "NLopt: out of memory";
  } catch (const std::invalid_argument& e) {
    *message = std::string("NLopt: invalid arguments: ") + e.what();
  } catch (const std::runtime_error& e) {
    *message = std::string("NLopt: failure: ") + e.what();
  }
  return CalibrationStatus::kFailure;
}

// The fit itself, for a given set of options (used twice when the mass is
// not identifiable: the second time with the mass held).
CalibrationResult Fit(const std::vector<Samples>& samples, const CalibrationOptions& options,
                      bool use_voltage, CeilingModel ceiling) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> free;
  for (int i = 0; i < kNumCalibrationParameters; ++i) {
    if (options.parameters[i].fit) free.push_back(i);
  }
  Objective objective(samples, options, free, use_voltage, ceiling);
  CalibrationResult result;
  for (int i = 0; i < kNumCalibrationParameters; ++i)
    result.values[i] = options.parameters[i].value;
  std::vector<double> x = objective.Scaled(result.values), lower, upper;
  for (std::size_t j = 0; j < free.size(); ++j) {
    lower.push_back(options.parameters[free[j]].lower / objective.scale()[j]);
    upper.push_back(options.parameters[free[j]].upper / objective.scale()[j]);
    x[j] = std::clamp(x[j], lower[j], upper[j]);
  }
  std::string message;
  CalibrationStatus status = CalibrationStatus::kConverged;
  const bool prediction_error = options.objective == CalibrationObjective::kPredictionError;
  const int mass_index = Index(CalibrationParameter::kMass);
  NuisanceNoiseLevels levels;
  FilterGains gains;
  if (prediction_error) {
    levels = calibration_internal::InitialNoiseLevels(options, result.values[mass_index]);
    calibration_internal::ComputeFilterGains(samples, levels, result.values[mass_index], &gains);
    objective.SetFilter(&gains);
  }
  if (options.global_start) {
    status = Optimise(nlopt::GN_DIRECT_L, objective, options, lower, upper,
                      options.max_evaluations / 2, options.max_time / 2, x, &message);
    if (status == CalibrationStatus::kFailure) {
      result.status = status;
      result.message = "global start: " + message;
      return result;
    }
  }
  status = Optimise(LocalAlgorithm(options.algorithm), objective, options, lower, upper,
                    options.max_evaluations, options.max_time, x, &message);
  // Prediction error: the noise levels at the parameters, the parameters at
  // the levels, in turns (each raises the likelihood).
  for (bool settled = !prediction_error; !settled && status != CalibrationStatus::kFailure;) {
    if (result.noise_rounds == kMaxNoiseRounds) {
      status = CalibrationStatus::kIterationLimit;
      message = "the noise levels did not settle in " + std::to_string(kMaxNoiseRounds) + " rounds";
      break;
    }
    ++result.noise_rounds;
    const auto theta = objective.Theta(x);
    const auto fitted = calibration_internal::FitNoiseLevels(
        samples, options, use_voltage, ceiling, theta, levels, result.noise_rounds == 1, &message);
    if (!fitted) {
      status = CalibrationStatus::kFailure;
      break;
    }
    settled = fitted->improvement < kNoiseLevelsSettled;
    levels = fitted->levels;
    calibration_internal::ComputeFilterGains(samples, levels, theta[mass_index], &gains);
    objective.SetFilter(&gains);
    status = Optimise(LocalAlgorithm(options.algorithm), objective, options, lower, upper,
                      options.max_evaluations, options.max_time, x, &message);
  }
  result.noise_levels = levels;
  result.status = status;
  result.message = message;
  result.values = objective.Theta(x);
  result.evaluations = objective.evaluations();
  for (const auto& s : samples) result.segments += static_cast<int>(s.segments.size());

  double sums[2] = {0.0, 0.0};
  int counts[2] = {0, 0};
  Eigen::MatrixXd information, score_spread;
  objective.Information(result.values, &information, &score_spread, sums, counts);
  result.residuals = counts[0] + counts[1];
  const double position_rms = counts[0] ? std::sqrt(sums[0] / counts[0]) : 0.0;
  const double velocity_rms = counts[1] ? std::sqrt(sums[1] / counts[1]) : 0.0;
  result.rms_position_error = position_rms * options.position_sigma;
  result.rms_velocity_error = velocity_rms * options.velocity_sigma;
  if (prediction_error) {
    const std::array<double, 2> rms = calibration_internal::InnovationRms(
        samples, options, use_voltage, ceiling, result.values, gains);
    result.rms_position_error = rms[0];
    result.rms_velocity_error = rms[1];
  }
  const int dof = std::max(1, result.residuals - static_cast<int>(free.size()));
  result.reduced_chi_square = (sums[0] + sums[1]) / dof;

  for (int i : free) result.fitted.push_back(static_cast<CalibrationParameter>(i));
  const int n = static_cast<int>(free.size());
  // Identifiability on the information of relative changes.
  Eigen::VectorXd relative(n);
  for (int j = 0; j < n; ++j) relative[j] = std::max(std::abs(result.values[free[j]]), 1e-3);
  FlatDirectionRule rule;
  rule.min_relative_curvature = kIdentifiabilityRatio;
  rule.involvement = 0.2;
  const InformationAnalysis analysis =
      AnalyseInformation(relative.asDiagonal() * information * relative.asDiagonal(), rule);
  if (!analysis.flattest.empty()) {
    std::string involved;
    for (int j : analysis.flattest) {
      involved += (involved.empty() ? "" : " and ") + NameOfParameter(free[j]);
    }
    result.status = CalibrationStatus::kNotIdentifiable;
    result.message = "the logs cannot separate " + involved +
                     " (their information is singular); fix one, give it a prior, or add "
                     "a log with a known payload change";
  } else if (n > 0) {
    // Residuals within a segment are correlated (one integration), so the
    // plain Gauss-Newton covariance is overconfident; segments are
    // independent: the cluster-robust (sandwich) covariance over them.
    const Eigen::MatrixXd inverse =
        relative.asDiagonal() * analysis.covariance * relative.asDiagonal();
    const Eigen::MatrixXd covariance = inverse * score_spread * inverse;
    result.correlation.resize(n, n);
    for (int a = 0; a < n; ++a) {
      result.sigmas[free[a]] = std::sqrt(covariance(a, a));
      for (int b = 0; b < n; ++b) {
        result.correlation(a, b) =
            covariance(a, b) / std::sqrt(covariance(a, a) * covariance(b, b));
      }
    }
  }
  if (prediction_error && result.correlation.size() > 0) {
    // The same filter with the force held at zero: how much the force's
    // freedom costs each parameter.
    NuisanceNoiseLevels no_force;
    no_force.position = levels.position;
    no_force.velocity = levels.velocity;
    FilterGains held;
    calibration_internal::ComputeFilterGains(samples, no_force, result.values[mass_index], &held,
                                             0.0);
    Eigen::MatrixXd held_information, unused;
    double unused_sums[2] = {0.0, 0.0};
    int unused_counts[2] = {0, 0};
    objective.SetFilter(&held);
    objective.Information(result.values, &held_information, &unused, unused_sums, unused_counts);
    objective.SetFilter(&gains);
    const Eigen::MatrixXd free_variance = information.inverse();
    const Eigen::MatrixXd held_variance = held_information.inverse();
    for (int j = 0; j < n; ++j) {
      result.information_retained[free[j]] = held_variance(j, j) / free_variance(j, j);
    }
  }
  // Separable but not determined: the uncertainty is as large as the value
  // (judged at a converged fit only).
  for (int j = 0; j < n && result.status == CalibrationStatus::kConverged; ++j) {
    const double v = result.values[free[j]], sigma = result.sigmas[free[j]];
    if (!(sigma > kMaxRelativeSigma * std::max(std::abs(v), 1e-3))) continue;
    result.status = CalibrationStatus::kNotIdentifiable;
    char text[160];
    std::snprintf(text, sizeof(text), "%s is not determined by the logs (%.3g +- %.3g)",
                  NameOfParameter(free[j]).c_str(), v, sigma);
    result.message = text;
    if (free[j] == Index(CalibrationParameter::kCeilingAlpha)) {
      double closest = std::numeric_limits<double>::infinity();
      for (const auto& log : samples) closest = std::min(closest, log.min_rotor_distance);
      std::snprintf(
          text, sizeof(text),
          ": the rotors came no closer than %.3f m to the ceiling (d/R = %.2f), where "
          "it changes the thrust by %.2f %% at alpha 1; fly closer",
          closest, closest / options.rotor_radius,
          100.0 *
              (MomentumCeilingFactor(std::max(closest / options.rotor_radius, 0.2), 1.0) - 1.0));
      result.message += text;
    }
  }
  // A converged fit that does not explain the logs: that comes first.
  if ((result.status == CalibrationStatus::kConverged ||
       result.status == CalibrationStatus::kNotIdentifiable) &&
      status == CalibrationStatus::kConverged &&
      result.reduced_chi_square > options.max_reduced_chi_square) {
    char text[400];
    std::snprintf(text, sizeof(text),
                  "reduced chi-square %.3g (above %.3g): the model does not explain the logs; "
                  "an unmodelled force (wind, contact) or a wrong held value biases the fit "
                  "(the prediction-error objective fits a slowly varying force as a nuisance)",
                  result.reduced_chi_square, options.max_reduced_chi_square);
    result.message =
        text + (result.status == CalibrationStatus::kNotIdentifiable ? "; and " + result.message
                                                                     : std::string());
    result.status = CalibrationStatus::kPoorFit;
  }
  for (int j = 0; j < n; ++j) {
    const ParameterSpec& s = options.parameters[free[j]];
    const double v = result.values[free[j]], span = s.upper - s.lower;
    if (v <= s.lower + 1e-6 * span || v >= s.upper - 1e-6 * span) {
      result.at_bounds.push_back(NameOfParameter(free[j]));
    }
  }
  const double mass = result.values[Index(CalibrationParameter::kMass)];
  result.max_thrust_per_mass = result.values[Index(CalibrationParameter::kMaxThrust)] / mass;
  result.max_thrust_per_mass_sigma = result.sigmas[Index(CalibrationParameter::kMaxThrust)] / mass;
  result.solve_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// The weighted sum of squares at `values` (output and equation error).
double ChiSquare(const std::vector<Samples>& samples, const CalibrationOptions& options,
                 bool use_voltage, CeilingModel ceiling,
                 const std::array<double, kNumCalibrationParameters>& values) {
  double sum = 0.0;
  const bool ok = ForEachResidual(samples, options, use_voltage, ceiling, values.data(), nullptr,
                                  [&](double r, int, int) { sum += r * r; });
  return ok ? sum : std::numeric_limits<double>::infinity();
}

// The ceiling fit again with the inverted Cheeseman-Bennett form (no alpha;
// the other fitted parameters refitted), and which form the logs prefer.
void CompareCeilingForms(const std::vector<Samples>& samples, const CalibrationOptions& options,
                         bool use_voltage, CalibrationResult* result) {
  constexpr CeilingModel kStress = CeilingModel::kInvertedCheesemanBennett;
  CalibrationOptions stress = options;
  stress[CalibrationParameter::kCeilingAlpha].fit = false;
  std::array<double, kNumCalibrationParameters> values = result->values;
  bool any_free = false;
  for (const ParameterSpec& p : stress.parameters) any_free = any_free || p.fit;
  if (any_free) {
    const CalibrationResult refit = Fit(samples, stress, use_voltage, kStress);
    if (!refit.IsUsable()) return;
    values = refit.values;
  }
  CeilingFormComparison& c = result->ceiling_forms;
  c.momentum_chi_square =
      ChiSquare(samples, options, use_voltage, CeilingModel::kMomentumTheory, result->values);
  c.stress_chi_square = ChiSquare(samples, options, use_voltage, kStress, values);
  // Differences in units of the better fit's reduced chi-square (residuals
  // along a segment are not independent), less Akaike's 2 for alpha.
  const double dof = std::max(1, result->residuals - static_cast<int>(result->fitted.size()));
  const double scale = std::max(1.0, std::min(c.momentum_chi_square, c.stress_chi_square) / dof);
  const double margin = (c.stress_chi_square - c.momentum_chi_square) / scale - 2.0;
  c.preferred = margin >= 0.0 ? CeilingModel::kMomentumTheory : kStress;
  c.evidence = std::abs(margin);
  if (c.preferred == kStress && c.evidence > CeilingFormComparison::kDecisive) {
    char text[240];
    std::snprintf(text, sizeof(text),
                  "; the logs prefer the inverted Cheeseman-Bennett ceiling form (evidence %.3g): "
                  "alpha is only the momentum form's closest fit",
                  c.evidence);
    result->message += text;
  }
}

}  // namespace

std::string CalibrationParameterName(CalibrationParameter parameter) {
  return NameOf(parameter, kParameterNames);
}

CalibrationParameter ParseCalibrationParameter(const std::string& name) {
  return ParseName(name, kParameterNames, "calibration parameter");
}

std::string CalibrationObjectiveName(CalibrationObjective objective) {
  return NameOf(objective, kObjectiveNames);
}
CalibrationObjective ParseCalibrationObjective(const std::string& name) {
  return ParseName(name, kObjectiveNames, "calibration objective");
}
std::vector<std::string> CalibrationObjectiveNames() { return NamesOf(kObjectiveNames); }

std::string CalibrationAlgorithmName(CalibrationAlgorithm algorithm) {
  return NameOf(algorithm, kAlgorithmNames);
}
CalibrationAlgorithm ParseCalibrationAlgorithm(const std::string& name) {
  return ParseName(name, kAlgorithmNames, "calibration algorithm");
}
std::vector<std::string> CalibrationAlgorithmNames() { return NamesOf(kAlgorithmNames); }

std::string CalibrationStatusName(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::kConverged:
      return "converged";
    case CalibrationStatus::kIterationLimit:
      return "iteration limit";
    case CalibrationStatus::kTimeLimit:
      return "time limit";
    case CalibrationStatus::kNotIdentifiable:
      return "not identifiable";
    case CalibrationStatus::kPoorFit:
      return "poor fit";
    case CalibrationStatus::kFailure:
      return "failure";
  }
  return "unknown";
}

std::array<ParameterSpec, kNumCalibrationParameters> CalibrationOptions::DefaultParameters() {
  std::array<ParameterSpec, kNumCalibrationParameters> p;
  p[Index(CalibrationParameter::kMass)] = {false, 1.4, 0.05, 50.0, 0.0};
  p[Index(CalibrationParameter::kMaxThrust)] = {true, 30.0, 1.0, 1000.0, 0.0};
  p[Index(CalibrationParameter::kThrustCurve)] = {true, 0.38, 0.0, 1.0, 0.0};
  p[Index(CalibrationParameter::kDragHorizontal)] = {false, 0.0, 0.0, 10.0, 0.0};
  p[Index(CalibrationParameter::kDragVertical)] = {false, 0.0, 0.0, 10.0, 0.0};
  p[Index(CalibrationParameter::kCeilingAlpha)] = {false, 1.0, 0.0, 5.0, 0.0};
  return p;
}

bool CalibrationOptions::IsValid(std::string* error) const {
  bool any = false;
  for (int i = 0; i < kNumCalibrationParameters; ++i) {
    const ParameterSpec& s = parameters[i];
    const std::string name = NameOfParameter(i);
    if (!std::isfinite(s.value)) {
      *error = name + ": the value must be finite";
      return false;
    }
    if (s.fit) {
      any = true;
      if (!(s.lower < s.upper)) {
        *error = name + ": impossible bounds, lower " + std::to_string(s.lower) +
                 " must be below upper " + std::to_string(s.upper);
        return false;
      }
      if (!(s.prior_sigma >= 0.0)) {
        *error = name + ": the prior's standard deviation must be >= 0";
        return false;
      }
    }
  }
  if (!any) {
    *error = "nothing to fit: every parameter is held";
    return false;
  }
  if (!((*this)[CalibrationParameter::kMass].value > 0.0)) {
    *error = "mass: must be > 0";
    return false;
  }
  if (!(segment_duration > 0.0) || !(max_gap > 0.0) || !(position_sigma > 0.0) ||
      !(velocity_sigma > 0.0) || !(reference_voltage >= 0.0) || !(rotor_radius > 0.0) ||
      !(motor_time_constant >= 0.0) || !(measurement_latency >= 0.0)) {
    *error =
        "segment_duration, max_gap, the sigmas and rotor_radius must be > 0, "
        "reference_voltage, motor_time_constant and measurement_latency >= 0";
    return false;
  }
  if (!(contact_distance >= 0.0) || !(max_reduced_chi_square > 0.0) || !(arm_length >= 0.0)) {
    *error = "contact_distance and arm_length must be >= 0 m and max_reduced_chi_square > 0";
    return false;
  }
  if (max_evaluations < 1 || !(max_time > 0.0) || !(relative_tolerance > 0.0)) {
    *error = "max_evaluations, max_time and relative_tolerance must be > 0";
    return false;
  }
  return true;
}

CalibrationResult Calibrate(const std::vector<CalibrationLog>& logs,
                            const CalibrationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (logs.empty()) throw std::invalid_argument("no logs to calibrate from");
  const bool use_voltage = options.reference_voltage > 0.0;
  const CeilingModel ceiling = options[CalibrationParameter::kCeilingAlpha].fit
                                   ? CeilingModel::kMomentumTheory
                                   : CeilingModel::kNone;
  const bool uses_thrust_map = options[CalibrationParameter::kMaxThrust].fit ||
                               options[CalibrationParameter::kThrustCurve].fit || use_voltage;
  std::vector<Samples> samples;
  for (const CalibrationLog& log : logs) {
    if (!log.log) throw std::invalid_argument(log.name + ": no log");
    samples.push_back(calibration_internal::PrepareSamples(
        log, options, use_voltage, ceiling != CeilingModel::kNone, uses_thrust_map));
  }
  const bool prediction_error = options.objective == CalibrationObjective::kPredictionError;
  CalibrationResult result = Fit(samples, options, use_voltage, ceiling);
  if (result.status == CalibrationStatus::kNotIdentifiable &&
      options[CalibrationParameter::kMass].fit) {
    // Only T_max / m is known: report it from a fit with the mass held.
    CalibrationOptions held = options;
    held[CalibrationParameter::kMass].fit = false;
    const CalibrationResult ratio = Fit(samples, held, use_voltage, ceiling);
    result.max_thrust_per_mass = ratio.max_thrust_per_mass;
    result.max_thrust_per_mass_sigma = ratio.max_thrust_per_mass_sigma;
  }
  if (ceiling != CeilingModel::kNone && !prediction_error && result.IsUsable()) {
    CompareCeilingForms(samples, options, use_voltage, &result);
  }
  return result;
}

std::optional<double> HoverThrottle(const FlightLog& log, double curve) {
  HoverThrottleOptions options;
  options.curve = curve;
  options.min_ceiling_distance = kHoverMinCeilingDistance;
  const std::optional<HoverThrottleEstimate> hover = EstimateHoverThrottle(log, options);
  if (!hover) return std::nullopt;
  return hover->throttle;
}

double MaxThrustFromHover(double hover_throttle, double mass, double curve) {
  const double u = hover_throttle;
  return mass * kGravity / NormalizedThrust(curve, u);
}

}  // namespace proxima
