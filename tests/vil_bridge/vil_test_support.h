#pragma once
// Helpers of the gnep_vil tests: keys, a run's trajectory rows; the shared
// ones (temporary folders, files, text) from gnep_test_support.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "gnep/test_support/files.h"
#include "gnep/test_support/text.h"
#include "gnep/vil/auth_key.h"

namespace gnep::vil::testing {

using test_support::contains;
using test_support::fresh_temp_dir;
using test_support::read_text;
using test_support::write_text;

// A key file's text: 32 bytes in hex.
// A wall-clock time in seconds (2023-11), for messages stamped "now".
inline constexpr double kNow = 1.7e9;

constexpr const char* kTestKeyHex = "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff";

// A 32-byte key whose bytes are seed, seed+1, ...
inline AuthKey test_key(std::uint8_t seed = 0) {
  std::vector<std::uint8_t> bytes(32);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(seed + i);
  return AuthKey(bytes);
}

// One vehicle's rows of a run's trajectories.csv (time_s, vehicle, role,
// s_m, l_lanes, x_m, y_m, speed_mps, ...).
struct TrajectoryRow {
  double time_s = 0, s_m = 0, l_lanes = 0, x_m = 0, y_m = 0, speed_mps = 0;
};

inline std::vector<TrajectoryRow> trajectory_rows(const std::string& csv_text, const std::string& vehicle) {
  std::vector<TrajectoryRow> rows;
  std::istringstream csv(csv_text);
  std::string line;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (f.size() < 8 || f[1] != vehicle) continue;
    rows.push_back(
        {std::stod(f[0]), std::stod(f[3]), std::stod(f[4]), std::stod(f[5]), std::stod(f[6]), std::stod(f[7])});
  }
  return rows;
}

}  // namespace gnep::vil::testing
