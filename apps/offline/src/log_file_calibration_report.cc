// The words of `proxima calibrate`, for every front end.
#include "proxima/models/string_printf.h"
#include "proxima/offline/log_file_calibration.h"

namespace proxima {
namespace {

void AppendParameters(const CalibrationResult& r, const CalibrationOptions& o, std::string* text) {
  StringAppendF(text, "  %-14s %12s %12s  %s\n", "parameter", "value", "std", "how");
  for (int i = 0; i < kNumCalibrationParameters; ++i) {
    const auto p = static_cast<CalibrationParameter>(i);
    const ParameterSpec& s = o[p];
    if (s.fit) {
      const std::string prior =
          s.prior_sigma > 0 ? StringPrintf(", prior %g +- %g", s.value, s.prior_sigma) : "";
      StringAppendF(text, "  %-14s %12.5g %12.3g  fitted in [%g, %g]%s\n",
                    CalibrationParameterName(p).c_str(), r.value(p), r.sigma(p), s.lower, s.upper,
                    prior.c_str());
    } else {
      StringAppendF(text, "  %-14s %12.5g %12s  held\n", CalibrationParameterName(p).c_str(),
                    r.value(p), "-");
    }
  }
  if (r.fitted.size() > 1 && r.correlation.size() > 0) {
    *text += "  correlation   ";
    for (CalibrationParameter p : r.fitted) {
      StringAppendF(text, " %12s", CalibrationParameterName(p).c_str());
    }
    *text += "\n";
    for (std::size_t a = 0; a < r.fitted.size(); ++a) {
      StringAppendF(text, "  %-14s", CalibrationParameterName(r.fitted[a]).c_str());
      for (std::size_t b = 0; b < r.fitted.size(); ++b) {
        StringAppendF(text, " %12.3f", r.correlation(static_cast<long>(a), static_cast<long>(b)));
      }
      *text += "\n";
    }
  }
}

void AppendFit(const CalibrationResult& r, const CalibrationOptions& o, std::string* text) {
  if (o.objective == CalibrationObjective::kPredictionError) {
    // The nuisance force and what it costs each fitted parameter.
    const NuisanceNoiseLevels& n = r.noise_levels;
    for (int g = 0; g < 2; ++g) {
      StringAppendF(text,
                    "  noise %-8s position %.3g m, velocity %.3g m/s; force: white %.3g N sqrt(s), "
                    "random walk %.3g N/sqrt(s), rate walk %.3g N/s/sqrt(s)\n",
                    g == 0 ? "x, y" : "z", n.position[g], n.velocity[g], n.force_white_noise[g],
                    n.force_random_walk[g], n.force_rate_random_walk[g]);
    }
    *text += "  nuisance force leaves";
    for (CalibrationParameter p : r.fitted) {
      StringAppendF(text, " %s %.2g", CalibrationParameterName(p).c_str(),
                    r.information_retained[static_cast<int>(p)]);
    }
    StringAppendF(text, " of the information (%d noise rounds)\n", r.noise_rounds);
  }
  const CeilingFormComparison& forms = r.ceiling_forms;
  if (forms.preferred != CeilingModel::kNone) {
    StringAppendF(text,
                  "  ceiling form   chi-square %.4g momentum, %.4g stress (inverted "
                  "Cheeseman-Bennett): %s preferred, evidence %.3g (%s above %g)\n",
                  forms.momentum_chi_square, forms.stress_chi_square,
                  CeilingModelName(forms.preferred).c_str(), forms.evidence,
                  forms.evidence > CeilingFormComparison::kDecisive ? "decisive" : "not decisive",
                  CeilingFormComparison::kDecisive);
  }
  StringAppendF(
      text, "  fit            RMS position %.4f m, velocity %.4f m/s; reduced chi-square %.3g\n",
      r.rms_position_error, r.rms_velocity_error, r.reduced_chi_square);
  StringAppendF(text,
                "  solver         %s (%s), %d evaluations, %d segments, %d residuals, %.2f s\n",
                CalibrationStatusName(r.status).c_str(), r.message.c_str(), r.evaluations,
                r.segments, r.residuals, r.solve_time);
  for (const std::string& name : r.at_bounds) {
    StringAppendF(text, "  warning        %s ended on a bound: widen it or check the data\n",
                  name.c_str());
  }
}

}  // namespace

std::string LogFileCalibration::FullReport() const {
  const bool fit_mass = options[CalibrationParameter::kMass].fit;
  const std::string mass = fit_mass
                               ? "fitted"
                               : StringPrintf("%.3f", options[CalibrationParameter::kMass].value) +
                                     " kg from " + mass_origin;
  std::string text = StringPrintf("proxima calibrate: %zu log%s, mass %s\n", paths.size(),
                                  paths.size() == 1 ? "" : "s", mass.c_str());
  for (const std::string& line : skipped)
    StringAppendF(&text, "  skipped        %s\n", line.c_str());
  if (shortcut) {
    StringAppendF(&text, "  hover throttle %.4f -> T_max %.2f N (the shortcut, curve %.3f)\n",
                  *hover_throttle, shortcut->value(CalibrationParameter::kMaxThrust),
                  options[CalibrationParameter::kThrustCurve].value);
  }
  if (used_shortcut) {
    StringAppendF(&text, "  --hover-shortcut: %s\n", result.message.c_str());
  } else {
    AppendParameters(result, options, &text);
    AppendFit(result, options, &text);
  }
  if (result.status == CalibrationStatus::kNotIdentifiable) {
    StringAppendF(&text, "  not identifiable: %s\n", result.message.c_str());
    StringAppendF(&text, "  what the data do give: T_max / m = %.4f +- %.4f N/kg\n",
                  result.max_thrust_per_mass, result.max_thrust_per_mass_sigma);
  } else if (result.status == CalibrationStatus::kPoorFit) {
    StringAppendF(&text, "  poor fit: %s\n", result.message.c_str());
  }
  return text;
}

}  // namespace proxima
