#include "proxima/datasets/flight_log.h"

#include <gtest/gtest.h>

namespace proxima {
namespace {

TEST(FlightLog, ColumnsRowsAndMetadata) {
  FlightLog log;
  log.AddColumn("t");
  log.AddColumn("x");
  log.AppendRow({0.0, 1.0});
  log.AppendRow({0.1, 2.0});
  EXPECT_EQ(log.num_rows(), 2u);
  EXPECT_EQ(log.Column("x")[1], 2.0);
  EXPECT_THROW(log.Column("y"), std::out_of_range);
  EXPECT_THROW(log.AppendRow({1.0}), std::invalid_argument);
  EXPECT_THROW(log.AddColumn("y"), std::invalid_argument);
  log.SetColumn("y", {5.0, 6.0});
  EXPECT_THROW(log.SetColumn("z", {1.0}), std::invalid_argument);
  log.SetMetadata("mass_kg", "1.4");
  EXPECT_DOUBLE_EQ(*log.MetadataNumber("mass_kg"), 1.4);
  EXPECT_FALSE(log.MetadataNumber("absent").has_value());
  log.SetMetadata("mass_kg", "heavy");
  EXPECT_THROW(log.MetadataNumber("mass_kg"), std::invalid_argument);
}

}  // namespace
}  // namespace proxima
