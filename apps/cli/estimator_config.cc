#include "estimator_config.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "proxima/datasets/input_error.h"
#include "proxima/models/state_layout.h"

namespace proxima::cli {
namespace {

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& rule) const {
    const YAML::Mark m = node.Mark();
    throw InputError(path_, m.line + 1, m.column + 1, rule);
  }
  double Number(const YAML::Node& node, const std::string& key) const {
    double v = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || std::isnan(v)) {
      Fail(node, "'" + key + "' must be a number");
    }
    return v;
  }
  int Integer(const YAML::Node& node, const std::string& key) const {
    int v = 0;
    if (!node.IsScalar() || !YAML::convert<int>::decode(node, v)) {
      Fail(node, "'" + key + "' must be an integer");
    }
    return v;
  }
  bool Boolean(const YAML::Node& node, const std::string& key) const {
    bool v = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
      Fail(node, "'" + key + "' must be true or false");
    }
    return v;
  }
  std::string Text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, "'" + key + "' must be a word");
    return node.as<std::string>();
  }
  // A word parsed by one of the library's Parse* functions.
  template <class Parse>
  auto Choice(const YAML::Node& node, const std::string& key, Parse parse) const {
    try {
      return parse(Text(node, key));
    } catch (const std::invalid_argument& e) {
      Fail(node, e.what());
    }
  }
  Eigen::VectorXd Vector(const YAML::Node& node, const std::string& key, int size) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != size) {
      Fail(node, "'" + key + "' must be a list of " + std::to_string(size) + " numbers");
    }
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = Number(node[i], key);
    return v;
  }

 private:
  std::string path_;
};

}  // namespace

void ApplyEstimatorConfig(const YAML::Node& root, const std::string& path, EstimatorOptions* o) {
  const Reader read(path);
  // The force model first: it sets the size of the state vectors.
  if (const YAML::Node model = root["force_model"]) {
    try {
      *o = WithForceModel(*o, read.Choice(model, "force_model", ParseForceModel));
    } catch (const std::invalid_argument& e) {
      read.Fail(model, e.what());
    }
  }
  // Then the accelerometer: it adds a channel and the bias states.
  if (const YAML::Node accelerometer = root["accelerometer"]) {
    try {
      *o = read.Boolean(accelerometer, "accelerometer")
               ? (o->accelerometer ? *o : WithAccelerometer(*o))
               : WithoutAccelerometer(*o);
    } catch (const std::invalid_argument& e) {
      read.Fail(accelerometer, e.what());
    }
  }
  const int nx = EstimatorStateCount(*o);
  const int ny = EstimatorMeasurementCount(*o);
  using Setter = std::function<void(const YAML::Node&, const std::string&)>;
  const std::map<std::string, Setter> setters = {
      {"force_model", [](auto&, auto&) {}},    // read above
      {"accelerometer", [](auto&, auto&) {}},  // read above
      {"force_time_constant",
       [&](auto& n, auto& k) { o->force_time_constant = read.Number(n, k); }},
      {"window", [&](auto& n, auto& k) { o->window = read.Integer(n, k); }},
      {"dt", [&](auto& n, auto& k) { o->dt = read.Number(n, k); }},
      {"integrator",
       [&](auto& n, auto& k) { o->integrator = read.Choice(n, k, ParseIntegratorKind); }},
      {"integrator_steps", [&](auto& n, auto& k) { o->integrator_steps = read.Integer(n, k); }},
      {"measurement_weight",
       [&](auto& n, auto& k) { o->measurement_weight = read.Vector(n, k, ny); }},
      {"process_weight", [&](auto& n, auto& k) { o->process_weight = read.Vector(n, k, nx); }},
      {"arrival_weight", [&](auto& n, auto& k) { o->arrival_weight = read.Vector(n, k, nx); }},
      {"state_lower", [&](auto& n, auto& k) { o->state_lower = read.Vector(n, k, nx); }},
      {"state_upper", [&](auto& n, auto& k) { o->state_upper = read.Vector(n, k, nx); }},
      {"arrival_update",
       [&](auto& n, auto& k) { o->arrival_update = read.Choice(n, k, ParseArrivalCostUpdate); }},
      {"solver", [&](auto& n, auto& k) { o->solver = read.Choice(n, k, ParseWindowSolver); }},
      {"max_iterations", [&](auto& n, auto& k) { o->max_iterations = read.Integer(n, k); }},
      {"loss", [&](auto& n, auto& k) { o->loss = read.Choice(n, k, ParseRobustLoss); }},
      {"loss_scale", [&](auto& n, auto& k) { o->loss_scale = read.Number(n, k); }},
      {"max_gap", [&](auto& n, auto& k) { o->max_gap = read.Number(n, k); }},
  };
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) read.Fail(entry.first, "an estimator key must be a word");
    const std::string key = entry.first.as<std::string>();
    const auto it = setters.find(key);
    if (it == setters.end()) read.Fail(entry.first, "unknown estimator key '" + key + "'");
    it->second(entry.second, key);
  }
  std::string error;
  if (!o->IsValid(nx, ny, &error)) read.Fail(root, error);
}

