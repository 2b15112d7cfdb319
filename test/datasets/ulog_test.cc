// The ULog reader: synthetic files with known content, PX4's real sample
// files (checked against what pyulog reports for them), truncation and
// corruption, and the mapping to the v1 schema.
#include "proxima/datasets/ulog.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/ulog_flight_log.h"
#include "ulog_builder.h"

namespace proxima {
namespace {

using testing::Bytes;
using testing::ULogBuilder;

std::string DataPath(const std::string& name) {
  return std::string(PROXIMA_TEST_DATA_DIR) + "/px4_ulog/" + name;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A topic with a nested type, an array, inner and trailing padding.
ULogBuilder NestedFile() {
  ULogBuilder b;
  b.FlagBits();
  b.Info("char[9] sys_name", "PX4_TEST\0");
  b.Info("uint32_t ver_sw_release", Bytes<std::uint32_t>(0x010E00FF));
  b.MultiInfo(false, "char[5] perf", "part1");
  b.MultiInfo(true, "char[5] perf", "part2");
  b.Parameter("MPC_THR_HOVER", 0.42f);
  b.DefaultParameter(3, "SYS_AUTOSTART", 4001);
  b.Format("esc:uint16_t rpm;int8_t temperature;uint8_t[1] _padding0;");
  b.Format(
      "motors:uint64_t timestamp;float[2] control;uint8_t armed;uint8_t[3] _padding0;"
      "esc[2] esc;bool ok;uint8_t[7] _padding1;");
  b.Subscribe(0, 7, "motors");
  b.Subscribe(1, 8, "motors");
  return b;
}

std::string MotorsSample(std::uint64_t t, float c0, float c1, std::uint16_t rpm1, bool trailing) {
  std::string s = Bytes(t) + Bytes(c0) + Bytes(c1) + Bytes<std::uint8_t>(1) + std::string(3, '\0');
  s += Bytes<std::uint16_t>(100) + Bytes<std::int8_t>(-5) + std::string(1, '\0');
  s += Bytes(rpm1) + Bytes<std::int8_t>(7) + std::string(1, '\0');
  s += Bytes<std::uint8_t>(1);
  if (trailing) s += std::string(7, '\0');  // PX4 may omit trailing padding
  return s;
}

TEST(ULogReader, DecodesNestedArraysPaddingAndInstances) {
  ULogBuilder b = NestedFile();
  b.Data(7, MotorsSample(2000, 0.25f, -0.5f, 1234, true));
  b.Data(8, MotorsSample(2500, 1.0f, 2.0f, 99, false));
  b.Logged('6', 2600, "takeoff");
  b.Tagged('4', 3, 2700, "tagged warning");
  b.Parameter("MPC_THR_HOVER", 0.5f);  // a change in flight
  b.Dropout(40);
  b.Sync();
  b.Data(7, MotorsSample(3000, 0.75f, 0.0f, 4321, false));
  const ULogFile f = ParseULog(b.bytes(), "nested.ulg");
  EXPECT_TRUE(f.problems.empty()) << f.problems.front().what;
  EXPECT_EQ(f.version, 1);
  EXPECT_EQ(f.start_timestamp, 1000u);
  ASSERT_EQ(f.topics.size(), 2u);
  const ULogTopic* m0 = f.FindTopic("motors", 0);
  ASSERT_NE(m0, nullptr);
  EXPECT_EQ(m0->fields, (std::vector<std::string>{"timestamp", "control[0]", "control[1]", "armed",
                                                  "esc[0].rpm", "esc[0].temperature", "esc[1].rpm",
                                                  "esc[1].temperature", "ok"}));
  ASSERT_EQ(m0->samples, 2u);
  EXPECT_EQ(m0->timestamps, (std::vector<std::uint64_t>{2000, 3000}));
  EXPECT_EQ(m0->Field("control[1]"), (std::vector<double>{-0.5, 0.0}));
  EXPECT_EQ(m0->Field("esc[0].temperature")[0], -5.0);
  EXPECT_EQ(m0->Field("esc[1].rpm"), (std::vector<double>{1234, 4321}));
  EXPECT_EQ(m0->Field("ok")[1], 1.0);
  EXPECT_NEAR(m0->Rate(), 1000.0, 1e-9);
  EXPECT_EQ(f.FindTopic("motors", 1)->Field("control[0]")[0], 1.0);
  EXPECT_THROW(m0->Field("esc[2].rpm"), std::out_of_range);

  EXPECT_EQ(f.info.at("sys_name").text, "PX4_TEST");
  EXPECT_EQ(f.info.at("ver_sw_release").number, double(0x010E00FF));
  ASSERT_EQ(f.multi_info.at("perf").size(), 1u);
  EXPECT_EQ(f.multi_info.at("perf")[0].text, "part1part2");
  EXPECT_FLOAT_EQ(*f.Parameter("MPC_THR_HOVER"), 0.42f);
  EXPECT_FLOAT_EQ(*f.Parameter("MPC_THR_HOVER", 2500), 0.5f);
  EXPECT_EQ(f.system_defaults.at("SYS_AUTOSTART"), 4001);
  EXPECT_EQ(f.airframe_defaults.at("SYS_AUTOSTART"), 4001);
  ASSERT_EQ(f.logged_strings.size(), 2u);
  EXPECT_EQ(f.logged_strings[0].level, 6);
  EXPECT_EQ(f.logged_strings[0].text, "takeoff");
  EXPECT_EQ(f.logged_strings[1].tag, 3);
  ASSERT_EQ(f.dropouts.size(), 1u);
  EXPECT_EQ(f.dropouts[0].duration_ms, 40);
  EXPECT_EQ(f.dropouts[0].timestamp, 2500u);
  EXPECT_EQ(f.sync_messages, 1);
  EXPECT_NEAR(f.Duration(), 0.002, 1e-12);
}

TEST(ULogReader, DecodesOnlyTheTopicsAskedFor) {
  ULogBuilder b = NestedFile();
  b.Data(7, MotorsSample(2000, 0.25f, -0.5f, 1234, true));
  ULogReadOptions options;
  options.decode_topics = std::vector<std::string>{};
  const ULogFile f = ParseULog(b.bytes(), "nested.ulg", options);
  EXPECT_EQ(f.FindTopic("motors")->samples, 1u);
  EXPECT_FALSE(f.FindTopic("motors")->decoded());
  EXPECT_THROW(f.FindTopic("motors")->Field("armed"), std::out_of_range);
}

TEST(ULogReader, AppendedDataResumesAtItsOffset) {
  // After a crash the logger appends data at an offset recorded in the flag
  // bits; what lies between the regular data and the offset is garbage.
  ULogBuilder b;
  const std::size_t flag_bits_at = b.size();
  b.FlagBits(1, 0);
  b.Format("t:uint64_t timestamp;float v;");
  b.Subscribe(0, 1, "t");
  b.Data(1, Bytes<std::uint64_t>(10) + Bytes(1.0f));
  b.Raw(std::string("\x30\x00", 2));  // the start of a message cut by the crash
  const std::uint64_t appended = b.size();
  b.Data(1, Bytes<std::uint64_t>(20) + Bytes(2.0f));
  std::string bytes = b.bytes();
  std::memcpy(bytes.data() + flag_bits_at + 3 + 16, &appended, sizeof(appended));
  const ULogFile f = ParseULog(bytes, "appended.ulg");
  EXPECT_TRUE(f.problems.empty()) << f.problems.front().what;
  EXPECT_EQ(f.appended_offsets, (std::vector<std::uint64_t>{appended}));
  EXPECT_EQ(f.FindTopic("t")->Field("v"), (std::vector<double>{1.0, 2.0}));
}

TEST(ULogReader, UnreadableFilesNameTheByteOffset) {
  try {
    ParseULog("ULog\x01\x12\x36\x01xxxxxxxx", "bad.ulg");
    FAIL();
  } catch (const ULogFormatError& e) {
    EXPECT_EQ(e.offset(), 0u);
    EXPECT_NE(std::string(e.what()).find("bad.ulg: byte 0: not a ULog file"), std::string::npos);
  }
  EXPECT_THROW(ParseULog("ULog", "short.ulg"), ULogFormatError);
  ULogBuilder b;
  b.FlagBits(0, 0, /*incompat1=*/4);
  try {
    ParseULog(b.bytes(), "future.ulg");
    FAIL();
  } catch (const ULogFormatError& e) {
    EXPECT_EQ(e.offset(), 16u);
    EXPECT_NE(std::string(e.what()).find("unknown incompatible flag"), std::string::npos);
  }
  EXPECT_THROW(ReadULog("/nonexistent.ulg"), ULogFormatError);
}

TEST(ULogReader, CorruptionResumesAtTheNextSyncMarker) {
  ULogBuilder b = NestedFile();
  b.Data(7, MotorsSample(2000, 0.25f, -0.5f, 1, true));
  const std::size_t corrupt_at = b.size();
  b.Raw(std::string("\x05\x00\x00garbage-bytes", 16));  // a type-0 message
  b.Sync();
  b.Data(7, MotorsSample(3000, 0.75f, 0.0f, 2, true));
  b.Data(7, std::string(10, '\0'));                     // too short for the topic
  b.Data(7, MotorsSample(4000, 0.75f, 0.0f, 3, true));  // no sync after: lost
  const ULogFile f = ParseULog(b.bytes(), "corrupt.ulg");
  ASSERT_EQ(f.problems.size(), 2u);
  EXPECT_EQ(f.problems[0].offset, corrupt_at);
  EXPECT_NE(f.problems[0].what.find("resumed after the sync marker"), std::string::npos)
      << f.problems[0].what;
  EXPECT_NE(f.problems[1].what.find("no sync marker follows"), std::string::npos)
      << f.problems[1].what;
  EXPECT_EQ(f.FindTopic("motors")->Field("esc[1].rpm"), (std::vector<double>{1, 2}));
}

TEST(ULogReader, UnknownMessageTypesAreSkipped) {
  ULogBuilder b = NestedFile();
  b.Message('Z', "a message type from the future");
  b.Data(7, MotorsSample(2000, 0.25f, -0.5f, 1, true));
  const ULogFile f = ParseULog(b.bytes(), "future.ulg");
  EXPECT_EQ(f.FindTopic("motors")->samples, 1u);
  ASSERT_EQ(f.problems.size(), 1u);
  EXPECT_NE(f.problems[0].what.find("unknown types skipped"), std::string::npos);
}

TEST(ULogReader, EveryTruncationIsReportedAndKeepsWhatCameBefore) {
  ULogBuilder b = NestedFile();
  for (int i = 0; i < 5; ++i) b.Data(7, MotorsSample(2000 + i, 0.25f, -0.5f, 1, true));
  const std::string& bytes = b.bytes();
  std::size_t previous = 0;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      const ULogFile f = ParseULog(bytes.substr(0, n), "cut.ulg");
      const ULogTopic* t = f.FindTopic("motors");
      const std::size_t samples = t ? t->samples : 0;
      EXPECT_GE(samples, previous) << n;
      previous = samples;
      if (n > 16) {
        EXPECT_TRUE(f.truncated || f.problems.empty()) << n;
      }
    } catch (const ULogFormatError& e) {
      EXPECT_LT(n, 16u) << e.what();
    }
  }
  EXPECT_EQ(previous, 4u);  // the fifth sample is the one cut
}

// What pyulog reports for PX4's sample.ulg (its test/sample_info.txt).
TEST(ULogRealFiles, SampleMatchesPyulog) {
  const ULogFile f = ReadULog(DataPath("sample.ulg"));
  EXPECT_TRUE(f.problems.empty());
  EXPECT_EQ(f.info.at("ver_hw").text, "AUAV_X21");
  EXPECT_EQ(f.info.at("ver_sw").text, "fd483321a5cf50ead91164356d15aa474643aa73");
  EXPECT_NEAR(1e-6 * f.start_timestamp, 112.5, 0.1);  // "0:01:52"
  EXPECT_NEAR(f.Duration(), 68.5, 0.5);               // "0:01:08"
  EXPECT_EQ(f.dropouts.size(), 4u);
  const std::pair<const char*, std::size_t> counts[] = {{"actuator_controls_0", 3269},
                                                        {"actuator_outputs", 1311},
                                                        {"commander_state", 678},
                                                        {"control_state", 3268},
                                                        {"cpuload", 69},
                                                        {"ekf2_innovations", 3271},
                                                        {"estimator_status", 1311},
                                                        {"sensor_combined", 17070},
                                                        {"sensor_preflight", 17072},
                                                        {"telemetry_status", 70},
                                                        {"vehicle_attitude", 6461},
                                                        {"vehicle_attitude_setpoint", 3272},
                                                        {"vehicle_local_position", 678},
                                                        {"vehicle_rates_setpoint", 6448},
                                                        {"vehicle_status", 294}};
  for (const auto& [name, samples] : counts) {
    ASSERT_NE(f.FindTopic(name), nullptr) << name;
    EXPECT_EQ(f.FindTopic(name)->samples, samples) << name;
  }
  // Attitude quaternions are unit; sensor_combined runs near 250 Hz.
  const ULogTopic& q = *f.FindTopic("vehicle_attitude");
  for (std::size_t i = 0; i < q.samples; i += 500) {
    double norm = 0.0;
    for (int k = 0; k < 4; ++k) norm += std::pow(q.Field("q[" + std::to_string(k) + "]")[i], 2);
    EXPECT_NEAR(norm, 1.0, 1e-5);
  }
  EXPECT_NEAR(f.FindTopic("sensor_combined")->Rate(), 248.0, 5.0);
}

TEST(ULogRealFiles, EveryFileParsesCompletelyAndConverts) {
  struct Expected {
    const char* file;
    const char* topic;
    int instances;
    bool appended;
    int sync;
  };
  const Expected files[] = {
      {"sample.ulg", "vehicle_local_position", 1, false, 0},
      {"sample_appended_multiple.ulg", "actuator_outputs", 2, true, 0},
      {"sample_log_small.ulg", "battery_status", 2, false, 12},
      {"sample_logging_tagged_and_default_params.ulg", "sensor_gyro", 1, false, 21},
      {"sample_px4_events.ulg", "vehicle_thrust_setpoint", 1, false, 62}};
  for (const Expected& e : files) {
    SCOPED_TRACE(e.file);
    const ULogFile f = ReadULog(DataPath(e.file));
    EXPECT_TRUE(f.problems.empty()) << f.problems.front().what;
    EXPECT_FALSE(f.truncated);
    EXPECT_EQ(!f.appended_offsets.empty(), e.appended);
    EXPECT_EQ(f.sync_messages, e.sync);
    for (int i = 0; i < e.instances; ++i) {
      ASSERT_NE(f.FindTopic(e.topic, i), nullptr) << i;
      EXPECT_GT(f.FindTopic(e.topic, i)->samples, 0u) << i;
    }
    EXPECT_GT(f.parameters.size(), 400u);

    ULogConversionSummary summary;
    const FlightLog log = ULogToFlightLog(f, e.file, {}, &summary);
    std::stringstream csv;
    WriteCsvLog(log, csv);
    CsvReadOptions relaxed;
    relaxed.throttle_may_replace_thrust = true;
    const FlightLog back = ParseCsvLog(csv, e.file, relaxed);
    EXPECT_EQ(back.num_rows(), summary.rows);
    EXPECT_GT(summary.position_rows, 0.9 * f.FindTopic("vehicle_local_position")->samples);
    // Every file has sensor_combined: rows at the accelerometer.
    EXPECT_TRUE(back.HasColumn("az"));
    EXPECT_GT(summary.accelerometer_rows, 0.9 * summary.rows);
    EXPECT_GE(summary.rows, summary.position_rows);
    EXPECT_TRUE(back.Metadata("px4_MPC_THR_HOVER").has_value());
  }
}

TEST(ULogRealFiles, TruncationAnywhereNeverCrashes) {
  const std::string bytes = ReadBytes(DataPath("sample_log_small.ulg"));
  const std::size_t full =
      ReadULog(DataPath("sample_log_small.ulg")).FindTopic("vehicle_attitude")->samples;
  std::size_t previous = 0;
  for (std::size_t n = 0; n <= bytes.size(); n += 7919) {
    try {
      const ULogFile f = ParseULog(std::string_view(bytes).substr(0, n), "cut.ulg");
      const ULogTopic* t = f.FindTopic("vehicle_attitude");
      const std::size_t samples = t ? t->samples : 0;
      EXPECT_GE(samples, previous) << n;
      previous = samples;
    } catch (const ULogFormatError& e) {
      EXPECT_LT(n, 16u) << e.what();
    }
  }
  EXPECT_LE(previous, full);
}

TEST(ULogRealFiles, RandomCorruptionIsRecoveredAtSyncMarkers) {
  const std::string clean = ReadBytes(DataPath("sample_px4_events.ulg"));
  const std::size_t full =
      ReadULog(DataPath("sample_px4_events.ulg")).FindTopic("sensor_combined")->samples;
  std::mt19937 random(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::string bytes = clean;
    // Corrupt 20 bytes in the data section (after the first 100 kB of definitions).
    std::uniform_int_distribution<std::size_t> where(100000, bytes.size() - 1);
    for (int k = 0; k < 20; ++k) bytes[where(random)] ^= static_cast<char>(1 + random() % 255);
    const ULogFile f = ParseULog(bytes, "corrupt.ulg");
    const ULogTopic* t = f.FindTopic("sensor_combined");
    ASSERT_NE(t, nullptr);
    EXPECT_LE(t->samples, full + 20);
    EXPECT_GT(t->samples, full / 2) << "trial " << trial;
  }
}

// The frames: NED position (1, 2, -3) is 3 m up; an FRD body yawed 30 deg
// clockwise seen from above (NED yaw +30 deg) is yaw -30 deg here.
TEST(ULogFlightLog, ConvertsNedFrdToZUpForwardLeftUp) {
  ULogBuilder b;
  b.FlagBits();
  b.Parameter("MPC_THR_HOVER", 0.4f);
  b.Format(
      "vehicle_local_position:uint64_t timestamp;float x;float y;float z;float vx;"
      "float vy;float vz;bool xy_valid;bool z_valid;bool v_xy_valid;bool v_z_valid;");
  b.Format("vehicle_attitude:uint64_t timestamp;float[4] q;");
  b.Format("vehicle_thrust_setpoint:uint64_t timestamp;float[3] xyz;");
  b.Subscribe(0, 1, "vehicle_local_position");
  b.Subscribe(0, 2, "vehicle_attitude");
  b.Subscribe(0, 3, "vehicle_thrust_setpoint");
  const double roll = 0.1, pitch = 0.2, yaw = 0.5236;
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2), cp = std::cos(pitch / 2),
               sp = std::sin(pitch / 2), cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  const float q[4] = {float(cr * cp * cy + sr * sp * sy), float(sr * cp * cy - cr * sp * sy),
                      float(cr * sp * cy + sr * cp * sy), float(cr * cp * sy - sr * sp * cy)};
  // The attitude of the first row is logged after the second's (out of order).
  const std::uint64_t late = 1000000 - 1000;
  for (int i = 0; i < 3; ++i) {
    const std::uint64_t t = 1000000 + 10000 * i;
    if (i != 0) b.Data(2, Bytes(t - 1000) + Bytes(q[0]) + Bytes(q[1]) + Bytes(q[2]) + Bytes(q[3]));
    if (i == 1) b.Data(2, Bytes(late) + Bytes(q[0]) + Bytes(q[1]) + Bytes(q[2]) + Bytes(q[3]));
    b.Data(3, Bytes(t - 2000) + Bytes(0.0f) + Bytes(0.0f) + Bytes(-0.45f));
    b.Data(1, Bytes(t) + Bytes(1.0f) + Bytes(2.0f) + Bytes(-3.0f) + Bytes(0.5f) + Bytes(-0.25f) +
                  Bytes(0.125f) + std::string("\1\1\1\1", 4));
  }
  ULogConversionSummary summary;
  const FlightLog log = ULogToFlightLog(ParseULog(b.bytes(), "f.ulg"), "f.ulg", {}, &summary);
  ASSERT_EQ(log.num_rows(), 3u);
  EXPECT_EQ(summary.thrust_source, "vehicle_thrust_setpoint (-xyz[2])");
  EXPECT_DOUBLE_EQ(log.Column("t")[1], 1.01);
  EXPECT_DOUBLE_EQ(log.Column("x")[0], 1.0);
  EXPECT_DOUBLE_EQ(log.Column("y")[0], -2.0);
  EXPECT_DOUBLE_EQ(log.Column("z")[0], 3.0);
  EXPECT_DOUBLE_EQ(log.Column("vy")[0], 0.25);
  EXPECT_DOUBLE_EQ(log.Column("vz")[0], -0.125);
  EXPECT_NEAR(log.Column("roll")[0], roll, 1e-6);
  EXPECT_NEAR(log.Column("pitch")[0], -pitch, 1e-6);
  EXPECT_NEAR(log.Column("yaw")[0], -yaw, 1e-6);
  EXPECT_FLOAT_EQ(log.Column("throttle")[2], 0.45f);
  EXPECT_EQ(log.Metadata(kHoverThrottleMetadataKey), "0.400000006");
  EXPECT_EQ(summary.rows_position_invalid, 0u);
}

