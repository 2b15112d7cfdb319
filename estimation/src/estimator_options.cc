#include "proxima/estimation/estimator_options.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "proxima/models/accelerometer_model.h"
#include "proxima/models/constants.h"
#include "proxima/models/name_table.h"
#include "proxima/models/state_layout.h"
#include "proxima/models/translational_model.h"

namespace proxima {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kReferenceWeight = kReferenceMass * kGravity;

bool CheckVector(const char* name, const Eigen::VectorXd& v, int size, bool allow_zero,
                 std::string* error) {
  std::ostringstream message;
  if (v.size() != size) {
    message << name << " has " << v.size() << " entries, the model needs " << size;
  } else {
    for (int i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]) || v[i] < 0.0 || (!allow_zero && v[i] == 0.0)) {
        message << name << "[" << i << "] = " << v[i] << " must be "
                << (allow_zero ? ">= 0" : "> 0") << " and finite";
        break;
      }
    }
  }
  if (message.str().empty()) return true;
  *error = message.str();
  return false;
}

// Bounds of the paper: -6 <= Fz <= 2 N; the horizontal forces are bounded
// by the same magnitude so that a wall effect is not clipped by default.
void SetPaperBounds(EstimatorOptions* o) {
  o->state_lower = Eigen::VectorXd::Constant(state::kSize, -kInf);
  o->state_upper = Eigen::VectorXd::Constant(state::kSize, kInf);
  o->state_lower[state::kFz] = -6.0;
  o->state_upper[state::kFz] = 2.0;
}

Eigen::VectorXd PaperV() {
  Eigen::VectorXd v(10);
  v << 25, 25, 25, 25, 25, 25, 0.01, 25, 25, 25;
  return 1e-4 * v;
}

// Inverse variances from standard deviations.
Eigen::VectorXd Weights(std::initializer_list<double> sigmas) {
  Eigen::VectorXd w(static_cast<int>(sigmas.size()));
  int i = 0;
  for (double s : sigmas) w[i++] = 1.0 / (s * s);
  return w;
}

const NameTable<ArrivalCostUpdate> kArrivalNames = {{"ekf", ArrivalCostUpdate::kEkf},
                                                    {"frozen", ArrivalCostUpdate::kFrozen}};
const NameTable<RobustLoss> kLossNames = {
    {"none", RobustLoss::kNone}, {"huber", RobustLoss::kHuber}, {"cauchy", RobustLoss::kCauchy}};
const NameTable<ForceModel> kForceModelNames = {{"random-walk", ForceModel::kRandomWalk},
                                                {"force-rate", ForceModel::kForceRate},
                                                {"gauss-markov", ForceModel::kGaussMarkov}};
enum class Preset { kDefault, kFast, kPaper, kPaperInverse };
const NameTable<Preset> kPresetNames = {{"default", Preset::kDefault},
                                        {"fast", Preset::kFast},
                                        {"paper", Preset::kPaper},
                                        {"paper-inverse", Preset::kPaperInverse}};
const NameTable<WindowSolver> kSolverNames = {{"gauss-newton", WindowSolver::kGaussNewton},
                                              {"ceres", WindowSolver::kCeres}};

}  // namespace

ForceModel ParseForceModel(const std::string& name) {
  return ParseName(name, kForceModelNames, "force model");
}

std::string ForceModelName(ForceModel model) { return NameOf(model, kForceModelNames); }

ArrivalCostUpdate ParseArrivalCostUpdate(const std::string& name) {
  return ParseName(name, kArrivalNames, "arrival cost update");
}

RobustLoss ParseRobustLoss(const std::string& name) {
  return ParseName(name, kLossNames, "robust loss");
}

WindowSolver ParseWindowSolver(const std::string& name) {
  return ParseName(name, kSolverNames, "window solver");
}

std::string ArrivalCostUpdateName(ArrivalCostUpdate update) {
  return NameOf(update, kArrivalNames);
}

std::string RobustLossName(RobustLoss loss) { return NameOf(loss, kLossNames); }

