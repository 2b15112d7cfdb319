#include "proxima/offline/vehicle_file.h"

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "proxima/datasets/input_error.h"
#include "proxima/models/string_printf.h"

namespace proxima {
namespace {

double ReadNumber(const std::string& path, const YAML::Node& node, const std::string& key) {
  const YAML::Mark mark = node.Mark();
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    throw InputError(path, mark.line + 1, mark.column + 1, "'" + key + "' must be a finite number");
  }
  return value;
}

// The vehicle file's scalar keys, in the order they are written.
std::vector<std::pair<std::string, double*>> VehicleScalars(VehicleParameters* v) {
  return {{"mass", &v->mass},
          {"arm_length", &v->arm_length},
          {"rotor_radius", &v->rotor_radius},
          {"thrust_coefficient", &v->thrust_coefficient},
          {"torque_to_thrust", &v->torque_to_thrust},
          {"max_rotor_thrust", &v->max_rotor_thrust},
          {"motor_time_constant", &v->motor_time_constant},
          {"top_offset", &v->top_offset},
          {"drag_horizontal", &v->drag.horizontal},
          {"drag_vertical", &v->drag.vertical},
          {"throttle_max_thrust", &v->thrust_model.max_thrust},
          {"throttle_curve", &v->thrust_model.curve},
          {"throttle_reference_voltage", &v->thrust_model.reference_voltage}};
}

}  // namespace

VehicleParameters ReadVehicleFile(const std::string& path, VehicleParameters defaults) {
  std::ifstream file(path);
  if (!file) throw InputError(path, 0, 0, "cannot open vehicle file");
  return ParseVehicleYaml(file, path, defaults);
}

VehicleParameters ParseVehicleYaml(std::istream& input, const std::string& path,
                                   VehicleParameters defaults) {
  YAML::Node root;
  try {
    root = YAML::Load(input);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1, e.msg);
  }
  if (!root.IsMap()) {
    throw InputError(path, 1, 1, "a vehicle file must be a map of key: value");
  }
  VehicleParameters v = defaults;
  const std::vector<std::pair<std::string, double*>> list = VehicleScalars(&v);
  const std::map<std::string, double*> scalars(list.begin(), list.end());
  for (const auto& entry : root) {
    const YAML::Mark mark = entry.first.Mark();
    if (!entry.first.IsScalar()) {
      throw InputError(path, mark.line + 1, mark.column + 1, "a vehicle key must be a word");
    }
    const std::string key = entry.first.as<std::string>();
    if (const auto it = scalars.find(key); it != scalars.end()) {
      *it->second = ReadNumber(path, entry.second, key);
    } else if (key == "linear_drag") {  // older files: one isotropic coefficient
      v.drag = RotorDrag::Isotropic(ReadNumber(path, entry.second, key));
    } else if (key == "inertia") {
      if (!entry.second.IsSequence() || entry.second.size() != 3) {
        throw InputError(path, mark.line + 1, mark.column + 1,
                         "'inertia' must be a list [Jxx, Jyy, Jzz] in kg m^2");
      }
      for (int i = 0; i < 3; ++i) {
        v.inertia[i] = ReadNumber(path, entry.second[i], "inertia");
      }
    } else {
      throw InputError(path, mark.line + 1, mark.column + 1, "unknown vehicle key '" + key + "'");
    }
  }
  std::string error;
  if (!v.IsValid(&error)) throw InputError(path, 0, 0, error);
  return v;
}

void WriteVehicleFile(const std::string& path, const VehicleParameters& vehicle,
                      const std::vector<std::string>& comments) {
  std::ofstream out(path);
  for (const std::string& line : comments) out << "# " << line << "\n";
  VehicleParameters v = vehicle;
  for (const auto& [key, value] : VehicleScalars(&v)) {
    out << key << ": " << StringPrintf("%.9g", *value) << "\n";
  }
  out << "inertia: [" << v.inertia[0] << ", " << v.inertia[1] << ", " << v.inertia[2] << "]\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write the vehicle file " + path);
}

VehicleSource ReadVehicleSource(const std::string& vehicle_file, std::optional<double> mass,
                                const std::string& mass_origin) {
  VehicleSource source;
  if (!vehicle_file.empty()) {
    source.vehicle = ReadVehicleFile(vehicle_file);
    source.vehicle_origin = vehicle_file;
  }
  if (mass) {
    source.mass = mass;
    source.mass_origin = mass_origin;
  }
  return source;
}

}  // namespace proxima
