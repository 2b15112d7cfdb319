#ifndef PROXIMA_OFFLINE_ESTIMATOR_CONFIG_H_
#define PROXIMA_OFFLINE_ESTIMATOR_CONFIG_H_

#include <istream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "proxima/estimation/estimator_options.h"

namespace proxima {

/// Overrides estimator options from a YAML map (the `estimator:` section of
/// a config file `path`), applying its keys in the order of the one key list
/// that WriteEstimatorConfig writes too: force_model (random-walk|force-rate|
/// gauss-markov; first, it sets the state vectors' size: 9, or 12 with the
/// force rate), accelerometer (true|false; adds the bias states),
/// force_time_constant, window, dt, integrator (gl4|rk4),
/// integrator_steps, measurement_weight (10 values), process_weight,
/// arrival_weight, state_lower, state_upper (9 or 12; .inf allowed),
/// arrival_update (ekf|frozen), solver (gauss-newton|ceres), max_iterations,
/// loss (none|huber|cauchy), loss_scale, max_gap. Unknown keys, wrong sizes
/// and bad values throw InputError naming file, line and column (unknown
/// keys before any value is applied).
void ApplyEstimatorConfig(const YAML::Node& map, const std::string& path,
                          EstimatorOptions* options);

/// Applies the `estimator:` section of a config file (as `proxima estimate
/// --tune-only` writes it; its other keys are estimate's options and are
/// not read). Throws InputError naming the file, line and column when
/// the file has no such section or a key is bad.
void ReadEstimatorConfigFile(const std::string& path, EstimatorOptions* options);
/// The same from a stream; `source` names it in errors.
void ParseEstimatorConfig(std::istream& input, const std::string& source,
                          EstimatorOptions* options);

/// A top-level (flat) key of a config file as its text, e.g. the `drag:`
/// that WriteTunedConfig writes with a fitted drag; none when absent.
/// Throws InputError naming the file for an unreadable one.
std::optional<std::string> ReadConfigKey(const std::string& path, const std::string& key);

/// Writes a config file that `--config` reads back: `comments` as # lines,
/// the flat `options` (e.g. tune: none), then every key of ApplyEstimatorConfig
/// in an `estimator:` section. Throws std::runtime_error naming the path if
/// it cannot be written.
void WriteEstimatorConfig(const std::string& path, const EstimatorOptions& options,
                          const std::vector<std::pair<std::string, std::string>>& flat,
                          const std::vector<std::string>& comments);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_ESTIMATOR_CONFIG_H_