std::string WindowSolverName(WindowSolver solver) { return NameOf(solver, kSolverNames); }

bool EstimatorOptions::IsValid(int nx, int ny, std::string* error) const {
  if (window < 2) {
    *error = "estimator window must be >= 2 nodes, got " + std::to_string(window);
    return false;
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    *error = "estimator dt must be > 0 s, got " + std::to_string(dt);
    return false;
  }
  if (integrator_steps < 1) {
    *error = "integrator_steps must be >= 1, got " + std::to_string(integrator_steps);
    return false;
  }
  if (!CheckVector("measurement_weight", measurement_weight, ny, true, error) ||
      !CheckVector("process_weight", process_weight, nx, false, error) ||
      !CheckVector("arrival_weight", arrival_weight, nx, false, error)) {
    return false;
  }
  if (state_lower.size() != nx || state_upper.size() != nx) {
    *error = "state_lower and state_upper need " + std::to_string(nx) + " entries";
    return false;
  }
  for (int i = 0; i < nx; ++i) {
    if (std::isnan(state_lower[i]) || std::isnan(state_upper[i]) ||
        !(state_lower[i] < state_upper[i])) {
      *error = "state bound " + std::to_string(i) + " needs lower < upper, got [" +
               std::to_string(state_lower[i]) + ", " + std::to_string(state_upper[i]) + "]";
      return false;
    }
  }
  if (max_iterations < 1) {
    *error = "max_iterations must be >= 1, got " + std::to_string(max_iterations);
    return false;
  }
  if (!(loss_scale > 0.0)) {
    *error = "loss_scale must be > 0, got " + std::to_string(loss_scale);
    return false;
  }
  if (!(max_gap > 0.0)) {
    *error = "max_gap must be > 0 s, got " + std::to_string(max_gap);
    return false;
  }
  if (accelerometer) {
    *error = AccelerometerModelConflict(force_model);
    if (!error->empty()) return false;
  }
  if (!(force_time_constant > 0.0) || !std::isfinite(force_time_constant)) {
    *error = "force_time_constant must be > 0 s, got " + std::to_string(force_time_constant);
    return false;
  }
  return true;
}

int EstimatorStateCount(const EstimatorOptions& options) {
  if (options.accelerometer) return AccelerometerModel::kNumStates;
  return options.force_model == ForceModel::kForceRate ? ForceRateModel::kNumStates
                                                       : TranslationalModel::kNumStates;
}

int EstimatorMeasurementCount(const EstimatorOptions& options) {
  return options.accelerometer ? AccelerometerModel::kNumOutputs + input::kSize
                               : TranslationalModel::kNumMeasuredStates + input::kSize;
}

std::string AccelerometerModelConflict(ForceModel model) {
  if (model == kAccelerometerForceModel) return "";
  return "the accelerometer model has a " + ForceModelName(kAccelerometerForceModel) +
         " force; force model " + ForceModelName(model) + " is not available with it";
}

EstimatorOptions WithAccelerometer(const EstimatorOptions& options,
                                   const AccelerometerNoise& noise) {
  if (const std::string conflict = AccelerometerModelConflict(options.force_model);
      !conflict.empty()) {
    throw std::invalid_argument(conflict);
  }
  for (double level :
       {noise.specific_force, noise.bias_walk, noise.initial_bias, noise.bias_bound}) {
    if (!(level > 0.0) || !std::isfinite(level)) {
      throw std::invalid_argument("accelerometer noise levels and bound must be > 0");
    }
  }
  constexpr int nx = AccelerometerModel::kNumStates, no = AccelerometerModel::kNumOutputs;
  constexpr int m = TranslationalModel::kNumMeasuredStates;
  EstimatorOptions o = options;
  o.accelerometer = true;
  const Eigen::VectorXd inputs = options.measurement_weight.tail(input::kSize);
  o.measurement_weight.resize(no + input::kSize);
  o.measurement_weight << options.measurement_weight.head(m),
      Eigen::VectorXd::Constant(3, 1.0 / (noise.specific_force * noise.specific_force)), inputs;
  auto extend = [](const Eigen::VectorXd& v, double fill) {
    Eigen::VectorXd out = Eigen::VectorXd::Constant(nx, fill);
    out.head(state::kSize) = v.head(state::kSize);
    return out;
  };
  const double walk = noise.bias_walk * std::sqrt(options.dt);  // per nominal interval
  o.process_weight = extend(options.process_weight, 1.0 / (walk * walk));
  o.arrival_weight =
      extend(options.arrival_weight, 1.0 / (noise.initial_bias * noise.initial_bias));
  o.state_lower = extend(options.state_lower, -noise.bias_bound);
  o.state_upper = extend(options.state_upper, noise.bias_bound);
  return o;
}

