#include "gnep/planner/neighbour_selection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gnep::planner {

namespace {

struct Candidate {
  size_t index;
  double distance_m;  // |s - s_ego|
  int lane;
  bool ahead;
};

void check(const NeighbourSelectionOptions& o, int num_lanes) {
  if (!(o.range_m >= 0.0))
    throw std::invalid_argument("NeighbourSelectionOptions.range_m: expected >= 0");
  if (o.preceding_per_lane < 0 || o.trailing_per_lane < 0)
    throw std::invalid_argument(
        "NeighbourSelectionOptions.preceding_per_lane/trailing_per_lane: expected >= 0");
  if (num_lanes < 1) throw std::invalid_argument("select_neighbours: expected num_lanes >= 1");
}

}  // namespace

int lane_of(double l_lane, int num_lanes) {
  return std::clamp(static_cast<int>(std::lround(l_lane)), 0, num_lanes - 1);
}

std::vector<SelectedNeighbour> select_neighbours(const VehicleObservation& ego,
                                                 const std::vector<VehicleObservation>& all,
                                                 const NeighbourSelectionOptions& options,
                                                 int num_lanes) {
  check(options, num_lanes);
  const int ego_lane = lane_of(ego.l_lane, num_lanes);
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < all.size(); ++i) {
    const VehicleObservation& v = all[i];
    const double distance = std::abs(v.s_m - ego.s_m);
    const int lane = lane_of(v.l_lane, num_lanes);
    if (v.id == ego.id || distance > options.range_m || std::abs(lane - ego_lane) > 1) continue;
    candidates.push_back({i, distance, lane, v.s_m >= ego.s_m});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.distance_m < b.distance_m; });
  // Per lane (ego lane - 1, ego lane, ego lane + 1) and direction: how many taken.
  int taken[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  std::vector<SelectedNeighbour> out;
  for (const Candidate& c : candidates) {
    int& count = taken[c.lane - ego_lane + 1][c.ahead ? 0 : 1];
    if (count >= (c.ahead ? options.preceding_per_lane : options.trailing_per_lane)) continue;
    SelectedNeighbour n;
    n.index = c.index;
    if (c.lane == ego_lane && count == 0)
      n.role = c.ahead ? NeighbourRole::ImmediatePreceding : NeighbourRole::ImmediateTrailing;
    ++count;
    out.push_back(n);
  }
  return out;
}

}  // namespace gnep::planner
