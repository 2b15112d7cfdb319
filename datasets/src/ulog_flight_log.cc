#include "proxima/datasets/ulog_flight_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>

#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/hover_throttle.h"

namespace proxima {
namespace {

constexpr double kMicroseconds = 1e-6;

// The sample index at or before time t (the latest not after it), or -1.
long LatestAtOrBefore(const std::vector<std::uint64_t>& times, std::uint64_t t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  return static_cast<long>(it - times.begin()) - 1;
}

// The topic with its samples in time order (a copy in *storage if the log
// has them out of order, e.g. after a time reset), or nullptr if it has none.
const ULogTopic* UsableTopic(const ULogFile& ulog, const std::string& name,
                             std::deque<ULogTopic>* storage) {
  const ULogTopic* topic = ulog.FindTopic(name);
  if (!topic || topic->samples == 0 || !topic->decoded()) return nullptr;
  if (std::is_sorted(topic->timestamps.begin(), topic->timestamps.end())) return topic;
  std::vector<std::size_t> order(topic->samples);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [topic](std::size_t a, std::size_t b) {
    return topic->timestamps[a] < topic->timestamps[b];
  });
  ULogTopic& sorted = storage->emplace_back(*topic);
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted.timestamps[i] = topic->timestamps[order[i]];
    for (std::size_t f = 0; f < topic->values.size(); ++f) {
      sorted.values[f][i] = topic->values[f][order[i]];
    }
  }
  return &sorted;
}

[[noreturn]] void Missing(const std::string& source, const std::string& what) {
  throw LogFormatError(source, 0, 0, what);
}

const std::vector<double>& RequireField(const ULogTopic& topic, const std::string& field,
                                        const std::string& source) {
  if (!topic.HasField(field)) {
    Missing(source, "topic '" + topic.name + "' has no field '" + field + "'");
  }
  return topic.Field(field);
}

// Collective throttle: a topic, and the value of its sample i.
struct ThrottleSource {
  const ULogTopic* topic = nullptr;
  std::string description;
  std::vector<double> values;  // per sample
};

ThrottleSource FindThrottle(const ULogFile& ulog, const std::string& source,
                            std::deque<ULogTopic>* storage) {
  ThrottleSource s;
  if (const ULogTopic* t = UsableTopic(ulog, "vehicle_thrust_setpoint", storage);
      t && t->HasField("xyz[2]")) {
    s.topic = t;
    s.description = "vehicle_thrust_setpoint (-xyz[2])";
    for (double z : t->Field("xyz[2]")) s.values.push_back(-z);  // FRD: up is -z
    return s;
  }
  if (const ULogTopic* t = UsableTopic(ulog, "actuator_controls_0", storage);
      t && t->HasField("control[3]")) {
    s.topic = t;
    s.description = "actuator_controls_0 (control[3])";
    s.values = t->Field("control[3]");
    return s;
  }
  if (const ULogTopic* t = UsableTopic(ulog, "actuator_motors", storage)) {
    // Unused motors are NaN; the collective is the mean of the others.
    s.topic = t;
    s.description = "actuator_motors (mean of the motors in use)";
    s.values.assign(t->samples, 0.0);
    std::vector<int> used(t->samples, 0);
    for (int m = 0; t->HasField("control[" + std::to_string(m) + "]"); ++m) {
      const std::vector<double>& c = t->Field("control[" + std::to_string(m) + "]");
      for (std::size_t i = 0; i < c.size(); ++i) {
        if (std::isfinite(c[i])) {
          s.values[i] += c[i];
          ++used[i];
        }
      }
    }
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      s.values[i] = used[i] > 0 ? s.values[i] / used[i] : std::nan("");
    }
    return s;
  }
  Missing(source,
          "no collective thrust: the log has none of vehicle_thrust_setpoint, "
          "actuator_controls_0 or actuator_motors");
}

