// The TraCI path: gnep-cosim joins a SUMO started as its own process with a
// remote port, as another TraCI client would find it.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::data_dir;
using testing::fresh_temp_dir;
using testing::read_text;
using testing::run_process;

// A port the kernel just handed out and released: free unless another process
// grabs it in the next moment.
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

TEST(TraciJoin, RunsTheScenarioInASharedSumo) {
  const auto dir = fresh_temp_dir("traci_join");
  const int port = free_port();
  const std::string sumo = std::string(SUMO_BINARY) + " --net-file " + (data_dir() / "two_lane/two_lane.net.xml").string() +
                           " --additional-files " + (data_dir() / "two_lane/vtypes.add.xml").string() +
                           " --remote-port " + std::to_string(port) + " --num-clients 1 --no-step-log true" +
                           " --collision.action warn --collision.mingap-factor 0 --time-to-teleport -1";
  std::thread server([&] { run_process(sumo, dir); });
  const auto out = dir / "out";
  const auto r = run_process(std::string(GNEP_COSIM_BINARY) + " run --quiet --traci 127.0.0.1:" + std::to_string(port) +
                                 " --out " + out.string(),
                             std::filesystem::create_directories(dir / "client") ? dir / "client" : dir / "client");
  server.join();
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["sumo"]["backend"], "traci");
  EXPECT_TRUE(s["vehicles"]["cav1"]["reached_end"].get<bool>());
  EXPECT_EQ(s["collisions"]["sumo"], 0);
}

}  // namespace
}  // namespace gnep::cosim