// A 10 Hz position and a 250 Hz accelerometer: rows at the accelerometer,
// FRD turned to forward-left-up, each position on its nearest row moved by
// its velocity, the other rows without position; an accelerometer topic
// without the fields falls back to rows at the position.
// With `slow_imu` the rates swap: the position at 250 Hz, the accelerometer
// at 10 Hz.
std::string ImuLog(bool with_accelerometer_fields, bool slow_imu = false) {
  ULogBuilder b;
  b.FlagBits();
  b.Format(
      "vehicle_local_position:uint64_t timestamp;float x;float y;float z;float vx;"
      "float vy;float vz;");
  b.Format("vehicle_attitude:uint64_t timestamp;float[4] q;");
  b.Format("vehicle_thrust_setpoint:uint64_t timestamp;float[3] xyz;");
  b.Format(with_accelerometer_fields
               ? "sensor_combined:uint64_t timestamp;float[3] gyro_rad;float[3] accelerometer_m_s2;"
               : "sensor_combined:uint64_t timestamp;float[3] gyro_rad;");
  b.Subscribe(0, 1, "vehicle_local_position");
  b.Subscribe(0, 2, "vehicle_attitude");
  b.Subscribe(0, 3, "vehicle_thrust_setpoint");
  b.Subscribe(0, 4, "sensor_combined");
  for (int k = 0; k <= 50; ++k) {  // 0.2 s at 250 Hz from t = 1 s
    const std::uint64_t t = 1000000 + 4000 * k;
    if (k % 5 == 0) {
      b.Data(2, Bytes(t) + Bytes(1.0f) + Bytes(0.0f) + Bytes(0.0f) + Bytes(0.0f));
      b.Data(3, Bytes(t) + Bytes(0.0f) + Bytes(0.0f) + Bytes(-0.5f));
    }
    std::string imu = Bytes(t) + Bytes(0.01f) + Bytes(0.02f) + Bytes(0.03f);
    if (with_accelerometer_fields) imu += Bytes(1.0f) + Bytes(2.0f) + Bytes(-9.8f);
    if (!slow_imu || k % 25 == 0) b.Data(4, imu);
    if (slow_imu || k % 25 == 0) {  // 10 Hz, 1 ms after the accelerometer's sample
      b.Data(1, Bytes(t + 1000) + Bytes(1.0f) + Bytes(2.0f) + Bytes(-3.0f) + Bytes(0.5f) +
                    Bytes(0.0f) + Bytes(0.0f));
    }
  }
  return b.bytes();
}

