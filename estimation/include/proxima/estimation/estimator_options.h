#ifndef PROXIMA_ESTIMATION_ESTIMATOR_OPTIONS_H_
#define PROXIMA_ESTIMATION_ESTIMATOR_OPTIONS_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proxima/models/integrator_options.h"
#include "proxima/models/rotor_drag.h"

namespace proxima {

/// The square-root weight factor of an absent input on its held value: a
/// million times its variance, as the EKF holds it.
inline constexpr double kAbsentInputSqrtWeight = 1e-3;

/// How the arrival cost is carried when a node leaves the window.
enum class ArrivalCostUpdate {
  /// EKF step in square-root information form on the node that leaves
  /// (Kuhl et al. 2011): exact marginalisation for a linear model.
  kEkf,
  /// Keep the initial weight; centre it on the current estimate.
  kFrozen,
};

/// Robust loss on the measurement residuals.
enum class RobustLoss { kNone, kHuber, kCauchy };

/// How the moving-horizon estimator solves its window; both work on the
/// same ceres::Problem (residual blocks, robust losses, bounds).
enum class WindowSolver {
  /// Gauss-Newton on the problem's residual blocks (Problem::
  /// EvaluateResidualBlock), the window's block-tridiagonal normal equations
  /// solved node by node, the step projected onto the bounds as Ceres does,
  /// and halved while the cost rises. No per-solve set-up: the real-time path.
  kGaussNewton,
  /// ceres::Solve (Levenberg-Marquardt, sparse Cholesky); its per-solve
  /// preprocessing and symbolic factorisation cost some 4 times more per
  /// update (the estimator benchmark measures both).
  kCeres,
};

/// How the external force evolves in the estimators' model.
enum class ForceModel {
  kRandomWalk,   ///< F' = 0 plus noise (TranslationalModel, the paper's)
  kForceRate,    ///< F' = dF, dF a random walk (ForceRateModel; 12 states)
  kGaussMarkov,  ///< F' = -F / tau plus noise (GaussMarkovForceModel)
};

/// The structure of the estimators' model: how the force evolves and
/// whether the accelerometer is measured. Every vector sized by the model
/// follows from it, in blocks: the state is [p, v, F] and a force rate dF
/// (kForceRate) or the accelerometer's bias b in world axes; the
/// measurement is [p, v], the body specific force a with the accelerometer,
/// then the inputs [thrust, roll, pitch, yaw]. The rotor drag is not part of
/// it: a vehicle parameter beside the mass (RotorDrag), it adds no state
/// and no weight.
struct EstimatorModel {
  /// A block of the state or measurement vector: three entries (x, y, z),
  /// four for kInputs.
  enum class Block { kPosition, kVelocity, kForce, kForceRate, kBias, kSpecificForce, kInputs };

  ForceModel force_model = ForceModel::kRandomWalk;
  /// Measure the body specific force too (AccelerometerModel: the random-
  /// walk force plus a bias, whose three states take a force rate's place).
  bool accelerometer = false;

  /// Empty if the model exists, else the rule it breaks, in words.
  std::string Conflict() const;
  std::vector<Block> StateBlocks() const;
  std::vector<Block> MeasurementBlocks() const;
  /// The first entry of `block` in the state or measurement vector; -1 if absent.
  int StateIndex(Block block) const;
  int MeasurementIndex(Block block) const;
  int StateCount() const;        ///< 9 or 12
  int MeasurementCount() const;  ///< 10, or 13 with the accelerometer
  static int BlockSize(Block block);

