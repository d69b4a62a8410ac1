#include <gtest/gtest.h>

#include <algorithm>

#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/sumo_launch.h"

namespace gnep::cosim {
namespace {

TEST(SumoLaunch, ParsesHostAndPort) {
  const SumoEndpoint e = parse_traci_endpoint("localhost:8813");
  EXPECT_EQ(e.mode, SumoMode::kJoin);
  EXPECT_EQ(e.host, "localhost");
  EXPECT_EQ(e.port, 8813);
}

TEST(SumoLaunch, RejectsMalformedEndpoints) {
  for (const char* bad : {"localhost", ":8813", "host:", "host:0", "host:70000", "host:12ab"}) {
    EXPECT_THROW(parse_traci_endpoint(bad), core::InputError) << bad;
  }
}

TEST(SumoLaunch, ArgsCarryTheSeedAndTheCollisionSettings) {
  Scenario s;
  s.net_file = "net.xml";
  const SumoArgs args = sumo_args(s, 7, "log.txt");
  auto value_of = [&](const std::string& option) {
    auto it = std::find(args.begin(), args.end(), option);
    return it == args.end() || it + 1 == args.end() ? std::string() : *(it + 1);
  };
  EXPECT_EQ(value_of("--seed"), "7");
  EXPECT_EQ(value_of("--net-file"), "net.xml");
  EXPECT_EQ(value_of("--collision.action"), "warn");
  EXPECT_EQ(value_of("--time-to-teleport"), "-1");
}

}  // namespace
}  // namespace gnep::cosim