AccelerometerNoise AccelerometerNoiseOf(const EstimatorOptions& options) {
  constexpr int a = AccelerometerModel::kSpecificForce, b = AccelerometerModel::kBias;
  if (!options.accelerometer || options.measurement_weight.size() <= a ||
      options.process_weight.size() <= b || options.arrival_weight.size() <= b ||
      options.state_upper.size() <= b) {
    throw std::invalid_argument("the options have no accelerometer channel");
  }
  AccelerometerNoise noise;
  noise.specific_force = 1.0 / std::sqrt(options.measurement_weight[a]);
  noise.bias_walk = 1.0 / std::sqrt(options.process_weight[b] * options.dt);
  noise.initial_bias = 1.0 / std::sqrt(options.arrival_weight[b]);
  noise.bias_bound = options.state_upper[b];
  return noise;
}

EstimatorOptions WithoutAccelerometer(const EstimatorOptions& options) {
  if (!options.accelerometer) return options;
  constexpr int m = TranslationalModel::kNumMeasuredStates;
  EstimatorOptions o = options;
  o.accelerometer = false;
  o.measurement_weight.resize(m + input::kSize);
  o.measurement_weight << options.measurement_weight.head(m),
      options.measurement_weight.tail(input::kSize);
  o.process_weight = options.process_weight.head(state::kSize);
  o.arrival_weight = options.arrival_weight.head(state::kSize);
  o.state_lower = options.state_lower.head(state::kSize);
  o.state_upper = options.state_upper.head(state::kSize);
  return o;
}

EstimatorOptions WithForceModel(const EstimatorOptions& options, ForceModel model) {
  if (options.force_model == model) return options;  // keep its own rate weights
  if (options.accelerometer) throw std::invalid_argument(AccelerometerModelConflict(model));
  EstimatorOptions o = options;
  o.force_model = model;
  const int nx = EstimatorStateCount(o);
  auto resize = [nx](Eigen::VectorXd* v, double fill) {
    const Eigen::Index old = std::min<Eigen::Index>(v->size(), state::kSize);
    Eigen::VectorXd resized = Eigen::VectorXd::Constant(nx, fill);
    resized.head(old) = v->head(old);
    *v = resized;
  };
  resize(&o.process_weight, 0.0);
  resize(&o.arrival_weight, 0.0);
  if (model == ForceModel::kForceRate) {
    // Weights are inverse variances: a rate's sigma of force sigma / time.
    o.process_weight.tail<3>() = options.process_weight.segment<3>(state::kForce) *
                                 (kForceRateNoiseTime * kForceRateNoiseTime);
    o.arrival_weight.tail<3>() = options.arrival_weight.segment<3>(state::kForce);
  }
  resize(&o.state_lower, -kInf);
  resize(&o.state_upper, kInf);
  return o;
}

IntegratorOptions EstimatorIntegratorOptions(const EstimatorOptions& options) {
  return IntegratorOptions::WithSteps(options.integrator_steps);
}

void CheckEstimatorSetup(const EstimatorOptions& options, const Eigen::VectorXd& parameters, int nx,
                         int ny, int np) {
  std::string error;
  if (!options.IsValid(nx, ny, &error)) throw std::invalid_argument(error);
  if (parameters.size() != np || !parameters.allFinite()) {
    throw std::invalid_argument("estimator needs " + std::to_string(np) +
                                " finite model parameters, got " +
                                std::to_string(parameters.size()));
  }
}