TEST(ULogFlightLog, RowsFollowTheAccelerometerWithThePositionWhereFresh) {
  ULogConversionSummary summary;
  const FlightLog log =
      ULogToFlightLog(ParseULog(ImuLog(true), "imu.ulg"), "imu.ulg", {}, &summary);
  EXPECT_EQ(summary.position_rows, 3u);
  EXPECT_EQ(log.num_rows(), 50u);  // 1.004 .. 1.2: the position's span (from 1.001)
  EXPECT_EQ(summary.accelerometer_rows, log.num_rows());
  EXPECT_EQ(log.Column("ax")[3], 1.0);
  EXPECT_EQ(log.Column("ay")[3], -2.0);
  EXPECT_FLOAT_EQ(log.Column("az")[3], 9.8f);
  EXPECT_FLOAT_EQ(log.Column("wy")[3], -0.02f);
  int with_position = 0;
  for (std::size_t r = 0; r < log.num_rows(); ++r) {
    if (std::isnan(log.Column("x")[r])) continue;
    ++with_position;
    // The sample 1 ms before or 3 ms after its row, moved by vx = 0.5 m/s.
    const double shift = log.Column("t")[r] - std::round(log.Column("t")[r] * 10.0) / 10.0 - 0.001;
    EXPECT_NEAR(log.Column("x")[r], 1.0 + 0.5 * shift, 1e-6) << r;
    EXPECT_FALSE(std::isnan(log.Column("vz")[r]));
  }
  EXPECT_EQ(with_position, 3);
  EXPECT_EQ(log.Metadata("accelerometer_source"),
            "sensor_combined (accelerometer_m_s2, FRD turned to FLU)");

  const FlightLog fallback = ULogToFlightLog(ParseULog(ImuLog(false), "imu.ulg"), "imu.ulg");
  EXPECT_EQ(fallback.num_rows(), 3u);
  EXPECT_FALSE(fallback.HasColumn("ax"));

  // A slower accelerometer: rows at the position (1.001 to 1.201 s), the
  // accelerometer on the rows nearest its samples (1.0, 1.1 and 1.2 s).
  ULogConversionSummary slow;
  const FlightLog at_position =
      ULogToFlightLog(ParseULog(ImuLog(true, true), "imu.ulg"), "imu.ulg", {}, &slow);
  EXPECT_EQ(at_position.num_rows(), 51u);
  EXPECT_EQ(slow.position_rows, 51u);
  EXPECT_EQ(slow.accelerometer_rows, 3u);
  EXPECT_FLOAT_EQ(at_position.Column("az")[25], 9.8f);  // t = 1.101
  EXPECT_FLOAT_EQ(at_position.Column("ax")[50], 1.0f);
  EXPECT_FLOAT_EQ(at_position.Column("az")[0], 9.8f);
  EXPECT_TRUE(std::isnan(at_position.Column("az")[1]));
  EXPECT_FALSE(std::isnan(at_position.Column("x")[1]));
}

TEST(ULogFlightLog, MissingTopicsAreNamed) {
  ULogBuilder b;
  b.FlagBits();
  b.Format("vehicle_attitude:uint64_t timestamp;float[4] q;");
  b.Subscribe(0, 2, "vehicle_attitude");
  b.Data(2, Bytes<std::uint64_t>(5) + Bytes(1.0f) + std::string(12, '\0'));
  try {
    ULogToFlightLog(ParseULog(b.bytes(), "f.ulg"), "f.ulg");
    FAIL();
  } catch (const LogFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("no vehicle_local_position"), std::string::npos);
  }
}

}  // namespace
}  // namespace proxima
