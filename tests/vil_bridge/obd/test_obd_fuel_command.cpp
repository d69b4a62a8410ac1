#include "gnep/vil/obd/obd_fuel_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "gnep/vil/obd/obd_csv.h"
#include "obd_test_support.h"

namespace gnep::vil::obd {
namespace {

// 10 s at 1 g/s (14.64 g/s of air, lambda 1, load 40 %, 50 km/h), then 10 s
// of overrun (load 8 %, 50 km/h, MAF 3 g/s: cut off by (19)).
std::string write_drive(const test::TempDir& dir) {
  const std::string path = dir.path() + "/drive.csv";
  std::ofstream f(path);
  ObdCsvWriter w(f);
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    const bool overrun = k > 100;  // from 10.1 s
    w.write({t, 0x10, overrun ? 3.0 : 14.64});
    w.write({t + 0.02, 0x44, 1.0});
    w.write({t + 0.04, 0x04, overrun ? 8.0 : 40.0});
    w.write({t + 0.06, 0x0D, 50.0});
    w.write({t + 0.08, 0x0C, 1800.0});
  }
  return path;
}

double json_field(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return NAN;
  return std::stod(json.substr(at + key.size() + 4));
}

TEST(ObdFuelCommand, ScoresARecordedDrive) {
  test::TempDir dir;
  const std::string log = write_drive(dir);
  std::ostringstream out, err;
  ASSERT_EQ(run_obd_fuel_command({log, "--start", "1", "--stop", "9"}, out, err), 0) << err.str();
  EXPECT_NEAR(json_field(out.str(), "fuel_g"), 8.0, 1e-6) << out.str();
  EXPECT_NE(out.str().find("\"status\": \"Ok\""), std::string::npos);
  EXPECT_NE(out.str().find("\"lambda_source\": \"commanded (0x44)\""), std::string::npos);
  EXPECT_EQ(json_field(out.str(), "unused"), 201.0);  // rpm is logged, not used
  std::ostringstream whole;
  ASSERT_EQ(run_obd_fuel_command({log, "--start", "1", "--stop", "19"}, whole, err), 0);
  // 9 s fuelled, then the overrun: cut, whatever MAF says. The lift-off at
  // 10 s falls between two load samples (10.04 and 10.14).
  const double fuel = json_field(whole.str(), "fuel_g");
  EXPECT_GT(fuel, 9.0);
  EXPECT_LT(fuel, 9.15);
  EXPECT_GT(json_field(whole.str(), "cutoff_s"), 8.85);
}

TEST(ObdFuelCommand, TheThresholdIsAnOption) {
  test::TempDir dir;
  const std::string log = write_drive(dir);
  std::ostringstream out, err;
  // With a threshold under the overrun's 8 %, (19) never applies: 3 g/s of air counts.
  ASSERT_EQ(run_obd_fuel_command({log, "--start", "11", "--stop", "19", "--dfco-load-pct", "5"}, out, err), 0);
  EXPECT_NEAR(json_field(out.str(), "fuel_g"), 8.0 * 3.0 / 14.64, 1e-6);
}

TEST(ObdFuelCommand, BadInputIsOneLineAndExitCode2) {
  test::TempDir dir;
  const std::string log = write_drive(dir);
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{}, "obd-fuel: missing LOG (a CSV of OBD-II readings: time_s,pid,value)\n"},
      {{log, "--start"}, "obd-fuel: option --start needs a value\n"},
      {{log, "--stop", "x"}, "obd-fuel: option --stop: expected a number, got 'x'\n"},
      {{log, "--dfco-load-pct", "120"}, "obd-fuel: option --dfco-load-pct: value 120 is out of range\n"},
      {{log, "--lambda", "guess"}, "obd-fuel: option --lambda: expected 'commanded' or 'wideband', got 'guess'\n"},
      {{log, "--start", "5", "--stop", "1"}, "obd-fuel: option --stop: 1 is before --start 5\n"},
      {{log, "--frobnicate", "1"}, "obd-fuel: unknown option --frobnicate\n"},
      {{log, log}, "obd-fuel: one LOG expected, got '" + log + "' and '" + log + "'\n"},
  };
  for (const auto& [args, message] : cases) {
    std::ostringstream out, err;
    EXPECT_EQ(run_obd_fuel_command(args, out, err), 2);
    EXPECT_EQ(err.str(), message);
    EXPECT_TRUE(out.str().empty());
  }
  const std::string bad = dir.path() + "/bad.csv";
  std::ofstream(bad) << "time,pid,value\n0.1,0x10,5\n";
  std::ostringstream out, err;
  EXPECT_EQ(run_obd_fuel_command({bad}, out, err), 2);
  EXPECT_EQ(err.str(), "obd-fuel: " + bad + ":1: field 'header': expected 'time_s,pid,value', got 'time,pid,value'\n");
  EXPECT_TRUE(out.str().empty());
}

TEST(ObdFuelCommand, BadRowsAreSkippedAndCounted) {
  test::TempDir dir;
  const std::string log = write_drive(dir);
  std::ostringstream clean_out, clean_err;
  ASSERT_EQ(run_obd_fuel_command({log, "--start", "1", "--stop", "9"}, clean_out, clean_err), 0);
  EXPECT_EQ(json_field(clean_out.str(), "bad_rows"), 0.0);
  EXPECT_TRUE(clean_err.str().empty());
  // The same drive with a corrupted line in it and half a line at its end.
  std::ifstream in(log);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string dirty = dir.path() + "/dirty.csv";
  const auto second_row = text.find('\n', text.find('\n') + 1) + 1;
  std::ofstream(dirty) << text.substr(0, second_row) << "0.55,0x10,fi\xffve\n" << text.substr(second_row) << "99.0,0x1";
  std::ostringstream out, err;
  ASSERT_EQ(run_obd_fuel_command({dirty, "--start", "1", "--stop", "9"}, out, err), 0) << err.str();
  EXPECT_EQ(json_field(out.str(), "bad_rows"), 2.0);
  EXPECT_DOUBLE_EQ(json_field(out.str(), "fuel_g"), json_field(clean_out.str(), "fuel_g"));
  EXPECT_EQ(err.str().rfind("obd-fuel: skipped 2 bad rows, the first " + dirty + ":", 0), 0u) << err.str();
}

TEST(ObdFuelCommand, HelpIsUsageAndExitCode0) {
  std::ostringstream out, err;
  EXPECT_EQ(run_obd_fuel_command({"--help"}, out, err), 0);
  EXPECT_NE(out.str().find("usage: gnep-cosim obd-fuel LOG"), std::string::npos);
}

}  // namespace
}  // namespace gnep::vil::obd