EstimatorOptions PaperEstimatorOptions() {
  EstimatorOptions o;
  o.measurement_weight = PaperV();
  o.process_weight = Eigen::VectorXd(9);
  o.process_weight << Eigen::VectorXd::Constant(6, 1.0 / 30.0),
      Eigen::VectorXd::Constant(3, 1.0 / 8.0);
  o.arrival_weight = Eigen::VectorXd(9);
  o.arrival_weight << Eigen::VectorXd::Constant(6, 0.01), Eigen::VectorXd::Constant(3, 0.001);
  SetPaperBounds(&o);
  return o;
}

EstimatorOptions PaperInverseEstimatorOptions() {
  EstimatorOptions o = PaperEstimatorOptions();
  o.measurement_weight = PaperV().cwiseInverse();
  return o;
}

EstimatorOptions DefaultEstimatorOptions(double mass) {
  if (!(mass > 0.0) || !std::isfinite(mass)) {
    throw std::invalid_argument("the default estimator needs a mass > 0 kg, got " +
                                std::to_string(mass));
  }
  // Force and thrust levels are fractions of the weight, so that they read
  // 0.02 N (thrust), 0.1 N (force per 10 ms) and 2 N (initial force) on the
  // 1.4 kg reference vehicle.
  const double weight = mass * kGravity;
  const double thrust = 0.02 / kReferenceWeight * weight;
  const double force = 0.1 / kReferenceWeight * weight;
  const double initial_force = 2.0 / kReferenceWeight * weight;
  EstimatorOptions o;
  // Measurement noise: position 2 mm, velocity 2 cm/s, thrust, attitude 0.01 rad.
  o.measurement_weight = Weights({2e-3, 2e-3, 2e-3, 0.02, 0.02, 0.02, thrust, 0.01, 0.01, 0.01});
  // Process noise per 10 ms: position 0.1 mm, velocity 5 mm/s, force.
  o.process_weight = Weights({1e-4, 1e-4, 1e-4, 5e-3, 5e-3, 5e-3, force, force, force});
  // Initial uncertainty: 1 cm, 0.1 m/s, the initial force.
  o.arrival_weight =
      Weights({0.01, 0.01, 0.01, 0.1, 0.1, 0.1, initial_force, initial_force, initial_force});
  o.state_lower = Eigen::VectorXd::Constant(state::kSize, -kInf);
  o.state_upper = Eigen::VectorXd::Constant(state::kSize, kInf);
  o.state_lower.tail<3>().setConstant(-kForceBoundInWeights * weight);
  o.state_upper.tail<3>().setConstant(kForceBoundInWeights * weight);
  o.loss = RobustLoss::kHuber;
  return o;
}

EstimatorOptions FastEstimatorOptions(double mass) {
  EstimatorOptions o = DefaultEstimatorOptions(mass);
  o.process_weight.tail<3>() *= 1.0 / 9.0;  // three times the force noise
  return o;
}

EstimatorOptions EstimatorPreset(const std::string& name, double mass) {
  switch (ParseName(name, kPresetNames, "estimator preset")) {
    case Preset::kFast:
      return FastEstimatorOptions(mass);
    case Preset::kPaper:
      return PaperEstimatorOptions();
    case Preset::kPaperInverse:
      return PaperInverseEstimatorOptions();
    case Preset::kDefault:
      break;
  }
  return DefaultEstimatorOptions(mass);
}

Eigen::VectorXd EstimatorParameters(double mass, const RotorDrag& drag) {
  const auto p = MakeModelParameters(mass, drag);
  return Eigen::Map<const Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(p.size()));
}

std::vector<std::string> EstimatorPresetNames() { return NamesOf(kPresetNames); }

std::vector<std::string> ForceModelNames() { return NamesOf(kForceModelNames); }

}  // namespace proxima