// The attitude quaternion (w, x, y, z; FRD body to NED) at time t, blended
// between the samples around it; false if held longer than max_hold.
bool AttitudeAt(const ULogTopic& topic, const std::vector<double>* const q[4], std::uint64_t t,
                double max_hold, double out[4]) {
  const long i = LatestAtOrBefore(topic.timestamps, t);
  if (i < 0) return false;
  const std::size_t a = static_cast<std::size_t>(i);
  const std::size_t b = std::min(a + 1, topic.samples - 1);
  const double ta = topic.timestamps[a] * kMicroseconds;
  const double tb = topic.timestamps[b] * kMicroseconds;
  const double now = t * kMicroseconds;
  if (b == a && now - ta > max_hold) return false;
  if (b != a && tb - ta > 2.0 * max_hold && now - ta > max_hold) return false;
  const double s = b != a && tb > ta ? std::clamp((now - ta) / (tb - ta), 0.0, 1.0) : 0.0;
  double dot = 0.0;
  for (int k = 0; k < 4; ++k) dot += (*q[k])[a] * (*q[k])[b];
  const double sign = dot < 0.0 ? -1.0 : 1.0;  // q and -q are the same rotation
  double norm = 0.0;
  for (int k = 0; k < 4; ++k) {
    out[k] = (1.0 - s) * (*q[k])[a] + s * sign * (*q[k])[b];
    norm += out[k] * out[k];
  }
  norm = std::sqrt(norm);
  if (!(norm > 0.0)) return false;
  for (int k = 0; k < 4; ++k) out[k] /= norm;
  return true;
}

// ZYX Euler angles of a quaternion (w, x, y, z).
void EulerZyx(const double q[4], double* roll, double* pitch, double* yaw) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  *roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  *pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  *yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", value);
  return text;
}

void CopyMetadata(const ULogFile& ulog, const std::string& source, const ThrottleSource& throttle,
                  FlightLog* log) {
  log->SetMetadata("source", source);
  log->SetMetadata("world_frame", "x north, y west, z up (PX4 NED turned about x)");
  log->SetMetadata("throttle_source", throttle.description);
  // PX4 logs what its controller commanded, not what the rotors gave.
  log->SetMetadata(kThrustSourceMetadataKey, "setpoint");
  for (const char* key : {"sys_name", "ver_hw", "ver_sw", "ver_sw_release"}) {
    const auto it = ulog.info.find(key);
    if (it == ulog.info.end()) continue;
    log->SetMetadata(std::string("px4_") + key,
                     it->second.is_number ? Number(it->second.number) : it->second.text);
  }
  for (const char* name : {"THR_MDL_FAC", "MPC_THR_HOVER", "MPC_THR_MIN", "MPC_THR_MAX",
                           "BAT_N_CELLS", "BAT_V_CHARGED", "MPC_USE_HTE"}) {
    if (const auto value = ulog.Parameter(name)) {
      log->SetMetadata(std::string("px4_") + name, Number(*value));
    }
  }
}

// Samples per second of a topic's time stamps (0 with fewer than two).
double TopicRate(const std::vector<std::uint64_t>& stamps) {
  if (stamps.size() < 2 || stamps.back() <= stamps.front()) return 0.0;
  return (stamps.size() - 1) / ((stamps.back() - stamps.front()) * kMicroseconds);
}

// Per row, the sample of `samples` nearest it in time (a later sample on
// the same row wins), or -1; samples more than a row spacing outside the
// rows' span are left out.
std::vector<long> NearestRowSamples(const std::vector<std::uint64_t>& rows,
                                    const std::vector<std::uint64_t>& samples) {
  std::vector<long> of(rows.size(), -1);
  if (rows.empty()) return of;
  const std::uint64_t spacing =
      rows.size() > 1 ? (rows.back() - rows.front()) / (rows.size() - 1) : 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::uint64_t ts = samples[i];
    if (ts + spacing < rows.front() || ts > rows.back() + spacing) continue;
    const auto it = std::lower_bound(rows.begin(), rows.end(), ts);
    std::size_t r = static_cast<std::size_t>(it - rows.begin());
    if (r == rows.size() || (r > 0 && ts - rows[r - 1] < rows[r] - ts)) --r;
    of[r] = static_cast<long>(i);
  }
  return of;
}

