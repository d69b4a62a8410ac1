#include "gnep/planner/neighbour_selection.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <stdexcept>
#include <string>

namespace gnep::planner {
namespace {

VehicleObservation at(const std::string& id, double s, double l) {
  VehicleObservation v;
  v.id = id;
  v.s_m = s;
  v.l_lane = l;
  return v;
}

// id -> role of the selected vehicles.
std::map<std::string, NeighbourRole> selected(const VehicleObservation& ego, const std::vector<VehicleObservation>& all,
                                              int num_lanes = 2, const NeighbourSelectionOptions& o = {}) {
  std::map<std::string, NeighbourRole> out;
  for (const SelectedNeighbour& n : select_neighbours(ego, all, o, num_lanes)) out[all[n.index].id] = n.role;
  return out;
}

TEST(planner_neighbour_selection, TwoAheadAndTwoBehindPerLane) {
  const VehicleObservation ego = at("ego", 100, 0);
  const std::vector<VehicleObservation> all = {
      ego,
      at("r_a1", 110, 0),
      at("r_a2", 130, 0.1),
      at("r_a3", 150, 0),  // ego lane, ahead
      at("r_b1", 90, 0),
      at("r_b2", 70, -0.1),
      at("r_b3", 50, 0),  // ego lane, behind
      at("l_a1", 105, 1),
      at("l_a2", 120, 0.9),
      at("l_a3", 140, 1),  // left lane, ahead
      at("l_b1", 99, 1),
      at("l_b2", 95, 1.1),
      at("l_b3", 60, 1),  // left lane, behind
  };
  using R = NeighbourRole;
  const std::map<std::string, R> expected = {{"r_a1", R::kImmediatePreceding},
                                             {"r_a2", R::kOther},
                                             {"r_b1", R::kImmediateTrailing},
                                             {"r_b2", R::kOther},
                                             {"l_a1", R::kOther},
                                             {"l_a2", R::kOther},
                                             {"l_b1", R::kOther},
                                             {"l_b2", R::kOther}};
  EXPECT_EQ(selected(ego, all), expected);
}

TEST(planner_neighbour_selection, RangeIs250mInclusive) {
  const VehicleObservation ego = at("ego", 300, 1);
  const std::vector<VehicleObservation> all = {at("edge_ahead", 550, 1), at("too_far", 550.5, 0),
                                               at("edge_behind", 50, 0), at("far_behind", 49, 1)};
  const auto s = selected(ego, all);
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s.at("edge_ahead"), NeighbourRole::kImmediatePreceding);
  EXPECT_EQ(s.at("edge_behind"), NeighbourRole::kOther);  // the adjacent lane
}

TEST(planner_neighbour_selection, OnlyAdjacentLanesOfTheRoad) {
  const std::vector<VehicleObservation> all = {at("lane0", 110, 0), at("lane1", 110, 1), at("lane2", 110, 2),
                                               at("changing", 120, 1.6)};
  // Ego in lane 0 of 3: lane 2 is not adjacent; the changing vehicle (1.6) is in lane 2.
  auto s = selected(at("ego", 100, 0), all, 3);
  EXPECT_EQ(s.size(), 2u);
  EXPECT_TRUE(s.count("lane0") && s.count("lane1"));
  // Ego in the middle lane: all of them.
  s = selected(at("ego", 100, 1), all, 3);
  EXPECT_EQ(s.size(), 4u);
  EXPECT_EQ(s.at("lane1"), NeighbourRole::kImmediatePreceding);
  // On two lanes, 1.6 and 2 clamp to lane 1, the leftmost.
  s = selected(at("ego", 100, 0), all, 2);
  EXPECT_EQ(s.size(), 3u);  // lane0, and the two nearest ahead in lane 1
  EXPECT_FALSE(s.count("changing"));
}

TEST(planner_neighbour_selection, EgoLaneFromItsPositionAndTiesCountAsAhead) {
  // Ego mid-change at 0.6: its lane is 1.
  const std::vector<VehicleObservation> all = {at("beside", 100, 1), at("behind", 90, 1)};
  const auto s = selected(at("ego", 100, 0.6), all);
  EXPECT_EQ(s.at("beside"), NeighbourRole::kImmediatePreceding);
  EXPECT_EQ(s.at("behind"), NeighbourRole::kImmediateTrailing);
}

TEST(planner_neighbour_selection, NearestFirstAndCountsAreOptions) {
  const VehicleObservation ego = at("ego", 0, 0);
  const std::vector<VehicleObservation> all = {at("far", 40, 0), ego, at("near", 10, 0), at("mid", -20, 0)};
  NeighbourSelectionOptions o;
  const auto order = select_neighbours(ego, all, o, 2);
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(all[order[0].index].id, "near");
  EXPECT_EQ(all[order[1].index].id, "mid");
  EXPECT_EQ(all[order[2].index].id, "far");
  o.preceding_per_lane = 1;
  o.trailing_per_lane = 0;
  const auto s = selected(ego, all, 2, o);
  EXPECT_EQ(s.size(), 1u);
  EXPECT_EQ(s.at("near"), NeighbourRole::kImmediatePreceding);
  o.trailing_per_lane = -1;
  EXPECT_THROW(select_neighbours(ego, all, o, 2), std::invalid_argument);
}

TEST(planner_neighbour_selection, LaneOfRoundsAndClamps) {
  EXPECT_EQ(lane_of(0.49, 2), 0);
  EXPECT_EQ(lane_of(0.5, 2), 1);
  EXPECT_EQ(lane_of(-0.7, 2), 0);
  EXPECT_EQ(lane_of(2.2, 2), 1);
  EXPECT_EQ(lane_of(2.2, 3), 2);
}

// The index selects what the scan selects, in the same order with the same
// roles, on random traffic: many vehicles, positions on a coarse grid (so
// that ties in s and in distance occur), lane positions between lanes and
// beyond the road's lanes, the ego inside and outside the list, ranges and
// counts that cut the selection at different places.
TEST(planner_neighbour_selection, IndexSelectsWhatTheScanSelects) {
  std::mt19937_64 rng(15);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  int compared = 0, nonempty = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int num_lanes = 1 + static_cast<int>(rng() % 3);
    const int n = 1 + static_cast<int>(rng() % 80);
    std::vector<VehicleObservation> all;
    for (int i = 0; i < n; ++i)
      all.push_back(at("v" + std::to_string(i), 2.5 * std::floor(uniform(0, 400)), uniform(-0.7, num_lanes - 0.3)));
    NeighbourSelectionOptions o;
    o.range_m = trial % 4 == 0 ? 30.0 : 250.0;
    o.preceding_per_lane = static_cast<int>(rng() % 4);
    o.trailing_per_lane = static_cast<int>(rng() % 4);
    const NeighbourIndex index(all, num_lanes);
    for (int e = 0; e < 6; ++e) {
      // An ego from the list (skipped by id), or one at a free position.
      const VehicleObservation ego =
          e < 4 ? all[rng() % all.size()] : at("ego", 2.5 * std::floor(uniform(0, 400)), uniform(0, num_lanes - 1));
      const std::vector<SelectedNeighbour> scan = select_neighbours(ego, all, o, num_lanes);
      const std::vector<SelectedNeighbour> indexed = index.select(ego, o);
      ASSERT_EQ(indexed.size(), scan.size()) << "trial " << trial;
      for (size_t k = 0; k < scan.size(); ++k) {
        EXPECT_EQ(indexed[k].index, scan[k].index) << "trial " << trial << " k " << k;
        EXPECT_EQ(indexed[k].role, scan[k].role) << "trial " << trial << " k " << k;
      }
      ++compared;
      nonempty += !scan.empty();
    }
  }
  EXPECT_EQ(compared, 2400);
  EXPECT_GT(nonempty, 1500);  // the comparison is mostly of real selections
}

TEST(planner_neighbour_selection, IndexChecksItsInput) {
  const std::vector<VehicleObservation> all = {at("a", 0, 0)};
  EXPECT_THROW(NeighbourIndex(all, 0), std::invalid_argument);
  NeighbourSelectionOptions o;
  o.range_m = -1;
  EXPECT_THROW(NeighbourIndex(all, 2).select(at("ego", 0, 0), o), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::planner
