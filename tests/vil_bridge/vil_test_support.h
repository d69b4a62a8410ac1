#pragma once
// Helpers shared by the gnep_vil tests: keys, temporary folders, matchers.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gnep/vil/auth_key.h"

namespace gnep::vil::testing {

// A 32-byte key whose bytes are seed, seed+1, ...
inline AuthKey test_key(std::uint8_t seed = 0) {
  std::vector<std::uint8_t> bytes(32);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(seed + i);
  return AuthKey(bytes);
}

inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("gnep_vil_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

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
