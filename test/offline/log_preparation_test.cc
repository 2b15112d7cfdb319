// Reading a log of either format through one entry, one error type for
// every bad input, and the mass and thrust resolution of the offline
// library.
#include "proxima/offline/log_preparation.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "proxima/datasets/read_flight_log.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string RealULog(const std::string& name) {
  return std::string(PROXIMA_TEST_DATA_DIR) + "/px4_ulog/" + name;
}

const char kThrottleLog[] =
    "# mass_kg: 1.2\n"
    "t,x,y,z,vx,vy,vz,roll,pitch,yaw,throttle,voltage\n"
    "0,0,0,1,0,0,0,0,0,0,0.5,16.0\n"
    "0.01,0,0,1,0,0,0,0,0,0,0.6,15.5\n";

TEST(ReadFlightLog, BothFormatsThroughOneEntry) {
  const FlightLogRead csv = ReadFlightLog(WriteFile("log.csv", kThrottleLog));
  EXPECT_FALSE(csv.from_ulog);
  EXPECT_EQ(csv.log.num_rows(), 2u);
  EXPECT_TRUE(csv.notes.empty());
  const FlightLogRead ulog = ReadFlightLog(RealULog("sample_px4_events.ulg"));
  EXPECT_TRUE(ulog.from_ulog);
  EXPECT_GT(ulog.log.num_rows(), 300u);
  bool conversion_noted = false;
  for (const std::string& note : ulog.notes) conversion_noted |= note.rfind("ULog: ", 0) == 0;
  EXPECT_TRUE(conversion_noted);
}

TEST(ReadFlightLog, EveryBadInputIsAnInputErrorThatSaysWhere) {
  // A text log: line and column.
  try {
    ReadFlightLog(WriteFile("bad.csv",
                            "t,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust\n0,0,0,1,0,0,0,0,"
                            "0,0,abc\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 11);
    EXPECT_EQ(e.byte_offset(), 0u);
  }
  // A binary log: the byte. A ULog header, then flag bits (40 bytes, type
  // 'B') with an incompatible flag this reader does not know.
  std::string bytes("ULog\x01\x12\x35\x01", 8);
  bytes += std::string(8, '\0');  // timestamp
  bytes += std::string(
      "\x28\x00"
      "B",
      3);
  std::string flags(40, '\0');
  flags[8] = 4;
  bytes += flags;
  try {
    ReadFlightLog(WriteFile("bad.ulg", bytes));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.byte_offset(), 16u) << e.what();
    EXPECT_NE(std::string(e.what()).find(": byte 16: "), std::string::npos) << e.what();
  }
}

TEST(PrepareFlightLog, TheMassComesFromTheOverrideThenTheVehicleThenTheLog) {
  const std::string path = WriteFile("log.csv", kThrottleLog);
  PreparedLog p = PrepareFlightLog(path, {}, /*need_thrust=*/false);
  ASSERT_TRUE(p.mass.has_value());
  EXPECT_EQ(*p.mass, 1.2);
  EXPECT_EQ(p.mass_origin, "the log's # mass_kg line");
  EXPECT_FALSE(p.log.HasColumn("thrust"));  // nothing to make newtons from, and not needed

  VehicleSource source;
  source.vehicle = VehicleParameters();
  source.vehicle->mass = 1.5;
  source.vehicle_origin = "v.yaml";
  p = PrepareFlightLog(path, source, false);
  EXPECT_EQ(*p.mass, 1.5);
  EXPECT_EQ(p.mass_origin, "v.yaml");
  source.mass = 1.7;
  source.mass_origin = "the caller";
  p = PrepareFlightLog(path, source, false);
  EXPECT_EQ(*p.mass, 1.7);
  EXPECT_EQ(p.mass_origin, "the caller");
}

TEST(PrepareFlightLog, ThrustFromTheVehicleModelWithTheVoltage) {
  VehicleSource source;
  source.vehicle = VehicleParameters();
  source.vehicle->thrust_model = {30.0, 0.4, 16.0};
  source.vehicle_origin = "v.yaml";
  const PreparedLog p = PrepareFlightLog(WriteFile("log.csv", kThrottleLog), source, true);
  ASSERT_TRUE(p.log.HasColumn("thrust"));
  const std::vector<double>& thrust = p.log.Column("thrust");
  EXPECT_DOUBLE_EQ(thrust[0], 30.0 * (0.6 * 0.5 + 0.4 * 0.25));
  EXPECT_DOUBLE_EQ(thrust[1], 30.0 * (0.6 * 0.6 + 0.4 * 0.36) * (15.5 / 16.0) * (15.5 / 16.0));
  ASSERT_FALSE(p.notes.empty());
  EXPECT_EQ(p.notes.back(), "thrust from the thrust model of v.yaml");
}

TEST(PrepareFlightLog, AULogWithAMassGetsThrustFromItsHoverThrottle) {
  VehicleSource source;
  source.mass = 1.5;
  source.mass_origin = "the caller";
  const PreparedLog p = PrepareFlightLog(RealULog("sample_px4_events.ulg"), source, true);
  ASSERT_TRUE(p.log.HasColumn("thrust"));
  const double hover = *p.log.MetadataNumber(kHoverThrottleMetadataKey);
  const std::vector<double>& throttle = p.log.Column("throttle");
  const std::vector<double>& thrust = p.log.Column("thrust");
  for (std::size_t r = 0; r < thrust.size(); r += 97) {
    EXPECT_NEAR(thrust[r], 1.5 * kGravity * throttle[r] / hover, 1e-9);
  }
  EXPECT_NE(p.notes.back().find("thrust from the hover throttle"), std::string::npos);
  // Without the mass nothing gives newtons: a clear error when they are needed.
  try {
    PrepareFlightLog(RealULog("sample_px4_events.ulg"), {}, true);
    FAIL();
  } catch (const UnknownThrustError& e) {
    EXPECT_NE(e.rule().find("no 'thrust' column"), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), RealULog("sample_px4_events.ulg"));
  }
}

}  // namespace
}  // namespace proxima