// The accelerometer: sample times and FRD specific force (and the gyro where
// the same topic has it).
struct ImuSource {
  const ULogTopic* topic = nullptr;
  std::string description;
  std::vector<std::uint64_t> stamps;  // of the accelerometer samples
  const std::vector<double>* acceleration[3] = {nullptr, nullptr, nullptr};
  const std::vector<double>* gyro[3] = {nullptr, nullptr, nullptr};
};

// vehicle_acceleration (PX4's bias-corrected, filtered specific force) or
// sensor_combined (the raw accelerometer), whichever is logged faster: the
// default profile writes the first at 20 Hz, the second at 200-250 Hz.
std::optional<ImuSource> FindImu(const ULogFile& ulog, std::deque<ULogTopic>* storage) {
  std::optional<ImuSource> best;
  auto consider = [&](const char* name, const char* field, const char* gyro, const char* relative) {
    const ULogTopic* t = UsableTopic(ulog, name, storage);
    if (!t || t->samples < 2) return;
    for (int i = 0; i < 3; ++i) {
      if (!t->HasField(std::string(field) + "[" + std::to_string(i) + "]")) return;
    }
    const double rate = TopicRate(t->timestamps);
    if (!(rate > 0.0) || (best && TopicRate(best->topic->timestamps) >= rate)) return;
    ImuSource imu;
    imu.topic = t;
    imu.description = std::string(name) + " (" + field + ", FRD turned to FLU)";
    for (int i = 0; i < 3; ++i) {
      imu.acceleration[i] = &t->Field(std::string(field) + "[" + std::to_string(i) + "]");
      const std::string g = gyro ? std::string(gyro) + "[" + std::to_string(i) + "]" : "";
      if (gyro && t->HasField(g)) imu.gyro[i] = &t->Field(g);
    }
    imu.stamps = t->timestamps;
    if (relative && t->HasField(relative)) {
      // The accelerometer's own time relative to the sample's (the gyro's).
      const std::vector<double>& offset = t->Field(relative);
      bool monotonic = true;
      for (std::size_t i = 0; i < imu.stamps.size(); ++i) {
        const double shifted = imu.stamps[i] + offset[i];
        if (std::isfinite(shifted) && shifted > 0.0 && std::abs(offset[i]) < 1e5) {
          imu.stamps[i] = static_cast<std::uint64_t>(shifted);
        }
        monotonic = monotonic && (i == 0 || imu.stamps[i] > imu.stamps[i - 1]);
      }
      if (!monotonic) imu.stamps = t->timestamps;
    }
    best = imu;
  };
  consider("vehicle_acceleration", "xyz", nullptr, nullptr);
  consider("sensor_combined", "accelerometer_m_s2", "gyro_rad", "accelerometer_timestamp_relative");
  return best;
}

