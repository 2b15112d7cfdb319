#ifndef PROXIMA_ESTIMATION_NOISE_TUNING_H_
#define PROXIMA_ESTIMATION_NOISE_TUNING_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proxima/estimation/noise_levels.h"
#include "proxima/models/integrator_options.h"
#include "proxima/models/rotor_drag.h"

namespace proxima {

/// One sample for tuning: y = [p (3), v (3), thrust, roll, pitch, yaw, a
/// (3)], the measurement vector of the translational estimators and the
/// body specific force a of the accelerometer (AccelerometerModel); p, v or
/// a all NaN where the sample has none (a multi-rate log's rows between
/// fixes, a log without an accelerometer).
using TuningMeasurement = Eigen::Matrix<double, 13, 1>;

/// How TuneNoiseLevels fits the noise model.
struct NoiseTuningOptions {
  double mass = 0.0;  ///< vehicle mass [kg], required
  /// The vehicle's rotor drag, in the model; with fit_drag the start.
  RotorDrag drag;
  /// Fit the rotor drag too, after the force model is chosen: kept where
  /// it lowers the BIC, each coefficient only where the log identifies it
  /// (more than twice its 1-sigma uncertainty), else held at `drag`.
  bool fit_drag = false;
  /// The accelerometer's noise model, where the estimate will use it: the
  /// likelihood's filter then measures each axis' force with the samples'
  /// specific force too, with a bias state per axis (world-frame: a body
  /// bias that the attitude turns is approximated), as the accelerometer's
  /// estimator does, so the levels fit the estimator that runs with it.
  /// Held, not fitted (TuneEstimator reads the white noise from the log).
  std::optional<AccelerometerNoise> accelerometer;
  double dt = 0.01;  ///< nominal interval of the process levels [s]
  /// The estimators' discretisation, which the likelihood's filter shares.
  IntegratorKind integrator = IntegratorKind::kGaussLegendre4;
  int integrator_steps = 2;
  /// The force models fitted; the one with the lowest Bayesian information
  /// criterion is chosen (one model: that one).
  std::vector<ForceModel> force_models = {ForceModel::kRandomWalk, ForceModel::kForceRate,
                                          ForceModel::kGaussMarkov};
  /// Samples further apart than this start a new segment (as the estimator
  /// resets there) [s].
  double max_gap = 0.25;
  /// The likelihood uses at most this many samples, in chunks of
  /// chunk_duration spread evenly over the log (all of a shorter log); the
  /// innovation check always uses every sample.
  int max_samples = 15000;
  double chunk_duration = 15.0;  ///< [s]
  /// Innovations of the first burn_in seconds of a segment are not counted
  /// (the filter starts from a diffuse force) [s].
  double burn_in = 0.5;
  /// Fewer counted samples than this: the fit fails (status kFailed).
  int min_samples = 300;
  /// Fit the force models in parallel threads, one per model.
  bool parallel = true;
  /// Likelihood evaluations the optimiser may take; the search box of the
  /// levels is DefaultNoiseTuningBounds.
  int max_evaluations = 3000;
  /// A level is reported poorly identified when its 1-sigma uncertainty is
  /// more than this factor [-].
  double identifiability_factor = 1.5;
  /// Levels (NoiseLevels::Level) not fitted but held at their starting
  /// value: TuneEstimator holds a set-point thrust's at its floor.
  std::vector<int> held_levels;