  bool operator==(const EstimatorModel& other) const {
    return force_model == other.force_model && accelerometer == other.accelerometer;
  }
  bool operator!=(const EstimatorModel& other) const { return !(*this == other); }
};

/// Throw std::invalid_argument naming the accepted values.
ForceModel ParseForceModel(const std::string& name);
ArrivalCostUpdate ParseArrivalCostUpdate(const std::string& name);
RobustLoss ParseRobustLoss(const std::string& name);
WindowSolver ParseWindowSolver(const std::string& name);
/// The names the parsers read: "random-walk", "force-rate", "gauss-markov"; ...
std::string ForceModelName(ForceModel model);
std::vector<std::string> ForceModelNames();
std::string ArrivalCostUpdateName(ArrivalCostUpdate update);
std::string RobustLossName(RobustLoss loss);
std::string WindowSolverName(WindowSolver solver);

/// Weights and tuning shared by the moving-horizon estimator and the EKF.
///
/// Weights are cost weights on squared residuals, ||r||^2_W = r^T W r
/// (diagonal). A weight is the inverse variance of the noise it models, so
/// the EKF uses their inverses as covariances. The measurement vector is
/// y and the state vectors (process and arrival weights, bounds) are laid
/// out as `model` says (EstimatorModel); WithModel moves options from one
/// model to another.
struct EstimatorOptions {
  /// Which model the estimator factories build.
  EstimatorModel model;
  double force_time_constant = 1.0;  ///< tau of kGaussMarkov [s]
  int window = 40;                   ///< MHE nodes N [-]
  double dt = 0.01;                  ///< nominal interval, for which process_weight is given [s]
  IntegratorKind integrator = IntegratorKind::kGaussLegendre4;
  int integrator_steps = 2;  ///< steps per interval [-]

  /// Diagonal weights: measurement (ny), process noise per nominal interval
  /// (nx; on an interval of length dt_k it is scaled by dt / dt_k, i.e. a
  /// random walk of fixed intensity), and the initial arrival cost (nx).
  Eigen::VectorXd measurement_weight;
  Eigen::VectorXd process_weight;
  Eigen::VectorXd arrival_weight;
  /// Bounds on the states (nx; +-infinity for none).
  Eigen::VectorXd state_lower;
  Eigen::VectorXd state_upper;

  ArrivalCostUpdate arrival_update = ArrivalCostUpdate::kEkf;
  WindowSolver solver = WindowSolver::kGaussNewton;
  /// Gauss-Newton iterations per update. 1 is the real-time iteration (one
  /// step from the shifted warm start, as ACADO's RTI estimators take; on
  /// simulated flights as accurate as converging, see docs/estimator.md); more
  /// converge (the update stops early when converged).
  int max_iterations = 1;
  RobustLoss loss = RobustLoss::kNone;
  /// Where the robust loss departs from the square, in units of the weighted
  /// residual (standard deviations when the weights are inverse variances).
  double loss_scale = 3.0;
  /// Compute the covariance of the newest state on every update (the
  /// Gauss-Newton covariance of the last step's normal equations).
  bool compute_covariance = false;
  /// A longer time between samples than this restarts the estimator [s].
  double max_gap = 0.25;

