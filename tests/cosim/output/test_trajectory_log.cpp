#include "gnep/cosim/output/trajectory_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::fresh_temp_dir;
using testing::read_text;

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, sep)) out.push_back(field);
  return out;
}

std::vector<std::string> lines_of(const std::string& text) { return split(text, '\n'); }

VehicleState vehicle(const std::string& id, VehicleRole role, double seed) {
  VehicleState v;
  v.id = id;
  v.role = role;
  // Values with more digits than the log keeps, of every sign and size.
  v.pose = {1234.56789012345 * seed, -0.0123456789123 * seed};
  v.centre = {98765.4321987654 * seed, -4321.12345678912 * seed};
  v.speed_mps = 16.9999999912345 * seed;
  v.accel_mps2 = -2.71828182845905 * seed;
  v.heading_rel_road_rad = 1.234567891234e-5 * seed;
  v.lane_index = static_cast<int>(seed) % 2;
  v.sumo_fuel_mg_per_s = 3141.59265358979 * seed;
  return v;
}

// The log keeps 10 significant digits: half a unit in the 10th digit.
void expect_ten_digits(const std::string& field, double value) {
  EXPECT_LE(std::abs(std::stod(field) - value), 5e-10 * std::abs(value)) << field << " vs " << value;
}

TEST(TrajectoryLog, TheCsvRoundTripsEveryVehicleOfEveryStep) {
  const std::vector<TrafficSnapshot> steps = {
      {0.1, {vehicle("cav1", VehicleRole::kCav, 1.0), vehicle("iv", VehicleRole::kImpeding, 2.0)}},
      {123.4, {vehicle("cav1", VehicleRole::kCav, 3.0), vehicle("flow.7", VehicleRole::kTraffic, 5.0)}},
  };
  TrajectoryLog log;
  for (const auto& s : steps) log.record(s);
  const auto dir = fresh_temp_dir("trajectory_log");
  log.write(dir / "trajectories.csv");
  const std::vector<std::string> lines = lines_of(read_text(dir / "trajectories.csv"));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0] + "\n", TrajectoryLog::header());
  const std::vector<std::string> columns = split(lines[0], ',');
  ASSERT_EQ(columns.size(), 12u);
  size_t row = 1;
  for (const auto& s : steps)
    for (const auto& v : s.vehicles) {
      const std::vector<std::string> f = split(lines[row++], ',');
      ASSERT_EQ(f.size(), columns.size()) << lines[row - 1];
      expect_ten_digits(f[0], s.time_s);
      EXPECT_EQ(f[1], v.id);
      EXPECT_EQ(f[2], role_name(v.role));
      expect_ten_digits(f[3], v.pose.s_m);
      expect_ten_digits(f[4], v.pose.l_lanes);
      expect_ten_digits(f[5], v.centre.x_m);
      expect_ten_digits(f[6], v.centre.y_m);
      expect_ten_digits(f[7], v.speed_mps);
      expect_ten_digits(f[8], v.accel_mps2);
      expect_ten_digits(f[9], v.heading_rel_road_rad);
      EXPECT_EQ(std::stoi(f[10]), v.lane_index);
      expect_ten_digits(f[11], v.sumo_fuel_mg_per_s);
    }
}

TEST(TrajectoryLog, AnEmptyLogIsTheHeaderAndWritingTwiceGivesTheSameFile) {
  const auto dir = fresh_temp_dir("trajectory_log_empty");
  TrajectoryLog empty;
  empty.write(dir / "empty.csv");
  EXPECT_EQ(read_text(dir / "empty.csv"), TrajectoryLog::header());
  TrajectoryLog log;
  log.record({1.0, {vehicle("cav1", VehicleRole::kCav, 1.0)}});
  log.write(dir / "a.csv");
  log.write(dir / "b.csv");
  EXPECT_EQ(read_text(dir / "a.csv"), read_text(dir / "b.csv"));
  EXPECT_EQ(lines_of(read_text(dir / "a.csv")).size(), 2u);
}

TEST(TrajectoryLog, ABadPathIsAnErrorNamingIt) {
  TrajectoryLog log;
  log.record({1.0, {vehicle("cav1", VehicleRole::kCav, 1.0)}});
  try {
    log.write("/nonexistent_dir_for_gnep/trajectories.csv");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_for_gnep/"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("trajectories.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gnep::cosim
