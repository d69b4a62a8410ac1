// The scenario's traffic section: what it reads, the errors it gives, its
// round trip, and the SUMO route file it becomes.
#include "gnep/cosim/loop/scenario_traffic.h"

#include <gtest/gtest.h>

#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/scenario.h"
#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::data_dir;
using testing::fresh_temp_dir;
using testing::write_text;

std::string with_traffic(const std::string& traffic) {
  return "net_file: " + (data_dir() / "two_lane/two_lane.net.xml").string() + "\n" + "additional_files: [" +
         (data_dir() / "two_lane/vtypes.add.xml").string() + "]\n" + traffic;
}

Scenario load(const std::string& yaml, const std::string& name) {
  const auto dir = fresh_temp_dir("traffic_" + name);
  write_text(dir / "s.yaml", yaml);
  return load_scenario(dir / "s.yaml");
}

std::string error_of(const std::string& yaml, const std::string& name) {
  try {
    load(yaml, name);
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return "";
}

const std::string kTwoFlows =
    "traffic:\n"
    "  warmup_s: 90\n"
    "  flows:\n"
    "    - {lane: 0, vehicles_per_hour: 700, speed_factor: 0.9, speed_dev: 0.05}\n"
    "    - {lane: 1, period_s: 7.2, car_following: idm, depart_speed: 12.5}\n";

TEST(ScenarioTraffic, NoSectionMeansNoTrafficAndTheImpedingVehicle) {
  const Scenario s = load(with_traffic(""), "none");
  EXPECT_FALSE(s.traffic.enabled());
  EXPECT_TRUE(s.impeding.enabled);
  EXPECT_EQ(scenario_to_yaml(s).find("traffic:"), std::string::npos);
}

TEST(ScenarioTraffic, ReadsEveryFieldOfEachFlow) {
  const Scenario s = load(with_traffic(kTwoFlows + "impeding_vehicle: {enabled: false}\n"), "read");
  ASSERT_EQ(s.traffic.flows.size(), 2u);
  EXPECT_DOUBLE_EQ(s.traffic.warmup_s, 90.0);
  const TrafficFlowSpec& a = s.traffic.flows[0];
  EXPECT_EQ(a.lane, 0);
  EXPECT_DOUBLE_EQ(a.vehicles_per_hour, 700.0);
  EXPECT_DOUBLE_EQ(a.speed_factor, 0.9);
  EXPECT_DOUBLE_EQ(a.speed_dev, 0.05);
  EXPECT_EQ(a.depart_speed, "desired");
  EXPECT_EQ(a.car_following, CarFollowingModel::kKrauss);
  const TrafficFlowSpec& b = s.traffic.flows[1];
  EXPECT_EQ(b.lane, 1);
  EXPECT_DOUBLE_EQ(b.vehicles_per_hour, 500.0);  // a period of 7.2 s
  EXPECT_EQ(b.car_following, CarFollowingModel::kIdm);
  EXPECT_EQ(b.depart_speed, "12.5");
  EXPECT_FALSE(s.impeding.enabled);
}

TEST(ScenarioTraffic, RoundTripKeepsTheSection) {
  const Scenario s = load(with_traffic(kTwoFlows + "impeding_vehicle: {enabled: false}\n"), "roundtrip");
  const Scenario back = load(scenario_to_yaml(s), "roundtrip_back");
  EXPECT_EQ(scenario_to_yaml(back), scenario_to_yaml(s));
  EXPECT_EQ(back.traffic.flows.size(), 2u);
  EXPECT_FALSE(back.impeding.enabled);
}

TEST(ScenarioTraffic, BadValuesNameTheField) {
  struct Case {
    std::string traffic;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"traffic: {flows: [{lane: 2}]}\n", "traffic.flows[0].lane"},
      {"traffic: {flows: [{vehicles_per_hour: 0}]}\n", "traffic.flows[0].vehicles_per_hour"},
      {"traffic: {flows: [{period_s: -1}]}\n", "traffic.flows[0].period_s"},
      {"traffic: {flows: [{vehicles_per_hour: 600, period_s: 6}]}\n", "traffic.flows[0]"},
      {"traffic: {flows: [{speed_factor: 3}]}\n", "traffic.flows[0].speed_factor"},
      {"traffic: {flows: [{speed_dev: -0.1}]}\n", "traffic.flows[0].speed_dev"},
      {"traffic: {flows: [{depart_speed: fast}]}\n", "traffic.flows[0].depart_speed"},
      {"traffic: {flows: [{car_following: wiedemann}]}\n", "traffic.flows[0].car_following"},
      {"traffic: {flows: [{lane: 0}, {lane: 0}]}\n", "traffic.flows[1].lane"},
      {"traffic: {flows: []}\n", "traffic.flows"},
      {"traffic: {flows: [{lane: 0}], warmup_s: 1e9}\n", "traffic.warmup_s"},
      {"traffic: {flows: [{lane: 0, color: red}]}\n", "traffic.flows[0].color"},
      {"impeding_vehicle: {enabled: maybe}\n", "impeding_vehicle.enabled"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(with_traffic(c.traffic), "bad");
    EXPECT_NE(message.find(c.field), std::string::npos) << c.traffic << " -> " << message;
  }
}

const std::string kMixed =
    "traffic:\n"
    "  flows: [{lane: 0}, {lane: 1}]\n"
    "  mixed_insertion:\n"
    "    cavs: 32\n"
    "    cav_penetration: 0.8\n"
    "    spacing_m: 12\n"
    "    speed_mps: 10\n"
    "    cav_speed: {mean_mps: 13, dev_mps: 1.5, min_mps: 10, max_mps: 16}\n";

TEST(ScenarioTraffic, ReadsTheMixedInsertionAndKeepsItInTheRoundTrip) {
  const Scenario s = load(with_traffic(kMixed), "mixed");
  const MixedInsertionSpec& m = s.traffic.mixed_insertion;
  EXPECT_TRUE(m.enabled());
  EXPECT_EQ(m.cavs, 32);
  EXPECT_DOUBLE_EQ(m.cav_penetration, 0.8);
  EXPECT_DOUBLE_EQ(m.spacing_m, 12.0);
  EXPECT_DOUBLE_EQ(m.speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(m.cav_speed.mean_mps, 13.0);
  EXPECT_DOUBLE_EQ(m.cav_speed.dev_mps, 1.5);
  EXPECT_DOUBLE_EQ(m.cav_speed.min_mps, 10.0);
  EXPECT_DOUBLE_EQ(m.cav_speed.max_mps, 16.0);
  const Scenario back = load(scenario_to_yaml(s), "mixed_back");
  EXPECT_EQ(scenario_to_yaml(back), scenario_to_yaml(s));
  EXPECT_EQ(back.traffic.mixed_insertion.cavs, 32);
}

TEST(ScenarioTraffic, VehiclesFixTheSlotsAndAllowNoCavs) {
  const std::string flows = "traffic:\n  flows: [{lane: 0}]\n  mixed_insertion: ";
  const MixedInsertionSpec none =
      load(with_traffic(flows + "{vehicles: 20, cavs: 0}\n"), "none").traffic.mixed_insertion;
  EXPECT_TRUE(none.enabled());
  EXPECT_EQ(none.cavs, 0);
  EXPECT_EQ(none.vehicles, 20);
  EXPECT_DOUBLE_EQ(none.cav_penetration, 0.0);
  // A share of the slots: round(0.3 x 20) = 6 CAVs, and the share they are.
  const Scenario shared = load(with_traffic(flows + "{vehicles: 20, cav_penetration: 0.33}\n"), "shared");
  EXPECT_EQ(shared.traffic.mixed_insertion.cavs, 7);  // 6.6 rounds to 7
  EXPECT_DOUBLE_EQ(shared.traffic.mixed_insertion.cav_penetration, 0.35);
  const Scenario back = load(scenario_to_yaml(shared), "shared_back");
  EXPECT_EQ(scenario_to_yaml(back), scenario_to_yaml(shared));
  EXPECT_EQ(back.traffic.mixed_insertion.vehicles, 20);
  EXPECT_EQ(back.traffic.mixed_insertion.cavs, 7);
}

TEST(ScenarioTraffic, MixedInsertionBadValuesNameTheField) {
  const std::string flows = "traffic:\n  flows: [{lane: 0}]\n  mixed_insertion: ";
  struct Case {
    std::string traffic;
    std::string field;
  };
  const std::vector<Case> cases = {
      {flows + "{cavs: 33}\n", "traffic.mixed_insertion.cavs"},
      {flows + "{cavs: 0}\n", "traffic.mixed_insertion.cavs"},
      {flows + "{cav_penetration: 0.5}\n", "traffic.mixed_insertion.cavs"},
      {flows + "{cavs: 4, cav_penetration: 0}\n", "traffic.mixed_insertion.cav_penetration"},
      {flows + "{cavs: 4, cav_penetration: 1.5}\n", "traffic.mixed_insertion.cav_penetration"},
      {flows + "{cavs: 4, spacing_m: 1}\n", "traffic.mixed_insertion.spacing_m"},
      {flows + "{cavs: 4, cav_speed: {min_mps: 15, max_mps: 10}}\n", "traffic.mixed_insertion.cav_speed"},
      {flows + "{cavs: 4, cav_speed: {mean_mps: 0}}\n", "traffic.mixed_insertion.cav_speed.mean_mps"},
      {"traffic:\n  mixed_insertion: {cavs: 4}\n", "traffic.flows"},
      {flows + "{vehicles: 0}\n", "traffic.mixed_insertion.vehicles"},
      {flows + "{vehicles: 8, cavs: 9}\n", "traffic.mixed_insertion.cavs"},
      {flows + "{vehicles: 64, cav_penetration: 0.75}\n", "traffic.mixed_insertion.cav_penetration"},  // 48 CAVs
      {flows + "{vehicles: 8, cavs: 2, cav_penetration: 0.25}\n", "traffic.mixed_insertion"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(with_traffic(c.traffic), "bad_mixed");
    EXPECT_NE(message.find(c.field), std::string::npos) << c.traffic << " -> " << message;
  }
}

TEST(ScenarioTraffic, UpTo32SpeedPreferences) {
  std::string list = "speed_preferences_mps: [";
  for (int i = 0; i < 32; ++i) list += (i ? ", " : "") + std::to_string(8 + i % 9);
  EXPECT_EQ(load(with_traffic(list + "]\n"), "prefs32").speed_preferences_mps.size(), 32u);
  const std::string message = error_of(with_traffic(list + ", 10]\n"), "prefs33");
  EXPECT_NE(message.find("1 to 32 speeds"), std::string::npos) << message;
}

TEST(ScenarioTraffic, RouteFileHasATypeAndAFlowPerLane) {
  const Scenario s = load(with_traffic(kTwoFlows), "routes");
  const std::string xml = traffic_routes_xml(s.traffic, "road", 400.0);
  EXPECT_NE(xml.find("<vType id=\"human0\""), std::string::npos);
  EXPECT_NE(xml.find("carFollowModel=\"Krauss\" speedFactor=\"0.9\" speedDev=\"0.05\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("carFollowModel=\"IDM\""), std::string::npos);
  EXPECT_NE(xml.find("laneChangeModel=\"LC2013\""), std::string::npos);
  EXPECT_NE(xml.find("<flow id=\"flow0\" type=\"human0\" route=\"traffic_route\" begin=\"0\" end=\"400\" "
                     "vehsPerHour=\"700\" departLane=\"0\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("vehsPerHour=\"500\" departLane=\"1\" departPos=\"base\" departSpeed=\"12.5\""), std::string::npos)
      << xml;
}

}  // namespace
}  // namespace gnep::cosim
