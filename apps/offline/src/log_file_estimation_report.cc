// The words of `proxima estimate`, for every front end.
#include <cmath>

#include "proxima/datasets/flight_log_schema.h"
#include "proxima/estimation/noise_levels.h"
#include "proxima/models/string_printf.h"
#include "proxima/offline/log_file_estimation.h"

namespace proxima {
namespace {

void AppendAccelerometer(const LogFileEstimate& e, std::string* text) {
  const EstimatorOptions& o = e.estimator_options;
  if (o.model.accelerometer) {
    const double measured = e.tuning ? e.tuning->specific_force_noise : 0.0;
    const std::string source =
        measured >= kMinSpecificForceNoise ? "from the log"
        : measured > 0.0 ? StringPrintf("the floor; the log's differences read %.3g", measured)
                         : "not tuned";
    StringAppendF(text,
                  "  accelerometer    ax, ay, az with a bias state: white noise %.3g m/s^2 (%s), "
                  "bias walk %.3g m/s^2/sqrt(s)\n",
                  AccelerometerNoiseOf(o).specific_force, source.c_str(),
                  AccelerometerNoiseOf(o).bias_walk);
  } else if (LogHasSpecificForce(e.prepared.log)) {
    StringAppendF(text,
                  "  accelerometer    in the log, not used (--accelerometer %s, force model %s)\n",
                  AccelerometerUseName(e.options.accelerometer).c_str(),
                  ForceModelName(e.preset.model.force_model).c_str());
  }
}

void AppendDrag(const LogFileEstimate& e, std::string* text) {
  if (e.drag.IsZero()) {
    StringAppendF(text, "  rotor drag       none in the model (--drag %s)\n",
                  DragChoiceName(e.options.drag).c_str());
    return;
  }
  StringAppendF(text,
                "  rotor drag       horizontal %.3g, vertical %.3g N s/m from %s, in the model; "
                "fx, fy, fz include it (its share in fx_drag, fy_drag, fz_drag)\n",
                e.drag.horizontal, e.drag.vertical, e.drag_origin.c_str());
}

void AppendRun(const LogFileEstimate& e, std::string* text) {
  const LogEstimationSummary& s = e.estimation->summary;
  const std::string grid =
      e.options.rate > 0 ? StringPrintf("grid %g Hz", e.options.rate) : "every sample";
  StringAppendF(text,
                "  steps            %d at %.1f Hz (%s); %d resets, %d solver failures, "
                "%d on a bound\n",
                s.steps, s.rates.samples, grid.c_str(), s.resets, s.solver_failures, s.on_bound);
  if (s.windows > 0) {
    StringAppendF(text,
                  "  smoothing        %d windows started from the EKF: %d converged, %d at "
                  "the iteration limit, %d failed (column status, per window)\n",
                  s.windows, s.windows - s.iteration_limits - s.solver_failures, s.iteration_limits,
                  s.solver_failures);
  }
  // Decimating a dense log throws samples away; offline they are free.
  if (e.options.rate > 0.0 && e.log_rate > 1.25 * s.rates.samples) {
    StringAppendF(text,
                  "  rate             the log has %.0f rows a second and the estimator ran at %.0f "
                  "Hz: the estimate is best from every sample (--rate 0, the default)\n",
                  e.log_rate, s.rates.samples);
  }
  StringAppendF(text, "  channels         position %.1f Hz, velocity %.1f Hz", s.rates.position,
                s.rates.velocity);
  if (s.accelerometer) StringAppendF(text, ", accelerometer %.1f Hz", s.rates.specific_force);
  StringAppendF(text, ", inputs %.1f Hz\n", s.rates.samples);
  for (const SkippedSamples& skipped : s.skipped) {
    StringAppendF(text, "  skipped          %s\n", DescribeSkipped(skipped).c_str());
  }
  if (s.thrust_unreliable > 0) {
    StringAppendF(text,
                  "  thrust           %d samples with a saturated throttle (>= %.2f): their "
                  "thrust is left to the model, not made a force (column thrust_reliable)\n",
                  s.thrust_unreliable, kSaturatedThrottle);
  }
  StringAppendF(text, "  solve time       median %.3f ms  p99 %.3f ms  max %.3f ms\n",
                1e3 * s.solve_time.median, 1e3 * s.solve_time.p99, 1e3 * s.solve_time.max);
  if (s.has_truth) {
    StringAppendF(text, "  RMS error        fx %.4f N  fy %.4f N  fz %.4f N  (against f*_true)\n",
                  s.rms_error[0], s.rms_error[1], s.rms_error[2]);
  }
}

}  // namespace

std::string TuningReport(const LogTuningResult& tuned, const EstimatorOptions& preset,
                         const std::string& preset_name) {
  const NoiseTuningResult& r = tuned.tuning;
  std::string text = StringPrintf(
      "  tuning           %s: maximum likelihood of %d innovations (%d segments), "
      "%d evaluations, %.2f s\n",
      NoiseTuningStatusName(r.status).c_str(), r.samples_used, r.segments, r.evaluations,
      r.solve_time);
  for (const std::string& m : r.messages) StringAppendF(&text, "    %s\n", m.c_str());
  if (!r.usable()) {
    StringAppendF(&text, "    the estimate uses the preset %s unchanged\n", preset_name.c_str());
    return text;
  }
  StringAppendF(&text, "  log-likelihood   %.1f (preset %s: %.1f)\n", r.log_likelihood,
                preset_name.c_str(), r.initial_log_likelihood);
  StringAppendF(&text, "  force model      %s", ForceModelName(r.force_model).c_str());
  if (r.force_model == ForceModel::kGaussMarkov) {
    StringAppendF(&text, " (tau %.3g s, x%.2f)", r.force_time_constant,
                  std::exp(r.time_constant_log_sigma));
  }
  text += " by BIC:";
  for (const ForceModelFit& f : r.fits) {
    StringAppendF(&text, " %s %s", ForceModelName(f.model).c_str(),
                  f.fitted ? StringPrintf("%.1f", f.bic).c_str() : "failed");
    if (!f.fitted) continue;
    if (!f.levels_on_ceiling.empty()) {
      text += " (a level on its ceiling)";
    } else if (!f.consistent) {
      text += " (inconsistent)";
    }
  }
  text += "\n";
  const NoiseLevels before = NoiseLevelsOf(preset);
  text += "  level                       tuned   1-sigma     preset\n";
  const bool rate = r.force_model == ForceModel::kForceRate;
  for (int i = 0; i < NoiseLevels::kCount; ++i) {
    if (!rate && (i == NoiseLevels::kForceRateProcessXy || i == NoiseLevels::kForceRateProcessZ)) {
      continue;
    }
    const std::string spread = r.on_bound[i] < 0   ? "floor"
                               : r.on_bound[i] > 0 ? "ceiling"
                               : std::isfinite(r.log_sigma[i])
                                   ? StringPrintf("x%.2f", std::exp(r.log_sigma[i]))
                                   : "-";
    const std::string preset_level =
        before[i] > 0.0 ? StringPrintf("%9.3g", before[i]) : "        -";
    StringAppendF(&text, "  %-21s %9.3g %-4s %7s  %s\n", NoiseLevels::Name(i), r.levels[i],
                  NoiseLevels::Unit(i), spread.c_str(), preset_level.c_str());
  }
  text += "  innovations      NIS";
  for (const InnovationCheck& c : r.innovations) StringAppendF(&text, " %.2f", c.nis);
  text += ", lag-1 autocorrelation";
  for (const InnovationCheck& c : r.innovations) {
    StringAppendF(&text, " %+.2f", c.autocorrelation);
  }
  StringAppendF(&text, " (p, v: x y z); %.2f %% beyond the 99.9 %% quantile\n",
                100.0 * r.outlier_fraction);
  StringAppendF(&text, "  robust loss      Huber at %.2f sigma of a measurement block\n",
                tuned.options.loss_scale);
  for (const std::string& n : r.notes) StringAppendF(&text, "  note: %s\n", n.c_str());
  return text;
}

std::string LogFileEstimate::FullReport() const {
  const std::string source =
      tuning ? "tuned from preset " + options.preset : "preset " + options.preset;
  std::string text = StringPrintf("proxima estimate: %s (%s, %s) on %s, mass %.3f kg from %s\n",
                                  EstimatorKindName(options.estimator).c_str(),
                                  EstimationModeName(options.mode).c_str(), source.c_str(),
                                  path.c_str(), mass, prepared.mass_origin.c_str());
  if (tuning) text += TuningReport(*tuning, preset, options.preset);
  for (const std::string& line : guard)
    StringAppendF(&text, "  guard            %s\n", line.c_str());
  AppendAccelerometer(*this, &text);
  AppendDrag(*this, &text);
  if (estimation) AppendRun(*this, &text);
  return text;
}

std::string LogFileEstimate::BriefReport() const {
  std::string text =
      StringPrintf("%s: %s %s, %s", path.c_str(), EstimatorKindName(options.estimator).c_str(),
                   EstimationModeName(options.mode).c_str(),
                   ForceModelName(estimator_options.model.force_model).c_str());
  if (tuning) {
    StringAppendF(&text, " (tuning %s)", NoiseTuningStatusName(tuning->tuning.status).c_str());
  }
  if (estimation) {
    const LogEstimationSummary& s = estimation->summary;
    StringAppendF(&text, ", %d steps at %.1f Hz, %d solver failures", s.steps, s.rates.samples,
                  s.solver_failures);
    if (s.has_truth) {
      StringAppendF(&text, ", RMS %.4f %.4f %.4f N", s.rms_error[0], s.rms_error[1],
                    s.rms_error[2]);
    }
  }
  StringAppendF(&text, ", %.2f s", wall_time);
  return text;
}

}  // namespace proxima
