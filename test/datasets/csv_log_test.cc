#include "proxima/datasets/csv_log.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <gtest/gtest.h>

namespace proxima {
namespace {

const char kHeader[] = "t,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust";
const char kRow0[] = "0.00,0,0,1,0,0,0,0,0,0,13.7";
const char kRow1[] = "0.01,0,0,1.001,0,0,0.1,0,0,0,13.8";

FlightLog Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseCsvLog(in, "log.csv");
}

// Expects a LogFormatError at the given place whose rule mentions `needle`.
void ExpectError(const std::string& text, int line, int column, const std::string& needle) {
  try {
    Parse(text);
    FAIL() << "no error for:\n" << text;
  } catch (const LogFormatError& e) {
    EXPECT_EQ(e.file(), "log.csv");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(e.rule().find(needle), std::string::npos) << e.what();
    // The position as far as it is known: "log.csv:L:C: ", "log.csv:L: ", "log.csv: ".
    const std::string where = "log.csv" + (line > 0 ? ":" + std::to_string(line) : "") +
                              (line > 0 && column > 0 ? ":" + std::to_string(column) : "") + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
  }
}

std::string Lines(std::initializer_list<std::string> lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

TEST(CsvLog, ReadsAValidLogWithMetadataCommentsAndExtras) {
  const FlightLog log = Parse(
      "\xEF\xBB\xBF# a comment\r\n# mass_kg: 1.4\r\n"
      "t,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust,voltage,my_extra\r\n"
      "0.00,0,0,1,0,0,0,0,0,0,13.7,16.1,7\r\n\r\n"
      "0.01,0,0,1.001,0,0,0.1,0,0,0,13.8,,8\r\n");
  EXPECT_EQ(log.num_rows(), 2u);
  EXPECT_DOUBLE_EQ(*log.MetadataNumber("mass_kg"), 1.4);
  EXPECT_DOUBLE_EQ(log.Column("z")[1], 1.001);
  EXPECT_DOUBLE_EQ(log.Column("my_extra")[1], 8.0);
  EXPECT_TRUE(std::isnan(log.Column("voltage")[1]));  // missing optional value
}

TEST(CsvLog, WriteThenReadIsExact) {
  FlightLog log = Parse(Lines({kHeader, kRow0, kRow1}));
  log.SetColumn("fz_true", {0.1 + 0.2, std::nan("")});
  log.SetMetadata("mass_kg", "1.4");
  std::stringstream buffer;
  WriteCsvLog(log, buffer);
  const FlightLog back = ParseCsvLog(buffer, "roundtrip");
  ASSERT_EQ(back.column_names(), log.column_names());
  for (const auto& name : log.column_names()) {
    for (size_t r = 0; r < log.num_rows(); ++r) {
      const double a = log.Column(name)[r], b = back.Column(name)[r];
      if (std::isnan(a)) {
        EXPECT_TRUE(std::isnan(b));
      } else {
        EXPECT_EQ(a, b) << name;  // bit-exact
      }
    }
  }
  EXPECT_EQ(back.Metadata("mass_kg"), "1.4");
}

TEST(CsvLog, TheThrustSourceIsSetpointMeasuredOrAbsent) {
  EXPECT_EQ(Parse(Lines({kHeader, kRow0})).thrust_source(), ThrustSource::kUnknown);
  EXPECT_EQ(Parse(Lines({"# thrust_source: setpoint", kHeader, kRow0})).thrust_source(),
            ThrustSource::kSetpoint);
  EXPECT_EQ(Parse(Lines({"# thrust_source: measured", kHeader, kRow0})).thrust_source(),
            ThrustSource::kMeasured);
  ExpectError(Lines({"# mass_kg: 1", "# thrust_source: commanded", kHeader, kRow0}), 2, 1,
              "'# thrust_source: commanded' must be setpoint or measured");
}

TEST(CsvLog, EmptyFile) { ExpectError("", 0, 0, "empty log"); }
TEST(CsvLog, OnlyComments) { ExpectError("# x: 1\n\n", 2, 0, "empty log"); }
TEST(CsvLog, HeaderWithoutRows) { ExpectError(Lines({kHeader}), 1, 0, "no data rows"); }

TEST(CsvLog, MissingRequiredColumn) {
  ExpectError(Lines({"t,x,y,z,vx,vy,vz,roll,pitch,yaw", "0,0,0,0,0,0,0,0,0,0"}), 1, 0,
              "missing required column 'thrust'");
}

TEST(CsvLog, DuplicateAndEmptyColumnNames) {
  ExpectError(Lines({std::string(kHeader) + ",x"}), 1, 12, "duplicate column name 'x'");
  ExpectError(Lines({std::string(kHeader) + ",,a"}), 1, 12, "empty column name");
}

TEST(CsvLog, NonNumericCell) {
  ExpectError(Lines({kHeader, kRow0, "0.02,0,0,abc,0,0,0,0,0,0,13"}), 3, 4,
              "'abc' is not a number in column 'z'");
  ExpectError(Lines({kHeader, "0.02,0,0,1.5m,0,0,0,0,0,0,13"}), 2, 4, "'1.5m' is not a number");
}

// Every number form strtod reads is read, to the same double: a sign,
// exponents, hexadecimal, an underflow to a denormal or zero.
TEST(CsvLog, NumbersReadAsStrtodReadsThem) {
  const char* const cells[] = {
      "+1.5", "-0.25", "1e-3", "1E+2", "0x1p-2", "1e-310", "1e-400", "0.1", "13.700000000000001",
      ".5",   "5."};
  for (const char* cell : cells) {
    const FlightLog log = Parse(Lines({kHeader, std::string("0,0,0,") + cell + ",0,0,0,0,0,0,13"}));
    EXPECT_EQ(log.Column("z")[0], std::strtod(cell, nullptr)) << cell;
  }
}

TEST(CsvLog, NonFiniteInRequiredColumn) {
  ExpectError(Lines({kHeader, "0,0,0,nan,0,0,0,0,0,0,13"}), 2, 4, "missing value in column 'z'");
  ExpectError(Lines({kHeader, "0,0,0,1,0,0,0,0,0,0,"}), 2, 11, "missing value in column 'thrust'");
  ExpectError(Lines({kHeader, "0,0,0,1,inf,0,0,0,0,0,13"}), 2, 5, "non-finite value 'inf'");
  ExpectError(Lines({kHeader, "0,0,0,1,0,0,0,0,0,0,1e999"}), 2, 11, "overflows a double");
}

// Schema v1.1: a row may leave a measurement channel empty (not fresh), all
// three cells of it; the inputs and t are on every row.
TEST(CsvLog, MultiRateRowsLeaveWholeChannelsEmpty) {
  std::istringstream in(Lines({std::string(kHeader) + ",ax,ay,az", "0,0,0,1,0,0,0,0,0,0,13,0,0,9.8",
                               "0.004,,,,,,,0,0,0,13,0.1,0,9.8", "0.008,,,,0,0,0.1,0,0,0,13,,,"}));
  const FlightLog log = ParseCsvLog(in, "multi.csv");
  ASSERT_EQ(log.num_rows(), 3u);
  EXPECT_TRUE(std::isnan(log.Column("x")[1]));
  EXPECT_EQ(log.Column("vz")[2], 0.1);
  EXPECT_TRUE(std::isnan(log.Column("az")[2]));
  ExpectError(Lines({kHeader, "0,0,,1,0,0,0,0,0,0,13"}), 2, 3,
              "the position cells x, y, z are all present or all empty");
  ExpectError(Lines({std::string(kHeader) + ",ax,ay,az", "0,0,0,1,0,0,0,0,0,0,13,0,,9.8"}), 2, 13,
              "the specific force cells ax, ay, az are all present or all empty");
  ExpectError(Lines({kHeader, "0,0,0,1,0,0,0,,0,0,13"}), 2, 8, "missing value in column 'roll'");
}

TEST(CsvLog, InfinityInOptionalColumnIsRejected) {
  ExpectError(Lines({std::string(kHeader) + ",voltage", std::string(kRow0) + ",-inf"}), 2, 12,
              "non-finite value '-inf' in column 'voltage'");
}

TEST(CsvLog, NonMonotonicAndDuplicateTime) {
  ExpectError(Lines({kHeader, kRow1, kRow0}), 3, 1, "time must strictly increase");
  ExpectError(Lines({kHeader, kRow0, kRow0}), 3, 1, "follows t = 0 on line 2");
}

TEST(CsvLog, RaggedRows) {
  ExpectError(Lines({kHeader, kRow0, "0.01,0,0,1"}), 3, 5, "row has 4 cells, the header has 11");
  ExpectError(Lines({kHeader, std::string(kRow1) + ",9"}), 2, 12, "row has 12 cells");
}

TEST(CsvLog, TruncatedLastLine) {
  const std::string full = Lines({kHeader, kRow0, kRow1});
  ExpectError(full.substr(0, full.size() - 8), 3, 10, "row has 9 cells");
}

TEST(CsvLog, MissingFileNamesThePath) {
  try {
    ReadCsvLog("/nonexistent/flight.csv");
    FAIL();
  } catch (const LogFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/flight.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(CsvLog, UnwritablePathThrows) {
  FlightLog log = Parse(Lines({kHeader, kRow0}));
  EXPECT_THROW(WriteCsvLog(log, "/nonexistent/dir/out.csv"), std::runtime_error);
}

}  // namespace
}  // namespace proxima