// The hover throttle: PX4's online estimate if it ran, else the log's own
// flight, else the parameter (0.5 by default, often far from the truth).
void SetHoverThrottle(const ULogFile& ulog, std::deque<ULogTopic>* storage, FlightLog* log) {
  double hover = 0.0;
  int count = 0;
  if (const ULogTopic* t = UsableTopic(ulog, "hover_thrust_estimate", storage);
      t && t->HasField("hover_thrust")) {
    const std::vector<double>& h = t->Field("hover_thrust");
    const std::vector<double>* valid = t->HasField("valid") ? &t->Field("valid") : nullptr;
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (std::isfinite(h[i]) && h[i] > 0.0 && (!valid || (*valid)[i] != 0.0)) {
        hover += h[i];
        ++count;
      }
    }
  }
  if (count > 0) {
    log->SetMetadata(kHoverThrottleMetadataKey, Number(hover / count));
    log->SetMetadata("hover_throttle_source", "hover_thrust_estimate (mean of valid)");
  } else if (const auto flown = EstimateHoverThrottle(*log)) {
    log->SetMetadata(kHoverThrottleMetadataKey, Number(flown->throttle));
    const auto p = ulog.Parameter("MPC_THR_HOVER");
    log->SetMetadata("hover_throttle_source",
                     "estimated from " + Number(std::round(flown->airborne_time)) +
                         " s of flight (" +
                         (flown->from_specific_force ? "the accelerometer's specific force"
                                                     : "vertical momentum") +
                         "); no hover_thrust_estimate" +
                         (p ? ", MPC_THR_HOVER " + Number(*p) + " not used" : ""));
  } else if (const auto p = ulog.Parameter("MPC_THR_HOVER"); p && *p > 0.0) {
    log->SetMetadata(kHoverThrottleMetadataKey, Number(*p));
    log->SetMetadata("hover_throttle_source",
                     "MPC_THR_HOVER (too little flight in the log to estimate it)");
  }
}

}  // namespace

std::vector<std::string> ULogTopicsForFlightLog() {
  return {"vehicle_local_position", "vehicle_attitude", "vehicle_thrust_setpoint",
          "actuator_controls_0",    "actuator_motors",  "battery_status",
          "hover_thrust_estimate",  "sensor_combined",  "vehicle_acceleration",
          "vehicle_land_detected"};
}

