#include "proxima/estimation/estimator_options.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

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
  *error = model.Conflict();
  if (!error->empty()) return false;
  if (!(force_time_constant > 0.0) || !std::isfinite(force_time_constant)) {
    *error = "force_time_constant must be > 0 s, got " + std::to_string(force_time_constant);
    return false;
  }
  return true;
}

std::string EstimatorModel::Conflict() const {
  if (!accelerometer || force_model == ForceModel::kRandomWalk) return "";
  return "the accelerometer model has a random-walk force (its bias takes the place of a force "
         "rate); force model " +
         ForceModelName(force_model) + " is not available with it";
}

std::vector<EstimatorModel::Block> EstimatorModel::StateBlocks() const {
  std::vector<Block> blocks = {Block::kPosition, Block::kVelocity, Block::kForce};
  if (accelerometer) {
    blocks.push_back(Block::kBias);
  } else if (force_model == ForceModel::kForceRate) {
    blocks.push_back(Block::kForceRate);
  }
  return blocks;
}

std::vector<EstimatorModel::Block> EstimatorModel::MeasurementBlocks() const {
  std::vector<Block> blocks = {Block::kPosition, Block::kVelocity};
  if (accelerometer) blocks.push_back(Block::kSpecificForce);
  blocks.push_back(Block::kInputs);
  return blocks;
}

int EstimatorModel::BlockSize(Block block) { return block == Block::kInputs ? input::kSize : 3; }

namespace {

int IndexIn(const std::vector<EstimatorModel::Block>& blocks, EstimatorModel::Block block) {
  int index = 0;
  for (EstimatorModel::Block b : blocks) {
    if (b == block) return index;
    index += EstimatorModel::BlockSize(b);
  }
  return -1;
}

int SizeOf(const std::vector<EstimatorModel::Block>& blocks) {
  int size = 0;
  for (EstimatorModel::Block b : blocks) size += EstimatorModel::BlockSize(b);
  return size;
}

// A vector laid out in `to`'s blocks: each block from `from` where it has
// it, else from fill(block) (its entries' value).
template <class Fill>
Eigen::VectorXd Relayout(const Eigen::VectorXd& v, const std::vector<EstimatorModel::Block>& from,
                         const std::vector<EstimatorModel::Block>& to, Fill fill) {
  Eigen::VectorXd out(SizeOf(to));
  int at = 0;
  for (EstimatorModel::Block b : to) {
    const int n = EstimatorModel::BlockSize(b), source = IndexIn(from, b);
    if (source >= 0) {
      out.segment(at, n) = v.segment(source, n);
    } else {
      out.segment(at, n) = fill(b);
    }
    at += n;
  }
  return out;
}

}  // namespace

int EstimatorModel::StateIndex(Block block) const { return IndexIn(StateBlocks(), block); }
int EstimatorModel::MeasurementIndex(Block block) const {
  return IndexIn(MeasurementBlocks(), block);
}
int EstimatorModel::StateCount() const { return SizeOf(StateBlocks()); }
int EstimatorModel::MeasurementCount() const { return SizeOf(MeasurementBlocks()); }

EstimatorOptions WithModel(const EstimatorOptions& options, const EstimatorModel& model,
                           const std::optional<AccelerometerNoise>& accelerometer_noise) {
  if (const std::string conflict = model.Conflict(); !conflict.empty()) {
    throw std::invalid_argument(conflict);
  }
  auto check_size = [](const char* name, const Eigen::VectorXd& v, int size) {
    if (v.size() != size) {
      throw std::invalid_argument(std::string(name) + " has " + std::to_string(v.size()) +
                                  " entries, the options' model needs " + std::to_string(size));
    }
  };
  const int nx = options.model.StateCount();
  check_size("measurement_weight", options.measurement_weight, options.model.MeasurementCount());
  check_size("process_weight", options.process_weight, nx);
  check_size("arrival_weight", options.arrival_weight, nx);
  check_size("state_lower", options.state_lower, nx);
  check_size("state_upper", options.state_upper, nx);
  const AccelerometerNoise noise = accelerometer_noise.value_or(AccelerometerNoise{});
  for (double level :
       {noise.specific_force, noise.bias_walk, noise.initial_bias, noise.bias_bound}) {
    if (!(level > 0.0) || !std::isfinite(level)) {
      throw std::invalid_argument("accelerometer noise levels and bound must be > 0");
    }
  }
  using Block = EstimatorModel::Block;
  std::vector<Block> from_states = options.model.StateBlocks();
  std::vector<Block> from_measurements = options.model.MeasurementBlocks();
  if (accelerometer_noise) {  // new levels replace the options' own
    from_states.erase(std::remove(from_states.begin(), from_states.end(), Block::kBias),
                      from_states.end());
    from_measurements.erase(
        std::remove(from_measurements.begin(), from_measurements.end(), Block::kSpecificForce),
        from_measurements.end());
  }
  const std::vector<Block> to_states = model.StateBlocks();
  const int force = options.model.StateIndex(Block::kForce);
  auto state_vector = [&](const Eigen::VectorXd& v, auto fill) {
    return Relayout(v, from_states, to_states,
                    [&](Block b) -> Eigen::Vector3d { return Eigen::Vector3d::Constant(fill(b)); });
  };
  // Weights are inverse variances: a force rate's sigma is the force's
  // sigma per time, per kForceRateNoiseTime for the process and per second
  // for the initial uncertainty.
  const double walk = noise.bias_walk * std::sqrt(options.dt);  // per nominal interval
  EstimatorOptions o = options;
  o.model = model;
  o.measurement_weight = Relayout(
      options.measurement_weight, from_measurements, model.MeasurementBlocks(),
      [&](Block) -> Eigen::VectorXd {
        return Eigen::Vector3d::Constant(1.0 / (noise.specific_force * noise.specific_force));
      });
  o.process_weight =
      Relayout(options.process_weight, from_states, to_states, [&](Block b) -> Eigen::VectorXd {
        if (b == Block::kBias) return Eigen::Vector3d::Constant(1.0 / (walk * walk));
        return options.process_weight.segment<3>(force) *
               (kForceRateNoiseTime * kForceRateNoiseTime);
      });
  o.arrival_weight =
      Relayout(options.arrival_weight, from_states, to_states, [&](Block b) -> Eigen::VectorXd {
        if (b == Block::kBias) {
          return Eigen::Vector3d::Constant(1.0 / (noise.initial_bias * noise.initial_bias));
        }
        return options.arrival_weight.segment<3>(force);
      });
  o.state_lower = state_vector(
      options.state_lower, [&](Block b) { return b == Block::kBias ? -noise.bias_bound : -kInf; });
  o.state_upper = state_vector(
      options.state_upper, [&](Block b) { return b == Block::kBias ? noise.bias_bound : kInf; });
  return o;
}

EstimatorOptions WithAccelerometer(const EstimatorOptions& options,
                                   const AccelerometerNoise& noise) {
  return WithModel(options, {options.model.force_model, true}, noise);
}

EstimatorOptions WithoutAccelerometer(const EstimatorOptions& options) {
  return WithModel(options, {options.model.force_model, false});
}

EstimatorOptions WithForceModel(const EstimatorOptions& options, ForceModel force_model) {
  return WithModel(options, {force_model, options.model.accelerometer});
}

AccelerometerNoise AccelerometerNoiseOf(const EstimatorOptions& options) {
  using Block = EstimatorModel::Block;
  const int a = options.model.MeasurementIndex(Block::kSpecificForce);
  const int b = options.model.StateIndex(Block::kBias);
  if (a < 0 || b < 0 || options.measurement_weight.size() <= a ||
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
