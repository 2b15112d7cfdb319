#ifndef PROXIMA_APPS_CLI_ESTIMATOR_CONFIG_H_
#define PROXIMA_APPS_CLI_ESTIMATOR_CONFIG_H_

#include <string>

#include <yaml-cpp/yaml.h>

#include "proxima/estimation/estimator_options.h"

namespace proxima::cli {

/// Overrides estimator options from a YAML map (the `estimator:` section of
/// a config file `path`): keys window, dt, integrator (gl4|rk4),
/// integrator_steps, measurement_weight (10 values), process_weight (9),
/// arrival_weight (9), state_lower, state_upper (9; .inf allowed),
/// arrival_update (ekf|frozen), solver (gauss-newton|ceres), max_iterations,
/// loss (none|huber|cauchy), loss_scale, max_gap. Unknown keys, wrong sizes
/// and bad values throw InputFileError naming file, line and column.
void ApplyEstimatorConfig(const YAML::Node& map, const std::string& path,
                          EstimatorOptions* options);

}  // namespace proxima::cli

#endif  // PROXIMA_APPS_CLI_ESTIMATOR_CONFIG_H_
