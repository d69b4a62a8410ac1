// The car emulator's drive record: (17) along the plant's states.
#include "gnep/vil/car_sim/car_drive_record.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gnep/core/input_error.h"
#include "vil_test_support.h"

namespace gnep::vil::car_sim {
namespace {

TEST(CarDriveRecord, IntegratesTheModelOverTheTimeSinceTheLastRecord) {
  const auto dir = testing::fresh_temp_dir("drive_record");
  const core::FuelModelParams model;
  CarDriveRecord drive(model, (dir / "fuel.csv").string());
  drive.record(10.0, 0.0, 0.0);    // the first record integrates nothing
  drive.record(12.0, 0.0, 0.0);    // 2 s idling: p0
  drive.record(12.5, 15.0, 1.0);   // 0.5 s accelerating
  drive.record(13.0, 15.0, -3.0);  // 0.5 s braking: no fuel
  const double expected = 2.0 * model.p0_g_per_s + 0.5 * core::fuel_rate_g_per_s(model, 15.0, 1.0);
  EXPECT_NEAR(drive.fuel_g(), expected, 1e-12);
  EXPECT_EQ(drive.records(), 4u);
  EXPECT_DOUBLE_EQ(drive.latest().accel_mps2, -3.0);
  EXPECT_DOUBLE_EQ(core::fuel_rate_g_per_s(model, 15.0, -3.0), 0.0);
}

TEST(CarDriveRecord, LogsCumulativeFuelAndRefusesAnUnwritableLog) {
  const auto dir = testing::fresh_temp_dir("drive_record_log");
  {
    CarDriveRecord drive(core::FuelModelParams{}, (dir / "fuel.csv").string());
    drive.record(1.0, 0.0, 0.0);
    drive.record(3.0, 0.0, 0.0);
  }
  std::istringstream text(testing::read_text(dir / "fuel.csv"));
  std::string header, first, second;
  std::getline(text, header);
  std::getline(text, first);
  std::getline(text, second);
  EXPECT_EQ(header, "time_s,speed_mps,accel_mps2,fuel_rate_g_per_s,fuel_g");
  EXPECT_EQ(first, "1.000000,0.000000,0.000000,0.371000,0.000000000");
  EXPECT_EQ(second, "3.000000,0.000000,0.000000,0.371000,0.742000000");
  EXPECT_THROW(CarDriveRecord(core::FuelModelParams{}, "/nonexistent/dir/fuel.csv"), core::InputError);
}

}  // namespace
}  // namespace gnep::vil::car_sim
