// A vehicle-in-the-loop car that goes silent mid-run:
// `gnep-cosim vil --neighbours` with the car emulator as cav2, whose
// localisation drops out for 2 s (`gnep-car-sim --pose-gap`) while it drives
// on. Asserted from the plans (neighbours.csv: which version of each
// neighbour every CAV planned against): once the bridge's watchdog calls the
// stream stale, the other CAVs plan against the planner's prediction of the
// car within 2 planning ticks, not against its last shared intention; once
// the stream is fresh again they switch back to its intention, a new one,
// never the plan it made before it went silent. cav2 rather than cav1: cav1
// plans before cav2 in every step, so on the step the car returns cav1 would
// still see the pre-silence plan on the board if the planner did not
// withdraw it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vil_loop_support.h"

namespace gnep::vil {
namespace {

// The bound: the other CAVs plan against the prediction within 2
// planning ticks of the car going stale (and back against its intention
// within 2 of its return).
constexpr int kMaxTicksToSwitch = 2;
constexpr double kPlanningPeriod_s = 0.1;  // the planner's 10 Hz (ARCHITECTURE.md)
// The outage: 6 s into the car's drive (the CAVs are close together then),
// 2 s long: four times the watchdog's 0.5 s, so the stale spell lasts
// 1.5 s, 15 planning ticks.
constexpr const char* kPoseGap = "6,2";
constexpr const char* kEgo = "cav2";

struct NeighbourRow {
  double plan_time_s = 0.0;
  std::string ego, vehicle, source;
  double intention_time_s = NAN;
};

std::vector<NeighbourRow> neighbour_rows(const std::filesystem::path& file) {
  std::vector<NeighbourRow> rows;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // plan_time_s,ego,vehicle,source,intention_time_s
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (f.size() < 4) continue;
    NeighbourRow r{std::stod(f[0]), f[1], f[2], f[3]};
    if (f.size() > 4 && !f[4].empty()) r.intention_time_s = std::stod(f[4]);
    rows.push_back(r);
  }
  return rows;
}

// The planning tick (1 = the first plan made after the transition) of a plan
// made at plan_time_s, for a transition seen by the poll of sim time at_s.
int tick_after(double plan_time_s, double at_s) {
  return static_cast<int>(std::lround((plan_time_s - at_s) / kPlanningPeriod_s)) + 1;
}

TEST(VilStaleCar, OtherCavsPredictASilentCarAndTakeItsIntentionBackWhenItReturns) {
  testing::CarAndBridge loop("vil_stale");
  const auto& dir = loop.dir;
  loop.run(std::string("--idle-timeout 3 --max-time 120 --pose-gap ") + kPoseGap,
           std::string("--max-time 16 --neighbours --ego ") + kEgo + " --out " + loop.path("vil"));
  const int bridge_status = loop.bridge_status, car_status = loop.car_status;
  ASSERT_EQ(bridge_status, 0) << testing::read_text(dir / "bridge.log");
  EXPECT_EQ(car_status, 0) << testing::read_text(dir / "car.log");
  EXPECT_TRUE(testing::contains(testing::read_text(dir / "car.log"), "poses withheld (--pose-gap)"))
      << testing::read_text(dir / "car.log");
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "vil/summary.json"));
  const auto& vil = summary["vil"];

  // fresh (the start), stale (the outage), fresh (its end).
  const auto& transitions = vil["stream_transitions"];
  ASSERT_EQ(transitions.size(), 3u) << vil;
  ASSERT_EQ(transitions[0]["to"], "fresh");
  ASSERT_EQ(transitions[1]["to"], "stale");
  ASSERT_EQ(transitions[2]["to"], "fresh");
  const double fresh_s = transitions[0]["sim_time_s"], stale_s = transitions[1]["sim_time_s"],
               back_s = transitions[2]["sim_time_s"];
  EXPECT_EQ(vil["stale_episodes"], 1) << vil;

  // Every plan another CAV made with the car among its neighbours.
  int first_predicted_tick = 0, first_back_tick = 0, stale_rows = 0, back_rows = 0, before_rows = 0;
  for (const NeighbourRow& r : neighbour_rows(dir / "vil/neighbours.csv")) {
    if (r.vehicle != kEgo || r.ego == kEgo) continue;
    const bool intention = r.source == "intention";
    if (r.plan_time_s >= fresh_s + kPlanningPeriod_s - 1e-6 && r.plan_time_s < stale_s - 1e-6) {
      // Fresh: its shared plan.
      ++before_rows;
      EXPECT_TRUE(intention) << r.ego << " at " << r.plan_time_s;
    } else if (r.plan_time_s >= stale_s - 1e-6 && r.plan_time_s < back_s - 1e-6) {
      ++stale_rows;
      const int tick = tick_after(r.plan_time_s, stale_s);
      if (!intention && first_predicted_tick == 0) first_predicted_tick = tick;
      if (tick >= kMaxTicksToSwitch) {
        EXPECT_FALSE(intention) << r.ego << " at " << r.plan_time_s << ", tick " << tick;
      }
    } else if (r.plan_time_s >= back_s - 1e-6) {
      ++back_rows;
      const int tick = tick_after(r.plan_time_s, back_s);
      // Never the plan from before the silence.
      if (intention) {
        EXPECT_GE(r.intention_time_s, back_s - 1e-6) << r.ego << " at " << r.plan_time_s;
      }
      if (intention && first_back_tick == 0) first_back_tick = tick;
      if (tick >= kMaxTicksToSwitch) {
        EXPECT_TRUE(intention) << r.ego << " at " << r.plan_time_s << ", tick " << tick;
      }
    }
  }
  std::printf(
      "silent car %s: fresh at %.1f s, stale at %.1f s (0.5 s after its last pose), fresh again at %.1f s;"
      " other CAVs predicted it from planning tick %d after it went stale (%d neighbour records while"
      " stale), took its new intention from tick %d after it returned (%d records after, %d before)\n",
      kEgo, fresh_s, stale_s, back_s, first_predicted_tick, stale_rows, first_back_tick, back_rows, before_rows);
  ASSERT_GT(before_rows, 10) << "the car was another CAV's neighbour before the outage";
  ASSERT_GT(stale_rows, 5) << "and during it";
  ASSERT_GT(back_rows, 10) << "and after it";
  EXPECT_GE(first_predicted_tick, 1);
  EXPECT_LE(first_predicted_tick, kMaxTicksToSwitch);
  EXPECT_GE(first_back_tick, 1);
  EXPECT_LE(first_back_tick, kMaxTicksToSwitch);

  // While unseen, the car's ghost carries on at its speed (the others'
  // predictions start from it); it does not stand where the stream stopped.
  const auto rows = testing::trajectory_rows(testing::read_text(dir / "vil/trajectories.csv"), kEgo);
  double s_stale = NAN, v_stale = NAN, s_before_back = NAN;
  for (const auto& r : rows) {
    if (std::isnan(s_stale) && r.time_s >= stale_s - 1e-6) s_stale = r.s_m, v_stale = r.speed_mps;
    if (r.time_s < back_s - 1e-6) s_before_back = r.s_m;
  }
  ASSERT_FALSE(std::isnan(s_stale));
  EXPECT_NEAR(s_before_back - s_stale, v_stale * (back_s - kPlanningPeriod_s - stale_s), 0.5 + 0.05 * v_stale)
      << "s " << s_stale << " -> " << s_before_back << " at " << v_stale << " m/s";
  // Not asserted: no collision. While unseen the car tracks its last plan
  // (a lane change begun in the outage included) and the others cannot
  // know; this test is about what they plan against.
  std::printf("silent car run: collisions sumo %d, geometric %d %s\n", summary["collisions"]["sumo"].get<int>(),
              summary["collisions"]["geometric"].get<int>(), summary["collisions"]["events"].dump().c_str());
}

}  // namespace
}  // namespace gnep::vil
