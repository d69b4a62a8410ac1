#include "gnep/cosim/output/plan_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::fresh_temp_dir;
using testing::read_text;

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    std::string x;
    while (std::getline(fields, x, ',')) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

SharedIntention intention(const std::string& id, double plan_time, int poses) {
  SharedIntention i;
  i.id = id;
  i.plan_time_s = plan_time;
  i.dt_s = 0.4;
  for (int k = 0; k < poses; ++k) i.poses.push_back({100.0 + 6.5 * k + plan_time, 0.05 * k});
  return i;
}

TEST(IntentionLog, EachPlanIsRecordedOnceWithItsTimesAlongTheHorizon) {
  IntentionLog log;
  // Planning step 1; then the same intentions again (no new plan: a step of
  // the loop between planning steps); then cav1 replans, cav2 does not.
  log.record({intention("cav1", 0.0, 3), intention("cav2", 0.0, 3)});
  log.record({intention("cav1", 0.0, 3), intention("cav2", 0.0, 3)});
  log.record({intention("cav1", 0.1, 3), intention("cav2", 0.0, 3)});
  const auto dir = fresh_temp_dir("intention_log");
  log.write(dir / "intentions.csv");
  const auto rows = csv_rows(read_text(dir / "intentions.csv"));
  ASSERT_EQ(rows.size(), 1u + 3 * 3);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"plan_time_s", "vehicle", "k", "time_s", "s_m", "l_lanes"}));
  const std::vector<SharedIntention> expected = {intention("cav1", 0.0, 3), intention("cav2", 0.0, 3),
                                                 intention("cav1", 0.1, 3)};
  size_t r = 1;
  for (const SharedIntention& e : expected)
    for (int k = 0; k < 3; ++k, ++r) {
      ASSERT_EQ(rows[r].size(), 6u);
      EXPECT_DOUBLE_EQ(std::stod(rows[r][0]), e.plan_time_s);
      EXPECT_EQ(rows[r][1], e.id);
      EXPECT_EQ(std::stoi(rows[r][2]), k);
      EXPECT_NEAR(std::stod(rows[r][3]), e.plan_time_s + k * e.dt_s, 1e-9);
      EXPECT_NEAR(std::stod(rows[r][4]), e.poses[k].s_m, 1e-9 * e.poses[k].s_m);
      EXPECT_NEAR(std::stod(rows[r][5]), e.poses[k].l_lanes, 1e-12);
    }
}

TEST(CostHistory, EverySampleIsARowAndABadPathIsAnErrorNamingIt) {
  const std::vector<CostSample> costs = {{0.1, "cav1", 12.345678901}, {0.1, "cav2", 0.5}, {0.2, "cav1", 1e5 / 3}};
  const auto dir = fresh_temp_dir("cost_history");
  write_cost_history(dir / "closed_loop_cost.csv", costs);
  const auto rows = csv_rows(read_text(dir / "closed_loop_cost.csv"));
  ASSERT_EQ(rows.size(), costs.size() + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"time_s", "vehicle", "cost"}));
  for (size_t i = 0; i < costs.size(); ++i) {
    EXPECT_DOUBLE_EQ(std::stod(rows[i + 1][0]), costs[i].time_s);
    EXPECT_EQ(rows[i + 1][1], costs[i].id);
    EXPECT_LE(std::abs(std::stod(rows[i + 1][2]) - costs[i].cost), 5e-10 * costs[i].cost);  // 10 digits
  }
  try {
    write_cost_history("/nonexistent_dir_for_gnep/closed_loop_cost.csv", costs);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("closed_loop_cost.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gnep::cosim