void ReadEstimatorConfigFile(const std::string& path, EstimatorOptions* options) {
  std::ifstream input(path);
  if (!input) throw InputError(path, 0, 0, "cannot open the estimator config");
  ParseEstimatorConfig(input, path, options);
}

void ParseEstimatorConfig(std::istream& input, const std::string& path, EstimatorOptions* options) {
  YAML::Node root;
  try {
    root = YAML::Load(input);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1, e.msg);
  }
  const YAML::Node section = root.IsMap() ? root["estimator"] : YAML::Node();
  if (!section || !section.IsMap()) {
    throw InputError(path, root.Mark().line + 1, root.Mark().column + 1,
                     "needs an 'estimator:' map (as proxima estimate --tune-only writes)");
  }
  ApplyEstimatorConfig(section, path, options);
}

void WriteEstimatorConfig(const std::string& path, const EstimatorOptions& o,
                          const std::vector<std::pair<std::string, std::string>>& flat,
                          const std::vector<std::string>& comments) {
  std::ofstream out(path);
  auto number = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? ".inf" : "-.inf");
    char text[32];
    std::snprintf(text, sizeof(text), "%.9g", v);
    return std::string(text);
  };
  auto vector = [&](const Eigen::VectorXd& v) {
    std::string text = "[";
    for (int i = 0; i < v.size(); ++i) text += (i ? ", " : "") + number(v[i]);
    return text + "]";
  };
  for (const std::string& c : comments) out << "# " << c << "\n";
  for (const auto& [key, value] : flat) out << key << ": " << value << "\n";
  out << "estimator:\n"
      << "  force_model: " << ForceModelName(o.force_model) << "\n"
      << "  accelerometer: " << (o.accelerometer ? "true" : "false") << "\n"
      << "  force_time_constant: " << number(o.force_time_constant) << "\n"
      << "  window: " << o.window << "\n"
      << "  dt: " << number(o.dt) << "\n"
      << "  integrator: " << IntegratorKindName(o.integrator) << "\n"
      << "  integrator_steps: " << o.integrator_steps << "\n"
      << "  measurement_weight: " << vector(o.measurement_weight) << "\n"
      << "  process_weight: " << vector(o.process_weight) << "\n"
      << "  arrival_weight: " << vector(o.arrival_weight) << "\n"
      << "  state_lower: " << vector(o.state_lower) << "\n"
      << "  state_upper: " << vector(o.state_upper) << "\n"
      << "  arrival_update: " << ArrivalCostUpdateName(o.arrival_update) << "\n"
      << "  solver: " << WindowSolverName(o.solver) << "\n"
      << "  max_iterations: " << o.max_iterations << "\n"
      << "  loss: " << RobustLossName(o.loss) << "\n"
      << "  loss_scale: " << number(o.loss_scale) << "\n"
      << "  max_gap: " << number(o.max_gap) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace proxima::cli
