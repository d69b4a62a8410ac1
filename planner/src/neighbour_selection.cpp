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
  if (!(o.range_m >= 0.0)) throw std::invalid_argument("NeighbourSelectionOptions.range_m: expected >= 0");
  if (o.preceding_per_lane < 0 || o.trailing_per_lane < 0)
    throw std::invalid_argument("NeighbourSelectionOptions.preceding_per_lane/trailing_per_lane: expected >= 0");
  if (num_lanes < 1) throw std::invalid_argument("select_neighbours: expected num_lanes >= 1");
}

}  // namespace

int lane_of(double l_lane, int num_lanes) {
  return std::clamp(static_cast<int>(std::lround(l_lane)), 0, num_lanes - 1);
}

std::vector<SelectedNeighbour> select_neighbours(const VehicleObservation& ego,
                                                 const std::vector<VehicleObservation>& all,
                                                 const NeighbourSelectionOptions& options, int num_lanes) {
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
      n.role = c.ahead ? NeighbourRole::kImmediatePreceding : NeighbourRole::kImmediateTrailing;
    ++count;
    out.push_back(n);
  }
  return out;
}

}  // namespace gnep::planner

namespace gnep::planner {

NeighbourIndex::NeighbourIndex(const std::vector<VehicleObservation>& all, int num_lanes)
    : all_(all), num_lanes_(num_lanes) {
  if (num_lanes < 1) throw std::invalid_argument("NeighbourIndex: expected num_lanes >= 1");
  lanes_.resize(static_cast<size_t>(num_lanes));
  for (size_t i = 0; i < all.size(); ++i)
    lanes_[static_cast<size_t>(lane_of(all[i].l_lane, num_lanes))].push_back({all[i].s_m, i});
  for (auto& lane : lanes_)
    std::sort(lane.begin(), lane.end(),
              [](const Entry& a, const Entry& b) { return a.s_m < b.s_m || (a.s_m == b.s_m && a.index < b.index); });
}

std::vector<SelectedNeighbour> NeighbourIndex::select(const VehicleObservation& ego,
                                                      const NeighbourSelectionOptions& options) const {
  check(options, num_lanes_);
  const int ego_lane = lane_of(ego.l_lane, num_lanes_);
  std::vector<Candidate> picked;
  // Walks one lane's entries from position `from` outwards (step +1: ahead,
  // -1: behind), nearest first, and takes up to `limit` within the range.
  // Distances grow monotonically along the walk; among equal distances the
  // scan's order (by index into `all`) decides.
  auto take_nearest = [&](const std::vector<Entry>& entries, long from, long step, int lane, bool ahead, int limit) {
    int taken = 0;
    std::vector<size_t> group;
    for (long p = from; taken < limit && p >= 0 && p < static_cast<long>(entries.size());) {
      const double distance = std::abs(entries[static_cast<size_t>(p)].s_m - ego.s_m);
      if (distance > options.range_m) return;
      group.clear();
      for (; p >= 0 && p < static_cast<long>(entries.size()) &&
             std::abs(entries[static_cast<size_t>(p)].s_m - ego.s_m) == distance;
           p += step)
        group.push_back(entries[static_cast<size_t>(p)].index);
      std::sort(group.begin(), group.end());
      for (size_t index : group) {
        if (taken >= limit) break;
        if (all_[index].id == ego.id) continue;
        picked.push_back({index, distance, lane, ahead});
        ++taken;
      }
    }
  };
  for (int lane = std::max(0, ego_lane - 1); lane <= std::min(num_lanes_ - 1, ego_lane + 1); ++lane) {
    const std::vector<Entry>& entries = lanes_[static_cast<size_t>(lane)];
    const long first_ahead =
        std::lower_bound(entries.begin(), entries.end(), ego.s_m, [](const Entry& e, double s) { return e.s_m < s; }) -
        entries.begin();
    take_nearest(entries, first_ahead, +1, lane, true, options.preceding_per_lane);
    take_nearest(entries, first_ahead - 1, -1, lane, false, options.trailing_per_lane);
  }
  std::sort(picked.begin(), picked.end(), [](const Candidate& a, const Candidate& b) {
    return a.distance_m < b.distance_m || (a.distance_m == b.distance_m && a.index < b.index);
  });
  std::vector<SelectedNeighbour> out;
  bool first_ahead_taken = false, first_behind_taken = false;
  for (const Candidate& c : picked) {
    SelectedNeighbour n;
    n.index = c.index;
    bool& first = c.ahead ? first_ahead_taken : first_behind_taken;
    if (c.lane == ego_lane && !first) {
      n.role = c.ahead ? NeighbourRole::kImmediatePreceding : NeighbourRole::kImmediateTrailing;
      first = true;
    }
    out.push_back(n);
  }
  return out;
}

}  // namespace gnep::planner
