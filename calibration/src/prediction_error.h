// The prediction-error objective's Kalman filter: its gains for a set of
// noise levels, and the maximum-likelihood levels for given parameters.
#ifndef PROXIMA_CALIBRATION_SRC_PREDICTION_ERROR_H_
#define PROXIMA_CALIBRATION_SRC_PREDICTION_ERROR_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calibration_objective.h"

namespace proxima::calibration_internal {

using Parameters = std::array<double, kNumCalibrationParameters>;

// The first guess: the options' measurement sigmas and force random walk
// (5 % of the weight per sqrt(s) when unset).
NuisanceNoiseLevels InitialNoiseLevels(const CalibrationOptions& options, double mass);

// The filter's gains over every log for the levels, with the mass of theta
// (plus each log's payload), into `gains` (its storage reused). The force
// starts each run with a standard deviation of
// `initial_force_sigma_per_weight` times the weight; 0 (with zero force
// noise) holds it at zero.
void ComputeFilterGains(const std::vector<Samples>& logs, const NuisanceNoiseLevels& levels,
                        double mass, FilterGains* gains,
                        double initial_force_sigma_per_weight = 0.1);

// The negative log-likelihood of the innovations at theta under the
// levels, up to a constant; +inf if the model fails. `workspace` (may be
// null) holds the gains between calls.
double NegativeLogLikelihood(const std::vector<Samples>& logs, const CalibrationOptions& options,
                             bool use_voltage, CeilingModel ceiling, const Parameters& theta,
                             const NuisanceNoiseLevels& levels, FilterGains* workspace);

// The RMS of the filter's position and velocity innovations at theta [m,
// m/s] (the residuals are whitened; these are in the data's units).
std::array<double, 2> InnovationRms(const std::vector<Samples>& logs,
                                    const CalibrationOptions& options, bool use_voltage,
                                    CeilingModel ceiling, const Parameters& theta,
                                    const FilterGains& gains);

// The maximum-likelihood levels at theta (BOBYQA over their logarithms,
// from `start`, and with `explore` from other starts too) and how much they lower the negative
// log-likelihood from `start`'s; nullopt, with NLopt's message, if NLopt fails.
struct FittedNoiseLevels {
  NuisanceNoiseLevels levels;
  double improvement = 0.0;
};
std::optional<FittedNoiseLevels> FitNoiseLevels(const std::vector<Samples>& logs,
                                                const CalibrationOptions& options, bool use_voltage,
                                                CeilingModel ceiling, const Parameters& theta,
                                                const NuisanceNoiseLevels& start, bool explore,
                                                std::string* message);

}  // namespace proxima::calibration_internal

#endif  // PROXIMA_CALIBRATION_SRC_PREDICTION_ERROR_H_
