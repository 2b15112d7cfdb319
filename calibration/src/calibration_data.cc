#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "calibration_objective.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/models/vehicle_parameters.h"

namespace proxima::calibration_internal {
namespace {

// Each rotor plane's distance to the ceiling from the top's, at the ZYX
// attitude (roll, pitch, yaw), as the plant places them.
std::array<double, 4> RotorDistances(double top_distance, const std::array<double, 3>& attitude,
                                     const RotorGeometry& rotors, double top_offset) {
  const double sr = std::sin(attitude[0]), cr = std::cos(attitude[0]);
  const double sp = std::sin(attitude[1]), cp = std::cos(attitude[1]);
  // The world-z row of the body-to-world rotation.
  const Eigen::Vector3d up(-sp, cp * sr, cp * cr);
  std::array<double, 4> d;
  for (int i = 0; i < 4; ++i) {
    d[i] = top_distance + up.z() * top_offset - up.dot(rotors.positions[i]);
  }
  return d;
}

}  // namespace

Samples PrepareSamples(const CalibrationLog& log, const CalibrationOptions& options,
                       bool needs_voltage, bool needs_ceiling, bool needs_thrust_map) {
  const FlightLog& f = *log.log;
  auto need = [&](const char* column, const char* why) -> const std::vector<double>& {
    if (!f.HasColumn(column)) {
      throw LogFormatError(log.name, 0, 0, std::string("no '") + column + "' column, which " + why);
    }
    return f.Column(column);
  };
  const char* kStates[] = {"x", "y", "z", "vx", "vy", "vz"};
  const char* kAngles[] = {"roll", "pitch", "yaw"};
  const std::vector<double>& t = need("t", "every fit needs");
  // Newtons serve fits that do not involve the throttle map.
  const bool newtons = !needs_thrust_map && !f.HasColumn("throttle") && f.HasColumn("thrust");
  const std::vector<double>& throttle =
      newtons
          ? f.Column("thrust")
          : need("throttle", needs_thrust_map
                                 ? "the throttle-to-thrust map is fitted from"
                                 : "(or 'thrust' in newtons) the command that drives the model");
  const std::vector<double>* voltage =
      needs_voltage ? &need("voltage", "the voltage compensation needs") : nullptr;
  const std::vector<double>* ceiling =
      needs_ceiling ? &need("ceiling_distance", "fitting the ceiling alpha needs") : nullptr;
  // The state's own time: the log's capture times, else t minus the latency.
  const std::vector<double>* captured = f.HasColumn("t_capture") ? &f.Column("t_capture") : nullptr;
  std::vector<const std::vector<double>*> states, angles;
  for (const char* c : kStates) states.push_back(&need(c, "every fit needs"));
  for (const char* c : kAngles) angles.push_back(&need(c, "every fit needs"));

  const RotorGeometry rotors = RotorGeometry::QuadX(options.arm_length);
  Samples s;
  s.payload = log.payload;
  s.thrust_in_newtons = newtons;
  // Segments over the measurements; a hole (a row that cannot be used)
  // ends one, as does a gap between rows or a segment's full duration.
  std::size_t segment_start = 0;
  auto close_segment = [&] {
    if (s.pv.size() >= segment_start + 2) s.segments.emplace_back(segment_start, s.pv.size() - 1);
    segment_start = s.pv.size();
  };
  for (std::size_t r = 0; r < t.size(); ++r) {
    bool usable =
        std::isfinite(throttle[r]) && throttle[r] >= 0.0 && (newtons || throttle[r] <= 1.0);
    int finite_states = 0;
    for (const auto* c : states) finite_states += std::isfinite((*c)[r]);
    for (const auto* c : angles) usable = usable && std::isfinite((*c)[r]);
    if (voltage) usable = usable && std::isfinite((*voltage)[r]) && (*voltage)[r] > 0.0;
    if (ceiling) {
      // In contact, or next to a row in contact (the impact may fall between).
      for (std::size_t n = r == 0 ? 0 : r - 1; n <= std::min(r + 1, t.size() - 1); ++n) {
        usable = usable && !((*ceiling)[n] <= options.contact_distance);
      }
      usable = usable && std::isfinite((*ceiling)[r]);
    }
    // A row with the whole state is a measurement; one with none (between
    // a multi-rate log's fixes) a command only; a partial state (a dropped
    // value, a row beyond the limits) a hole.
    const bool fix = finite_states == 6;
    usable = usable && (fix || finite_states == 0);
    const bool open = s.pv.size() > segment_start;  // the segment has a measurement
    // Measurement times must increase too (a dropped frame repeats one).
    if (fix && open && captured && !((*captured)[r] > s.measured_t.back())) usable = false;
    if (!usable) {  // a hole: the integration cannot cross it
      close_segment();
      continue;
    }
    if (open && (t[r] - s.t.back() > options.max_gap ||
                 (fix && t[r] - s.t[s.command[segment_start]] > options.segment_duration + 1e-9))) {
      const bool gap = t[r] - s.t.back() > options.max_gap;
      close_segment();
      // Consecutive segments share their boundary measurement.
      if (!gap) segment_start = s.pv.size() - 1;
    }
    s.t.push_back(t[r]);
    s.throttle.push_back(throttle[r]);
    s.voltage.push_back(voltage ? (*voltage)[r] : std::nan(""));
    const std::array<double, 3> attitude = {(*angles[0])[r], (*angles[1])[r], (*angles[2])[r]};
    s.rotor_distances.push_back(
        ceiling ? RotorDistances((*ceiling)[r], attitude, rotors, options.top_offset)
                : std::array<double, 4>{NAN, NAN, NAN, NAN});
    s.attitude.push_back(attitude);
    if (!fix) continue;
    s.measured_t.push_back(captured && std::isfinite((*captured)[r])
                               ? (*captured)[r]
                               : t[r] - options.measurement_latency);
    std::array<double, 6> pv;
    for (int i = 0; i < 6; ++i) pv[i] = (*states[i])[r];
    s.pv.push_back(pv);
    s.command.push_back(s.t.size() - 1);
  }
  close_segment();
  s.min_rotor_distance = std::numeric_limits<double>::infinity();
  for (const auto& rotor : s.rotor_distances) {
    for (double d : rotor) {
      if (std::isfinite(d)) s.min_rotor_distance = std::min(s.min_rotor_distance, d);
    }
  }
  if (s.segments.empty()) {
    throw LogFormatError(log.name, 0, 0,
                         "no two consecutive usable samples (finite state, attitude and "
                         "throttle in [0, 1], rows at most max_gap apart)");
  }
  return s;
}

}  // namespace proxima::calibration_internal