  /// Checks sizes against a model functor's (nx states, ny measurements),
  /// which must be `model`'s, and values.
  bool IsValid(int nx, int ny, std::string* error) const;
  /// Checks sizes against `model` and values.
  bool IsValid(std::string* error) const {
    return IsValid(model.StateCount(), model.MeasurementCount(), error);
  }
};

/// The accelerometer's noise model (AccelerometerModel), per axis.
struct AccelerometerNoise {
  /// White noise of one specific-force sample: vibration dominates on a
  /// multirotor (0.2 to 1 m/s^2 at 250 Hz on PX4 boards) [m/s^2].
  double specific_force = 0.5;
  /// Bias random walk [m/s^2 per sqrt(s)]; a calibrated MEMS bias drifts by
  /// some 0.01 m/s^2 over minutes.
  double bias_walk = 1e-3;
  double initial_bias = 0.5;  ///< initial bias uncertainty [m/s^2]
  double bias_bound = 5.0;    ///< |b| bound, far beyond a working sensor [m/s^2]
};

/// Where a force rate's noise level is not given, it is the force's noise
/// per this time (a rate that changes the force by one noise level in it) [s].
inline constexpr double kForceRateNoiseTime = 0.1;

/// The options for another model: the blocks both models have are kept;
/// a new force rate's noise per interval is the force's per
/// kForceRateNoiseTime, its initial uncertainty the force's per second, and
/// it is unbounded; a new accelerometer channel and bias take
/// `accelerometer_noise` (the defaults where not given), which also
/// replaces the levels of one the options already have. Throws
/// std::invalid_argument for a model that does not exist
/// (EstimatorModel::Conflict) or invalid accelerometer levels.
EstimatorOptions WithModel(const EstimatorOptions& options, const EstimatorModel& model,
                           const std::optional<AccelerometerNoise>& accelerometer_noise = {});
/// WithModel with the accelerometer measured (with `noise`).
EstimatorOptions WithAccelerometer(const EstimatorOptions& options,
                                   const AccelerometerNoise& noise = {});
/// WithModel without the accelerometer: the same force model and levels.
EstimatorOptions WithoutAccelerometer(const EstimatorOptions& options);
/// WithModel with another force model.
EstimatorOptions WithForceModel(const EstimatorOptions& options, ForceModel force_model);
/// The accelerometer's levels that options with it encode.
AccelerometerNoise AccelerometerNoiseOf(const EstimatorOptions& options);

/// The integrator options of an estimator (its steps per interval).
IntegratorOptions EstimatorIntegratorOptions(const EstimatorOptions& options);

/// Throws std::invalid_argument unless the options fit a model with nx
/// states and ny measurements and `parameters` holds np finite values.
void CheckEstimatorSetup(const EstimatorOptions& options, const Eigen::VectorXd& parameters, int nx,
                         int ny, int np);

/// Table I of the paper for the translational model, read literally: V, W
/// and P_L are the cost weights; -6 <= Fz <= 2 N.
EstimatorOptions PaperEstimatorOptions();

/// Table I with V read as a covariance (cost weight V^-1, i.e. standard
/// deviations 5 cm, 5 cm/s, 1 mN, 0.05 rad); W and P_L as in the paper.
EstimatorOptions PaperInverseEstimatorOptions();

/// The vehicle the presets' newton levels were chosen for (docs/design.md) [kg].
inline constexpr double kReferenceMass = 1.4;
/// The default presets bound every force component by this many times the
/// vehicle's weight m g: far beyond any disturbance it can fly in, so only
/// a diverging estimate meets them (the paper's -6 <= Fz <= 2 N is kept in
/// the paper presets) [-].
inline constexpr double kForceBoundInWeights = 2.0;

/// proxima's default for the translational model of a vehicle of `mass`:
/// weights from noise levels that hold across vehicles and rates (see
/// docs/estimator.md for how they were chosen; thrust and force levels scale
/// with the weight), force bounds of +-kForceBoundInWeights m g. `proxima estimate`
/// tunes these levels to the log (TuneEstimator) unless told not to.
EstimatorOptions DefaultEstimatorOptions(double mass = kReferenceMass);

/// The default with three times the force process noise (0.3 N per 10 ms at
/// 1.4 kg): a 1 N step is tracked in 0.08 s instead of 0.2 s, at 2.5 times
/// the noise. What the Force-NMPC uses: under a ceiling, the estimate's lag
/// acts as negative damping (the force grows by ~31 N/m of approach at 1 cm).
EstimatorOptions FastEstimatorOptions(double mass = kReferenceMass);

/// "default", "fast", "paper" or "paper-inverse" for a vehicle of `mass`
/// (the paper presets are in newtons and ignore it); throws
/// std::invalid_argument.
EstimatorOptions EstimatorPreset(const std::string& name, double mass = kReferenceMass);
/// The translational models' parameters (MakeModelParameters: mass, rotor
/// drag) as the estimators' constructors take them.
Eigen::VectorXd EstimatorParameters(double mass, const RotorDrag& drag = {});

/// The presets' names, in EstimatorPreset's order of preference.
std::vector<std::string> EstimatorPresetNames();

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_ESTIMATOR_OPTIONS_H_
