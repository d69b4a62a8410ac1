// The mixed insertion pattern: the slots, how many are CAVs, their numbering
// from the rear, desired speeds from the seed and within their bounds.
#include "gnep/cosim/loop/insertion_pattern.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace gnep::cosim {
namespace {

MixedInsertionSpec spec(int cavs, double penetration) {
  MixedInsertionSpec s;
  s.cavs = cavs;
  s.cav_penetration = penetration;
  return s;
}

TEST(InsertionPattern, ExactlyTheCavsAmongRoundedSlots) {
  EXPECT_EQ(pattern_size(spec(16, 0.5)), 32);
  EXPECT_EQ(pattern_size(spec(16, 1.0)), 16);
  EXPECT_EQ(pattern_size(spec(3, 0.25)), 12);
  EXPECT_EQ(pattern_size(spec(5, 0.3)), 17);  // 16.67 rounds to 17
  EXPECT_EQ(pattern_size(spec(0, 0.5)), 0);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto p = insertion_pattern(spec(16, 0.5), 2, seed);
    ASSERT_EQ(p.size(), 32u);
    int cavs = 0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      EXPECT_EQ(p[j].lane, static_cast<int>(j % 2));
      EXPECT_DOUBLE_EQ(p[j].s_m, 15.0 * static_cast<double>(j));
      cavs += p[j].cav;
    }
    EXPECT_EQ(cavs, 16);
  }
}

TEST(InsertionPattern, CavsAreNumberedFromTheRearAndHumansApart) {
  const auto p = insertion_pattern(spec(6, 0.5), 2, 3);
  int next_cav = 1, next_human = 1;
  for (const PatternVehicle& v : p) {
    if (v.cav) {
      EXPECT_EQ(v.id, "cav" + std::to_string(next_cav++));
    } else {
      EXPECT_EQ(v.id, "hv" + std::to_string(next_human++));
      EXPECT_EQ(v.speed_preference_mps, 0.0);
    }
  }
  EXPECT_EQ(next_cav, 7);
  EXPECT_EQ(next_human, 7);
}

TEST(InsertionPattern, SameSeedSamePatternOtherSeedsOtherPatterns) {
  const auto a = insertion_pattern(spec(16, 0.5), 2, 11);
  const auto b = insertion_pattern(spec(16, 0.5), 2, 11);
  int differing_seeds = 0;
  for (std::uint64_t seed = 12; seed < 22; ++seed) {
    const auto c = insertion_pattern(spec(16, 0.5), 2, seed);
    bool same = true;
    for (std::size_t j = 0; j < a.size(); ++j) same = same && a[j].cav == c[j].cav;
    differing_seeds += !same;
  }
  for (std::size_t j = 0; j < a.size(); ++j) {
    EXPECT_EQ(a[j].id, b[j].id);
    EXPECT_EQ(a[j].speed_preference_mps, b[j].speed_preference_mps);
  }
  // C(32, 16) patterns: ten seeds all giving a's pattern would be a broken draw.
  EXPECT_EQ(differing_seeds, 10);
}

// A penetration sweep keeps the slots and the seed: more CAVs add slots to
// the fewer CAVs' ones, and a slot's CAV has one desired speed at every share.
TEST(InsertionPattern, FixedSlotsGiveNestedCavsWithTheSameDesiredSpeeds) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::map<int, double> speed_of_slot;  // slot -> the desired speed of its CAV
    std::set<int> fewer;
    for (int cavs : {0, 8, 16, 24, 32}) {
      MixedInsertionSpec s;
      s.vehicles = 32;
      s.cavs = cavs;
      const auto p = insertion_pattern(s, 2, seed);
      ASSERT_EQ(p.size(), 32u);
      std::set<int> slots;
      for (int j = 0; j < 32; ++j) {
        if (!p[static_cast<std::size_t>(j)].cav) continue;
        slots.insert(j);
        const double v = p[static_cast<std::size_t>(j)].speed_preference_mps;
        const auto [it, fresh] = speed_of_slot.emplace(j, v);
        EXPECT_EQ(it->second, v) << "slot " << j << " at " << cavs << " CAVs, seed " << seed;
      }
      EXPECT_EQ(slots.size(), static_cast<std::size_t>(cavs));
      for (int j : fewer) EXPECT_EQ(slots.count(j), 1u) << "slot " << j << " lost at " << cavs << " CAVs";
      fewer = slots;
    }
  }
}

TEST(InsertionPattern, DesiredSpeedsFollowTheDistributionWithinItsBounds) {
  MixedInsertionSpec s = spec(32, 1.0);
  s.cav_speed = {12.5, 3.0, 8.0, 17.0};
  double sum = 0, sum2 = 0;
  int n = 0, distinct_from_bounds = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    for (const PatternVehicle& v : insertion_pattern(s, 2, seed)) {
      EXPECT_GE(v.speed_preference_mps, 8.0);
      EXPECT_LE(v.speed_preference_mps, 17.0);
      distinct_from_bounds += v.speed_preference_mps > 8.0 && v.speed_preference_mps < 17.0;
      sum += v.speed_preference_mps;
      sum2 += v.speed_preference_mps * v.speed_preference_mps;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // 1600 draws of a normal (12.5, 3) clamped to [8, 17] (mean 12.5 by
  // symmetry, sd ~2.6): the sample mean within 4 standard errors (0.26).
  EXPECT_NEAR(mean, 12.5, 0.26);
  EXPECT_GT(sd, 2.2);
  EXPECT_LT(sd, 3.0);
  EXPECT_GT(distinct_from_bounds, 1300);  // ~87 % fall inside the bounds
}

}  // namespace
}  // namespace gnep::cosim
