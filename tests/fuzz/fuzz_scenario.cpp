// Fuzzes the scenario loader, load_scenario (cosim/include/gnep/cosim/loop/
// scenario.h): the YAML file every run, sweep and vil session starts from.
//
// Input: the text of a scenario file. It is written into a scratch folder
// that holds links to the committed net and vehicle types
// (sumo_nets/two_lane/), so that `net_file: two_lane.net.xml` and
// `additional_files: [vtypes.add.xml]` name existing files, as in a real
// scenario folder.
//
// Invariants:
//  - loading throws nothing but core::InputError, whose message is one line
//    naming the file;
//  - a loaded scenario is within the documented ranges
//    (sumo_nets/scenarios/README.md), restated here: 1 to kMaxCavs speed
//    preferences in [1, 40] m/s, spacing in [6, 500] m, a step that divides
//    0.1 s, and so on; its strings go into summary.json (valid UTF-8);
//  - round trip: scenario_to_yaml of it, loaded again, writes the same
//    text (the resolved scenario a sweep hashes and stores).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/scenario.h"

#ifndef GNEP_SOURCE_DIR
#error "GNEP_SOURCE_DIR must name the source tree"
#endif

namespace gnep::fuzz {
namespace {

namespace fs = std::filesystem;

// The scratch folder, made once per process and removed at its exit.
const fs::path& scratch() {
  static const fs::path dir = [] {
    std::string pattern = (fs::temp_directory_path() / "gnep_fuzz_scenario.XXXXXX").string();
    if (!::mkdtemp(pattern.data())) invariant_broken("a scratch folder can be made", pattern);
    const fs::path d = pattern;
    const fs::path nets = fs::path(GNEP_SOURCE_DIR) / "sumo_nets" / "two_lane";
    fs::create_symlink(nets / "two_lane.net.xml", d / "two_lane.net.xml");
    fs::create_symlink(nets / "vtypes.add.xml", d / "vtypes.add.xml");
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch(), ignored);
    });
    return d;
  }();
  return dir;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path file = scratch() / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  return file;
}

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

void check_ranges(const cosim::Scenario& s) {
  require(!s.speed_preferences_mps.empty() && s.speed_preferences_mps.size() <= cosim::kMaxCavs,
          "1 to kMaxCavs speed preferences");
  for (double v : s.speed_preferences_mps) require(in(v, 1.0, 40.0), "speed preferences in [1, 40] m/s");
  require(in(s.road_origin_m, 0.0, 10000.0), "road_origin_m in [0, 10000]");
  require(in(s.cav_spacing_m, 6.0, 500.0), "cav_spacing_m in [6, 500]");
  require(in(s.cav_start_speed_mps, 0.0, 40.0), "cav_start_speed_mps in [0, 40]");
  require(s.cav_start_lane == 0 || s.cav_start_lane == 1, "cav_start_lane 0 or 1");
  require(in(s.travel_distance_m, 1.0, 10000.0), "travel_distance_m in [1, 10000]");
  require(in(s.step_length_s, 0.01, 0.1), "step_length_s in [0.01, 0.1]");
  const double steps = 0.1 / s.step_length_s;
  require(std::abs(steps - std::round(steps)) <= 1e-9, "the step divides 0.1 s");
  require(in(s.max_time_s, 1.0, 36000.0), "max_time_s in [1, 36000]");
  require(in(s.impeding.start_m, -1000.0, 10000.0) && in(s.impeding.max_speed_mps, 0.1, 40.0) &&
              in(s.impeding.start_speed_mps, 0.0, 40.0) && (s.impeding.lane == 0 || s.impeding.lane == 1),
          "impeding vehicle within its ranges");
  require(!s.net_file.empty() && fs::is_regular_file(s.net_file), "the net file exists");
  for (const auto& f : s.additional_files) require(fs::is_regular_file(f), "every additional file exists");
  // summary.json records these: nlohmann's dump throws on invalid UTF-8.
  const nlohmann::json strings = {s.name, s.road_edge, s.cav_type_id, s.impeding.type_id};
  (void)strings.dump();
}

void run(const std::uint8_t* data, std::size_t size) {
  const fs::path file = write("scenario.yaml", std::string(reinterpret_cast<const char*>(data), size));
  cosim::Scenario s;
  try {
    s = cosim::load_scenario(file);
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    require(what.find('\n') == std::string::npos, "the error is one line", what);
    require(what.rfind(file.string(), 0) == 0, "the error starts with the file's name", what);
    return;
  }
  check_ranges(s);
  const std::string yaml = cosim::scenario_to_yaml(s);
  cosim::Scenario back;
  try {
    back = cosim::load_scenario(write("resolved.yaml", yaml));
  } catch (const core::InputError& e) {
    invariant_broken("scenario_to_yaml writes a file load_scenario reads", e.what());
  }
  require(cosim::scenario_to_yaml(back) == yaml, "load(scenario_to_yaml(s)) writes the same text");
}

}  // namespace
}  // namespace gnep::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gnep::fuzz::run_guarded(gnep::fuzz::run, data, size, "nothing but core::InputError is thrown");
}
