#include "tuning_findings.h"

#include <algorithm>
#include <cmath>

#include "proxima/models/string_printf.h"

namespace proxima::internal {
namespace {

using L = NoiseLevels;
// The innovation check: the mean NIS of a channel outside [1/kNisFactor,
// kNisFactor], or a lag-1 autocorrelation beyond kMaxAutocorrelation, is
// inconsistent with the model.
constexpr double kNisFactor = 2.0;
constexpr double kMaxAutocorrelation = 0.5;

const char* const kChannelNames[6] = {"position x", "position y", "position z",
                                      "velocity x", "velocity y", "velocity z"};
// The measurement level of each channel.
constexpr int kChannelLevels[6] = {L::kPositionXy, L::kPositionXy, L::kPositionZ,
                                   L::kVelocityXy, L::kVelocityXy, L::kVelocityZ};

}  // namespace

InnovationVerdict JudgeInnovations(const std::array<InnovationCheck, 6>& checks,
                                   const LevelBounds& bounds) {
  InnovationVerdict v;
  for (int ch = 0; ch < 6; ++ch) {
    const InnovationCheck& c = checks[ch];
    if (bounds[kChannelLevels[ch]] < 0 && c.nis < 1.0 / kNisFactor) {
      v.notes.push_back(StringPrintf(
          "%s innovations are below the noise of %s's floor (normalised variance %.2f, lag-1 "
          "%+.2f): the measurement is smoother than the floor, not a misfit of the model",
          kChannelNames[ch], L::Name(kChannelLevels[ch]), c.nis, c.autocorrelation));
      continue;
    }
    if (c.nis > kNisFactor || c.nis < 1.0 / kNisFactor) {
      v.messages.push_back(
          StringPrintf("%s innovations have a normalised variance of %.2f (1 expected)",
                       kChannelNames[ch], c.nis));
    }
    if (std::abs(c.autocorrelation) > kMaxAutocorrelation) {
      v.messages.push_back(StringPrintf(
          "%s innovations are correlated (lag-1 %+.2f): the noise is not white, the levels are "
          "approximate",
          kChannelNames[ch], c.autocorrelation));
    }
  }
  return v;
}

NoiseTuningStatus Findings(const std::vector<int>& fitted_levels, const NoiseTuningOptions& options,
                           NoiseTuningResult* r) {
  NoiseTuningStatus status = NoiseTuningStatus::kOk;
  auto raise = [&status](NoiseTuningStatus s) { status = std::max(status, s); };
  const NoiseTuningBounds bounds = DefaultNoiseTuningBounds(options.mass);
  const double max_log_sigma = std::log(options.identifiability_factor);
  for (int i : fitted_levels) {
    if (r->on_bound[i] != 0 || !(r->log_sigma[i] > max_log_sigma)) continue;
    int partner = -1;
    for (int k : fitted_levels) {
      if (k == i || !std::isfinite(r->correlation(i, k))) continue;
      if (partner < 0 || std::abs(r->correlation(i, k)) > std::abs(r->correlation(i, partner))) {
        partner = k;
      }
    }
    std::string message =
        std::string(L::Name(i)) +
        (std::isinf(r->log_sigma[i]) ? " not identifiable (the likelihood is flat along it)"
                                     : StringPrintf(" poorly identified (a factor %.2g at 1 sigma)",
                                                    std::exp(r->log_sigma[i])));
    if (partner >= 0) {
      StringAppendF(&message, "; correlated %+.2f with %s", r->correlation(i, partner),
                    L::Name(partner));
    }
    r->messages.push_back(message);
    raise(NoiseTuningStatus::kPoorlyIdentified);
  }
  // Levels on their floors (one on its ceiling is never chosen:
  // ChooseForceModel).
  for (int i : fitted_levels) {
    if (r->on_bound[i] >= 0) continue;
    r->notes.push_back(StringPrintf(
        "%s on its floor %.3g %s: the data say it is smaller; the floor keeps the estimator well "
        "posed",
        L::Name(i), bounds.lower[i], L::Unit(i)));
  }
  InnovationVerdict innovations = JudgeInnovations(r->innovations, r->on_bound);
  r->messages.insert(r->messages.end(), innovations.messages.begin(), innovations.messages.end());
  r->notes.insert(r->notes.end(), innovations.notes.begin(), innovations.notes.end());
  if (!innovations.consistent()) raise(NoiseTuningStatus::kInconsistent);
  return status;
}

ForceModelChoice ChooseForceModel(const std::vector<ForceModelFit>& fits,
                                  const NoiseTuningBounds& bounds) {
  // Fits that fit rank by consistency first, then BIC: a likelihood is a
  // product of innovation densities that presumes them white, so a lower
  // BIC from correlated innovations is not evidence for the model.
  auto fits_log = [](const ForceModelFit& f) { return f.fitted && f.levels_on_ceiling.empty(); };
  auto better = [](const ForceModelFit& a, const ForceModelFit& b) {
    if (a.consistent != b.consistent) return a.consistent;
    return a.bic < b.bic;
  };
  ForceModelChoice choice;
  for (int j = 0; j < static_cast<int>(fits.size()); ++j) {
    if (fits_log(fits[j]) && (choice.index < 0 || better(fits[j], fits[choice.index]))) {
      choice.index = j;
    }
  }
  std::string misfits;
  for (const ForceModelFit& f : fits) {
    if (!f.fitted) continue;
    const bool passed_over = choice.index >= 0 && f.bic < fits[choice.index].bic;
    if (f.levels_on_ceiling.empty()) {
      if (passed_over) {
        choice.notes.push_back(StringPrintf(
            "%s (BIC %.1f) passed over: its innovations are not white, %s's are (BIC %.1f)",
            ForceModelName(f.model).c_str(), f.bic,
            ForceModelName(fits[choice.index].model).c_str(), fits[choice.index].bic));
      }
      continue;
    }
    const std::string which = ForceModelName(f.model) + " puts " +
                              DescribeLevels(f.levels_on_ceiling, bounds.upper) + " on the ceiling";
    misfits += (misfits.empty() ? "" : "; ") + which;
    if (passed_over) {
      choice.notes.push_back(StringPrintf("%s (BIC %.1f) passed over: it does not fit this log, %s",
                                          ForceModelName(f.model).c_str(), f.bic, which.c_str()));
    }
  }
  if (choice.index < 0) {
    choice.failure = misfits.empty() ? "no force model could be fitted"
                                     : "no force model fits this log: " + misfits +
                                           " (more noise than is physical: units, outliers?)";
  }
  return choice;
}

std::string DescribeLevels(const std::vector<int>& levels, const NoiseLevels& values) {
  std::string text;
  for (int i : levels) {
    StringAppendF(&text, "%s%s (%.3g %s)", text.empty() ? "" : ", ", L::Name(i), values[i],
                  L::Unit(i));
  }
  return text;
}

}  // namespace proxima::internal