  bool IsValid(std::string* error) const;
};

/// The box every level is searched in: floors keep the estimator's weights
/// well conditioned when a noise is tiny; ceilings are far beyond physics.
/// Force and thrust levels scale with the vehicle's weight m g.
struct NoiseTuningBounds {
  NoiseLevels lower;
  NoiseLevels upper;
  double min_time_constant = 0.02;   ///< Gauss-Markov tau [s]
  double max_time_constant = 100.0;  ///< [s]
};
NoiseTuningBounds DefaultNoiseTuningBounds(double mass);

/// Outcome of a tuning.
enum class NoiseTuningStatus {
  kOk,                ///< every level identified, innovations consistent
  kPoorlyIdentified,  ///< some level uncertain or on its floor / ceiling (message)
  kInconsistent,      ///< the innovations do not fit the model (message)
  /// No fit (too few samples, optimiser failure, every force model with a
  /// level on its ceiling): levels not usable.
  kFailed,
};

/// "ok", "poorly_identified", "inconsistent" or "failed".
std::string NoiseTuningStatusName(NoiseTuningStatus status);

/// The innovation check of a tuned noise model on one measured channel
/// (position x, y, z, velocity x, y, z).
struct InnovationCheck {
  /// Mean normalised innovation squared: 1 when the model's innovation
  /// variance matches the data's [-].
  double nis = 0.0;
  /// Lag-1 autocorrelation of the normalised innovations: 0 when white [-].
  double autocorrelation = 0.0;
};

/// One force model's maximum of the likelihood.
struct ForceModelFit {
  ForceModel model = ForceModel::kRandomWalk;
  bool fitted = false;  ///< false if its optimisation failed
  double log_likelihood = 0.0;
  int parameters = 0;  ///< levels (and tau) fitted
  /// Bayesian information criterion -2 ln L + k ln(samples used): lower is better.
  double bic = 0.0;
  /// The levels (NoiseLevels::Level) its maximum put on their ceilings: the
  /// model asks for more noise than is physical, so it does not fit the log
  /// and is passed over for the next by BIC.
  std::vector<int> levels_on_ceiling;
  /// Its innovation check over every sample, and whether it passes (as the
  /// result's status judges it); a model that passes is preferred to one
  /// of lower BIC that does not.
  std::array<InnovationCheck, 6> innovations{};
  bool consistent = false;
};

struct NoiseTuningResult {
  NoiseTuningStatus status = NoiseTuningStatus::kFailed;
  /// One line per finding (what is poorly identified or inconsistent, why
  /// the fit failed); empty when the status is kOk.
  std::vector<std::string> messages;
  /// Information that does not lower the status (a level on its floor).
  std::vector<std::string> notes;
  /// The chosen force model (the lowest BIC of those with no level on its
  /// ceiling, and of those with white innovations where some have them)
  /// and, for Gauss-Markov, its tau [s].
  ForceModel force_model = ForceModel::kRandomWalk;
  double force_time_constant = 1.0;
  /// Every model tried, in the order of NoiseTuningOptions::force_models.
  std::vector<ForceModelFit> fits;
  NoiseLevels levels;  ///< the maximum-likelihood levels of the chosen model
  /// The rotor drag the levels go with: the options' or, with fit_drag,
  /// the fitted one.
  RotorDrag drag;
  /// 1-sigma uncertainty of the fitted drag (horizontal, vertical) [N s/m];
  /// NaN where not fitted or on its floor (zero).
  std::array<double, 2> drag_sigma{};
  /// Standard deviation of ln(level) from the inverse Hessian of the
  /// negative log-likelihood (a 1-sigma factor exp(.)); NaN on a bound or
  /// not fitted (the force-rate levels of a model without a force rate).
  std::array<double, NoiseLevels::kCount> log_sigma{};
  double time_constant_log_sigma = 0.0;  ///< of ln(tau), Gauss-Markov only
  /// Per level: -1 on its floor, +1 on its ceiling, 0 inside.
  std::array<int, NoiseLevels::kCount> on_bound{};
  /// Correlation of the ln(levels) (NaN rows and columns for those on a
  /// bound or not fitted).
  Eigen::MatrixXd correlation;
  double log_likelihood = 0.0;          ///< at the levels, of the counted samples
  double initial_log_likelihood = 0.0;  ///< at the starting levels
  int samples = 0;                      ///< samples given
  int samples_used = 0;                 ///< innovations counted in the likelihood
  int segments = 0;                     ///< gap-free segments of the log
  int evaluations = 0;                  ///< likelihood evaluations, every model
  /// Innovation check over every sample (position x, y, z, velocity x, y, z).
  std::array<InnovationCheck, 6> innovations{};
  /// Share of samples whose normalised innovation squared (6 channels) is
  /// beyond the 99.9 % chi-square quantile: outliers the robust loss takes.
  double outlier_fraction = 0.0;
  double solve_time = 0.0;  ///< [s]

  bool usable() const { return status != NoiseTuningStatus::kFailed; }
};

/// Fits the noise levels of the translational model, and its force model,
/// to a log by maximum likelihood of a Kalman filter's innovations, over
/// log-levels within the bounds (NLopt BOBYQA), one fit per force model,
/// the lowest BIC of those with no level on its ceiling chosen (none: the
/// status is kFailed, with each model's misfit in the messages). The filter is the EKF of the
/// estimators with the same discretisation, its thrust and attitude noise projected onto the
/// velocity per axis (the small cross-axis terms of a tilted vehicle
/// neglected), and with the accelerometer its force measurement, so one likelihood costs a few
/// tenths of a microsecond per sample. `start` is the first guess (e.g. a preset's levels). Times
/// must increase; the caller picks the samples (the estimator's rate).
NoiseTuningResult TuneNoiseLevels(const std::vector<double>& times,
                                  const std::vector<TuningMeasurement>& measurements,
                                  const NoiseLevels& start, const NoiseTuningOptions& options);

/// The tuned estimator options: `base` (window, bounds, solver...) with
/// the result's force model and levels, and the robust loss (Huber) at the
/// 99.9 % quantile of the chi-square of a measurement block under those
/// levels.
EstimatorOptions TunedEstimatorOptions(const EstimatorOptions& base,
                                       const NoiseTuningResult& result);

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_NOISE_TUNING_H_