FlightLog ULogToFlightLog(const ULogFile& ulog, const std::string& source,
                          const ULogConversionOptions& options,
                          ULogConversionSummary* summary_out) {
  std::deque<ULogTopic> sorted;  // time-ordered copies of unordered topics
  const ULogTopic* position = UsableTopic(ulog, "vehicle_local_position", &sorted);
  if (!position) Missing(source, "no vehicle_local_position data (or not decoded)");
  const ULogTopic* attitude = UsableTopic(ulog, "vehicle_attitude", &sorted);
  if (!attitude) Missing(source, "no vehicle_attitude data");
  const ThrottleSource throttle = FindThrottle(ulog, source, &sorted);
  const ULogTopic* battery = UsableTopic(ulog, "battery_status", &sorted);

  const char* kPositionFields[] = {"x", "y", "z", "vx", "vy", "vz"};
  std::vector<const std::vector<double>*> p;
  for (const char* f : kPositionFields) p.push_back(&RequireField(*position, f, source));
  const char* kValidity[] = {"xy_valid", "z_valid", "v_xy_valid", "v_z_valid"};
  std::vector<const std::vector<double>*> validity;
  for (const char* f : kValidity) {
    validity.push_back(position->HasField(f) ? &position->Field(f) : nullptr);
  }
  const std::vector<double>* q[4];
  for (int k = 0; k < 4; ++k) {
    q[k] = &RequireField(*attitude, "q[" + std::to_string(k) + "]", source);
  }
  const std::vector<double>* voltage = nullptr;
  const std::vector<double>* current = nullptr;
  ULogConversionSummary summary;
  summary.thrust_source = throttle.description;
  if (battery) {
    const std::string v = battery->HasField("voltage_v") ? "voltage_v" : "voltage_filtered_v";
    const std::string a = battery->HasField("current_a") ? "current_a" : "current_filtered_a";
    if (battery->HasField(v)) voltage = &battery->Field(v);
    if (battery->HasField(a)) current = &battery->Field(a);
    summary.battery_source = "battery_status (" + v + ", " + a + ")";
  }

  const std::optional<ImuSource> imu =
      options.accelerometer ? FindImu(ulog, &sorted) : std::nullopt;
  const ULogTopic* land = UsableTopic(ulog, "vehicle_land_detected", &sorted);
  const std::vector<double>* landed =
      land && land->HasField("landed") ? &land->Field("landed") : nullptr;

  FlightLog log;
  for (const char* name :
       {"t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "throttle"}) {
    log.AddColumn(name);
  }
  if (battery) {
    log.AddColumn("voltage");
    log.AddColumn("current");
  }
  for (const char* f : kValidity) log.AddColumn(f);
  if (imu) {
    for (const char* name : {"ax", "ay", "az"}) log.AddColumn(name);
    if (imu->gyro[0]) {
      for (const char* name : {"wx", "wy", "wz"}) log.AddColumn(name);
    }
    summary.accelerometer_source = imu->description;
  }
  if (landed) log.AddColumn("airborne");
  CopyMetadata(ulog, source, throttle, &log);
  if (imu) log.SetMetadata("accelerometer_source", imu->description);

  // Rows: one per sample of the faster of the accelerometer and the
  // position, within the position's span; each sample of the other on the
  // row nearest it. Without an accelerometer, one per position sample.
  std::vector<std::uint64_t> stamps;
  std::vector<long> position_of, imu_of;  // per row: the sample, or -1
  const bool rows_at_imu = imu && TopicRate(imu->stamps) >= TopicRate(position->timestamps);
  if (rows_at_imu) {
    const std::uint64_t first = position->timestamps.front(), last = position->timestamps.back();
    for (std::size_t i = 0; i < imu->stamps.size(); ++i) {
      if (imu->stamps[i] < first || imu->stamps[i] > last) continue;
      stamps.push_back(imu->stamps[i]);
      imu_of.push_back(static_cast<long>(i));
    }
    position_of = NearestRowSamples(stamps, position->timestamps);
  } else {
    stamps = position->timestamps;
    for (std::size_t i = 0; i < stamps.size(); ++i) position_of.push_back(static_cast<long>(i));
    if (imu) imu_of = NearestRowSamples(stamps, imu->stamps);
  }

  double last_t = -1.0;
  std::vector<double> row;
  for (std::size_t r = 0; r < stamps.size(); ++r) {
    const std::uint64_t stamp = stamps[r];
    const double t = stamp * kMicroseconds;
    if (!(t > last_t)) {
      ++summary.dropped_time;
      continue;
    }
    double qt[4];
    const long k = LatestAtOrBefore(throttle.topic->timestamps, stamp);
    if (!AttitudeAt(*attitude, q, stamp, options.max_hold, qt) || k < 0 ||
        t - throttle.topic->timestamps[static_cast<std::size_t>(k)] * kMicroseconds >
            options.max_hold ||
        !std::isfinite(throttle.values[static_cast<std::size_t>(k)])) {
      ++summary.dropped_stale;
      continue;
    }
    // The position sample of this row, moved to the row's time by its velocity.
    const long i = position_of[r];
    bool has_position = i >= 0;
    for (const auto* column : p) {
      has_position = has_position && std::isfinite((*column)[static_cast<std::size_t>(i)]);
    }
    if (i >= 0 && !has_position) ++summary.dropped_non_finite;
    if (!imu && !has_position) continue;
    const double nan = std::nan("");
    double pv[6] = {nan, nan, nan, nan, nan, nan};
    if (has_position) {
      const std::size_t j = static_cast<std::size_t>(i);
      const double shift = t - position->timestamps[j] * kMicroseconds;
      for (int a = 0; a < 3; ++a) {
        const double sign = a == 0 ? 1.0 : -1.0;  // NED -> x north, y west, z up
        pv[a] = sign * ((*p[a])[j] + (*p[3 + a])[j] * shift);
        pv[3 + a] = sign * (*p[3 + a])[j];
      }
      ++summary.position_rows;
    }
    double roll, pitch, yaw;
    EulerZyx(qt, &roll, &pitch, &yaw);
    row = {t,
           pv[0],
           pv[1],
           pv[2],
           pv[3],
           pv[4],
           pv[5],
           roll,
           -pitch,
           -yaw,
           throttle.values[static_cast<std::size_t>(k)]};
    if (battery) {
      const long b = LatestAtOrBefore(battery->timestamps, stamp);
      const bool fresh =
          b >= 0 && t - battery->timestamps[static_cast<std::size_t>(b)] * kMicroseconds <=
                        10.0 * options.max_hold;
      // PX4 writes -1 for an unknown current and 0 for an unknown voltage.
      const double v = fresh && voltage ? (*voltage)[static_cast<std::size_t>(b)] : 0.0;
      const double a = fresh && current ? (*current)[static_cast<std::size_t>(b)] : -1.0;
      row.push_back(v > 0.0 ? v : std::nan(""));
      row.push_back(a >= 0.0 ? a : std::nan(""));
    }
    bool valid = true;
    for (const auto* flag : validity) {
      const double value = !has_position ? nan : flag ? (*flag)[static_cast<std::size_t>(i)] : 1.0;
      valid = valid && value != 0.0;
      row.push_back(value);
    }
    if (has_position && !valid) ++summary.rows_position_invalid;
    if (imu) {
      const long j = imu_of[r];
      const std::size_t sample = j < 0 ? 0 : static_cast<std::size_t>(j);
      bool finite = j >= 0;
      for (int a = 0; a < 3; ++a) {
        finite = finite && std::isfinite((*imu->acceleration[a])[sample]);
      }
      for (int a = 0; a < 3; ++a) {
        const double sign = a == 0 ? 1.0 : -1.0;  // FRD -> forward-left-up
        row.push_back(finite ? sign * (*imu->acceleration[a])[sample] : nan);
      }
      summary.accelerometer_rows += finite;
      if (imu->gyro[0]) {
        for (int a = 0; a < 3; ++a) {
          const double sign = a == 0 ? 1.0 : -1.0;
          row.push_back(j < 0 ? nan : sign * (*imu->gyro[a])[sample]);
        }
      }
    }
    if (landed) {
      const long l = LatestAtOrBefore(land->timestamps, stamp);
      row.push_back(l < 0 ? nan : (*landed)[static_cast<std::size_t>(l)] == 0.0 ? 1.0 : 0.0);
    }
    log.AppendRow(row);
    last_t = t;
  }
  summary.rows = log.num_rows();
  if (landed) {
    log.SetMetadata("airborne_source", "vehicle_land_detected (landed, held)");
  } else {
    // Without a throttle above idle the vehicle never left the ground.
    const std::optional<double> threshold = AirborneThrottle(log.Column("throttle"));
    std::vector<double> airborne;
    for (double u : log.Column("throttle")) {
      airborne.push_back(threshold && u > *threshold ? 1.0 : 0.0);
    }
    log.SetColumn("airborne", std::move(airborne));
    log.SetMetadata("airborne_source",
                    threshold
                        ? "throttle above " + Number(*threshold) + " (no vehicle_land_detected)"
                        : "never: the throttle stays at idle (no vehicle_land_detected)");
  }
  SetHoverThrottle(ulog, &sorted, &log);
  if (summary.rows == 0 || summary.position_rows == 0) {
    Missing(source,
            "no usable rows: every vehicle_local_position sample lacks a fresh "
            "attitude or throttle (within " +
                Number(options.max_hold) + " s)");
  }
  if (summary_out) *summary_out = summary;
  return log;
}

FlightLog ReadULogFlightLog(const std::string& path, const ULogConversionOptions& options,
                            ULogConversionSummary* summary) {
  ULogReadOptions read;
  read.decode_topics = ULogTopicsForFlightLog();
  return ULogToFlightLog(ReadULog(path, read), path, options, summary);
}

}  // namespace proxima
