#include "proxima/offline/estimator_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "proxima/datasets/input_error.h"

namespace proxima {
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

std::string FormatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", v);
  return text;
}

std::string FormatVector(const Eigen::VectorXd& v) {
  std::string text = "[";
  for (int i = 0; i < v.size(); ++i) text += (i ? ", " : "") + FormatNumber(v[i]);
  return text + "]";
}

// One key of the `estimator:` section: how it is read into the options and
// written back from them. The one list of the keys, in the order they are
// applied and written.
struct EstimatorKey {
  const char* name;
  std::function<void(const Reader&, const YAML::Node&, EstimatorOptions*)> read;
  std::function<std::string(const EstimatorOptions&)> write;
};

template <typename T>
EstimatorKey NumberKey(const char* name, T EstimatorOptions::*field) {
  return {name,
          [=](const Reader& read, const YAML::Node& node, EstimatorOptions* o) {
            if constexpr (std::is_same_v<T, int>) {
              o->*field = read.Integer(node, name);
            } else {
              o->*field = read.Number(node, name);
            }
          },
          [=](const EstimatorOptions& o) {
            if constexpr (std::is_same_v<T, int>) {
              return std::to_string(o.*field);
            } else {
              return FormatNumber(o.*field);
            }
          }};
}

// A vector over the states (or, with `measurements`, over y), whose size
// the force model and the accelerometer read before it decide.
EstimatorKey VectorKey(const char* name, Eigen::VectorXd EstimatorOptions::*field,
                       bool measurements = false) {
  return {name,
          [=](const Reader& read, const YAML::Node& node, EstimatorOptions* o) {
            const int size = measurements ? o->model.MeasurementCount() : o->model.StateCount();
            o->*field = read.Vector(node, name, size);
          },
          [=](const EstimatorOptions& o) { return FormatVector(o.*field); }};
}

// A word, parsed and named by the library's Parse* and *Name functions.
template <typename T, class Parse, class Name>
EstimatorKey ChoiceKey(const char* name, T EstimatorOptions::*field, Parse parse, Name word) {
  return {name,
          [=](const Reader& read, const YAML::Node& node, EstimatorOptions* o) {
            o->*field = read.Choice(node, name, parse);
          },
          [=](const EstimatorOptions& o) { return word(o.*field); }};
}

const std::vector<EstimatorKey>& EstimatorKeys() {
  static const std::vector<EstimatorKey> keys = {
      // The force model first: it sets the size of the state vectors.
      {"force_model",
       [](const Reader& read, const YAML::Node& node, EstimatorOptions* o) {
         try {
           *o = WithForceModel(*o, read.Choice(node, "force_model", ParseForceModel));
         } catch (const std::invalid_argument& e) {
           read.Fail(node, e.what());
         }
       },
       [](const EstimatorOptions& o) { return ForceModelName(o.model.force_model); }},
      // Then the accelerometer: it adds a channel and the bias states.
      {"accelerometer",
       [](const Reader& read, const YAML::Node& node, EstimatorOptions* o) {
         try {
           *o = read.Boolean(node, "accelerometer")
                    ? (o->model.accelerometer ? *o : WithAccelerometer(*o))
                    : WithoutAccelerometer(*o);
         } catch (const std::invalid_argument& e) {
           read.Fail(node, e.what());
         }
       },
       [](const EstimatorOptions& o) {
         return std::string(o.model.accelerometer ? "true" : "false");
       }},
      NumberKey("force_time_constant", &EstimatorOptions::force_time_constant),
      NumberKey("window", &EstimatorOptions::window),
      NumberKey("dt", &EstimatorOptions::dt),
      ChoiceKey("integrator", &EstimatorOptions::integrator, ParseIntegratorKind,
                IntegratorKindName),
      NumberKey("integrator_steps", &EstimatorOptions::integrator_steps),
      VectorKey("measurement_weight", &EstimatorOptions::measurement_weight, true),
      VectorKey("process_weight", &EstimatorOptions::process_weight),
      VectorKey("arrival_weight", &EstimatorOptions::arrival_weight),
      VectorKey("state_lower", &EstimatorOptions::state_lower),
      VectorKey("state_upper", &EstimatorOptions::state_upper),
      ChoiceKey("arrival_update", &EstimatorOptions::arrival_update, ParseArrivalCostUpdate,
                ArrivalCostUpdateName),
      ChoiceKey("solver", &EstimatorOptions::solver, ParseWindowSolver, WindowSolverName),
      NumberKey("max_iterations", &EstimatorOptions::max_iterations),
      ChoiceKey("loss", &EstimatorOptions::loss, ParseRobustLoss, RobustLossName),
      NumberKey("loss_scale", &EstimatorOptions::loss_scale),
      NumberKey("max_gap", &EstimatorOptions::max_gap),
  };
  return keys;
}

}  // namespace

void ApplyEstimatorConfig(const YAML::Node& root, const std::string& path, EstimatorOptions* o) {
  const Reader read(path);
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) read.Fail(entry.first, "an estimator key must be a word");
    const std::string key = entry.first.as<std::string>();
    const auto& keys = EstimatorKeys();
    if (std::none_of(keys.begin(), keys.end(),
                     [&](const EstimatorKey& k) { return key == k.name; })) {
      read.Fail(entry.first, "unknown estimator key '" + key + "'");
    }
  }
  for (const EstimatorKey& key : EstimatorKeys()) {
    if (const YAML::Node node = root[key.name]) key.read(read, node, o);
  }
  std::string error;
  if (!o->IsValid(&error)) {
    read.Fail(root, error);
  }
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

std::optional<std::string> ReadConfigKey(const std::string& path, const std::string& key) {
  std::ifstream input(path);
  if (!input) throw InputError(path, 0, 0, "cannot open the config");
  YAML::Node root;
  try {
    root = YAML::Load(input);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1, e.msg);
  }
  const YAML::Node value = root.IsMap() ? root[key] : YAML::Node();
  if (!value || !value.IsScalar()) return std::nullopt;
  return value.as<std::string>();
}

void WriteEstimatorConfig(const std::string& path, const EstimatorOptions& o,
                          const std::vector<std::pair<std::string, std::string>>& flat,
                          const std::vector<std::string>& comments) {
  std::ofstream out(path);
  for (const std::string& c : comments) out << "# " << c << "\n";
  for (const auto& [key, value] : flat) out << key << ": " << value << "\n";
  out << "estimator:\n";
  for (const EstimatorKey& key : EstimatorKeys())
    out << "  " << key.name << ": " << key.write(o) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace proxima
