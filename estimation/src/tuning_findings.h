#ifndef PROXIMA_ESTIMATION_SRC_TUNING_FINDINGS_H_
#define PROXIMA_ESTIMATION_SRC_TUNING_FINDINGS_H_

#include <array>
#include <string>
#include <vector>

#include "proxima/estimation/noise_levels.h"
#include "proxima/estimation/noise_tuning.h"

namespace proxima::internal {

/// Per level: -1 on its floor, +1 on its ceiling, 0 inside (or not fitted).
using LevelBounds = std::array<int, NoiseLevels::kCount>;

/// What the innovation check says of a fit.
struct InnovationVerdict {
  std::vector<std::string> messages;  ///< each inconsistency
  std::vector<std::string> notes;     ///< channels explained by a level's floor
  bool consistent() const { return messages.empty(); }
};

/// Judges the innovations of the six channels (position x, y, z, velocity
/// x, y, z): a mean NIS outside [1/2, 2] or a lag-1 autocorrelation beyond
/// 0.5 is inconsistent with the model. A channel whose measurement level
/// is on its floor with a NIS below 1/2 is not: its measurement is smoother
/// than the floor lets the filter believe, and its innovations, small and
/// slow beside that noise, say nothing of the force model (a note).
InnovationVerdict JudgeInnovations(const std::array<InnovationCheck, 6>& checks,
                                   const LevelBounds& bounds);

/// The findings of the chosen fit (its `fitted_levels`, with the result's
/// uncertainty, bounds and innovations) as the result's messages and notes;
/// returns the worst status.
NoiseTuningStatus Findings(const std::vector<int>& fitted_levels, const NoiseTuningOptions& options,
                           NoiseTuningResult* result);

/// The tuner's choice among the force models' fits.
struct ForceModelChoice {
  int index = -1;                  ///< into the fits; -1 when none fits
  std::vector<std::string> notes;  ///< the fits of lower BIC passed over, and why
  std::string failure;             ///< why none fits (when index is -1)
};

/// The fit of lowest BIC with no level on its ceiling (a model that needs
/// more noise than is physical does not describe the log, and an estimator
/// weighted by it can fail) and, where some have white innovations
/// (ForceModelFit::consistent), of those. None when every fit failed or has
/// a level on its ceiling; where none is consistent, the lowest BIC (the
/// result's status then says kInconsistent, with the channels).
ForceModelChoice ChooseForceModel(const std::vector<ForceModelFit>& fits,
                                  const NoiseTuningBounds& bounds);

/// "velocity_z (2 m/s), force_process_z (14.7 N)": levels with their values.
std::string DescribeLevels(const std::vector<int>& levels, const NoiseLevels& values);

}  // namespace proxima::internal

#endif  // PROXIMA_ESTIMATION_SRC_TUNING_FINDINGS_H_
