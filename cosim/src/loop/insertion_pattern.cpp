#include "gnep/cosim/loop/insertion_pattern.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "gnep/cosim/loop/cav_plant.h"

namespace gnep::cosim {
namespace {

// Its own stream of the run's seed, apart from the CAVs' tracker noise
// (cav_seed(seed, i) for i = 0..).
constexpr std::size_t kPatternStream = 1u << 20;

// mt19937_64's sequence is fixed by the C++ standard; the library's
// distributions are not, so the draws below are our own.
double uniform01(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; }

double standard_normal(std::mt19937_64& rng) {
  constexpr double kTwoPi = 6.283185307179586;
  return std::sqrt(-2.0 * std::log(uniform01(rng))) * std::cos(kTwoPi * uniform01(rng));
}

}  // namespace

int pattern_size(const MixedInsertionSpec& spec) {
  if (spec.vehicles > 0) return spec.vehicles;
  if (spec.cavs <= 0) return 0;
  return std::max(spec.cavs, static_cast<int>(std::lround(spec.cavs / spec.cav_penetration)));
}

std::vector<PatternVehicle> insertion_pattern(const MixedInsertionSpec& spec, int num_lanes, std::uint64_t seed) {
  const int n = pattern_size(spec);
  std::mt19937_64 rng(cav_seed(seed, kPatternStream));
  // Fisher-Yates: the first spec.cavs entries of a random permutation of the
  // slots are the CAVs' slots.
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  for (int i = n - 1; i > 0; --i) {
    const auto j = static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(i + 1));
    std::swap(order[static_cast<std::size_t>(i)], order[j]);
  }
  std::vector<bool> is_cav(static_cast<std::size_t>(n), false);
  for (int i = 0; i < spec.cavs; ++i) is_cav[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = true;
  // A desired speed for every slot, drawn whether or not the slot is a CAV:
  // with the same slots and seed, a penetration sweep then gets nested CAV
  // sets (the first k of the same permutation) and each slot's CAV the same
  // desired speed at every penetration, so only the automation changes.
  std::vector<double> slot_speed(static_cast<std::size_t>(n));
  for (double& v : slot_speed) {
    const double drawn = spec.cav_speed.mean_mps + spec.cav_speed.dev_mps * standard_normal(rng);
    v = std::clamp(drawn, spec.cav_speed.min_mps, spec.cav_speed.max_mps);
  }
  std::vector<PatternVehicle> out;
  int cavs = 0, humans = 0;
  for (int j = 0; j < n; ++j) {
    PatternVehicle v;
    v.cav = is_cav[static_cast<std::size_t>(j)];
    v.lane = j % num_lanes;
    v.s_m = j * spec.spacing_m;
    if (v.cav) {
      v.id = "cav" + std::to_string(++cavs);
      v.speed_preference_mps = slot_speed[static_cast<std::size_t>(j)];
    } else {
      v.id = "hv" + std::to_string(++humans);
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace gnep::cosim
