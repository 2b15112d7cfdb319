// The words of `proxima simulate`, for every front end.
#include <cmath>

#include "proxima/closed_loop/simulation.h"
#include "proxima/models/string_printf.h"

namespace proxima {

std::string SimulationResult::FullReport() const {
  const SimulationOptions& o = options;
  const SimulationSummary& s = summary;
  std::string text;
  StringAppendF(&text,
                "proxima simulate: %s, ceiling model %s (alpha %.2f), %.3f m below the ceiling\n",
                ControllerKindName(o.controller).c_str(),
                CeilingModelName(o.plant.proximity.ceiling_model).c_str(), o.plant.proximity.alpha,
                o.approach.target_distance);
  StringAppendF(&text, "  hold window      %.2f s to %.2f s\n", s.hold_start, o.duration);
  StringAppendF(&text, "  distance error   mean %+.4f m  std %.4f m  (true minus commanded)\n",
                s.mean_distance_error, s.std_distance_error);
  StringAppendF(&text, "  position error   mean %.4f m  std %.4f m  (Euclidean)\n",
                s.mean_position_error, s.std_position_error);
  StringAppendF(&text, "  ceiling contact  %.2f s in total; ended stuck: %s\n", s.contact_time,
                s.ended_stuck ? "yes" : "no");
  StringAppendF(&text, "  attitude         max tilt %.1f deg%s\n", s.max_tilt * 180.0 / M_PI,
                s.lost_control ? "; LOST CONTROL (tipped over)" : "");
  const double change =
      s.mean_hover_power > 0.0 ? 100.0 * (s.mean_hold_power / s.mean_hover_power - 1.0) : 0.0;
  StringAppendF(
      &text,
      "  power            %.1f W while holding, %.1f W hovering at the start (%+.1f %%), current "
      "%.2f A\n",
      s.mean_hold_power, s.mean_hover_power, change, s.mean_hold_current);
  StringAppendF(&text, "  motion capture   %d frames, %d dropped; mixer saturated on %d steps\n",
                s.mocap_frames, s.mocap_dropped, s.saturated_steps);
  if (s.nmpc_time.count > 0) {
    StringAppendF(&text,
                  "  NMPC step        median %.3f ms  p99 %.3f ms  max %.3f ms; %d fallbacks\n",
                  1e3 * s.nmpc_time.median, 1e3 * s.nmpc_time.p99, 1e3 * s.nmpc_time.max,
                  s.controller_fallbacks);
  }
  if (s.mhe_time.count > 0) {
    StringAppendF(
        &text, "  estimator step   median %.3f ms  p99 %.3f ms  max %.3f ms; %d failures\n",
        1e3 * s.mhe_time.median, 1e3 * s.mhe_time.p99, 1e3 * s.mhe_time.max, s.estimator_failures);
  }
  return text;
}

}  // namespace proxima
