// `gnep-cosim vil --obd` as a user meets it, without a car: an
// adapter that is not there is counted and never ends the run, and bad
// --obd / --obd-log options are one line and exit code 2. (With the car
// emulator's adapter: tests/vil_bridge/test_vil_loop.cpp.)
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "gnep/vil/udp_endpoint.h"
#include "vil_test_support.h"

namespace gnep::vil {
namespace {

// --obd with no adapter there: the run goes on and ends as
// without it, and vil.obd says what happened: no readings, the failed opens
// counted, no fuel invented.
TEST(BridgeSession, AnAbsentObdAdapterIsCountedAndNeverEndsTheRun) {
  const auto dir = testing::fresh_temp_dir("bridge_obd_absent");
  std::ofstream(dir / "vil.key") << testing::kTestKeyHex << "\n";
  std::uint16_t port = 0;
  {
    UdpReceiver probe(parse_udp_address("udp://127.0.0.1:0", "test", true));
    port = probe.port();
  }
  const std::string command =
      std::string(GNEP_COSIM_BINARY) + " vil --quiet --max-time 2 --source udp://127.0.0.1:" + std::to_string(port) +
      " --key-file " + (dir / "vil.key").string() + " --obd " + (dir / "ttyOBD").string() + " --obd-log " +
      (dir / "obd.csv").string() + " --out " + (dir / "out").string() + " >" + (dir / "vil.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << testing::read_text(dir / "vil.log");
  EXPECT_TRUE(testing::contains(testing::read_text(dir / "vil.log"), "gave no full round of readings"));
  const auto s = nlohmann::json::parse(testing::read_text(dir / "out/summary.json"));
  const auto& obd = s["vil"]["obd"];
  EXPECT_EQ(obd["status"], "NoData") << obd;
  EXPECT_EQ(obd["fuel_g"].get<double>(), 0.0) << obd;
  EXPECT_EQ(obd["readings"].get<int>(), 0) << obd;
  EXPECT_GE(obd["events"].value("OpenFailed", 0), 2) << obd;
  EXPECT_TRUE(testing::contains(obd.value("last_open_error", ""), "No such file or directory")) << obd;
  EXPECT_EQ(obd["stretch"]["ends"], "the run ended before the ego reached its end") << obd;
  EXPECT_NEAR(obd["stretch"]["stop_s"].get<double>() - obd["stretch"]["start_s"].get<double>(),
              s["sim_time_s"].get<double>(), 1e-6);
  EXPECT_EQ(testing::read_text(dir / "obd.csv"), "time_s,pid,value\n");
}

TEST(BridgeSession, BadObdOptionsAreOneLineAndExitCode2) {
  const auto dir = testing::fresh_temp_dir("bridge_obd_options");
  const std::pair<std::string, std::string> cases[] = {
      {"--obd /dev/ttyUSB0:1234",
       "gnep-cosim: command line: field '--obd': baud rate '1234' is not one of 9600, 19200, 38400, 57600, 115200, "
       "230400, 460800, 500000, got '/dev/ttyUSB0:1234'\n"},
      {"--obd :38400",
       "gnep-cosim: command line: field '--obd': no device path (expected PATH or PATH:BAUD, e.g. "
       "/dev/ttyUSB0:38400), got ':38400'\n"},
      {"--obd-log x.csv", "gnep-cosim: command line: field '--obd-log': needs --obd DEV[:BAUD] (the adapter to log)\n"},
  };
  for (const auto& [options, message] : cases) {
    const int status =
        std::system((std::string(GNEP_COSIM_BINARY) + " vil --source udp://127.0.0.1:1 --out " +
                     (dir / "out").string() + " " + options + " >" + (dir / "err.log").string() + " 2>&1")
                        .c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2) << options;
    EXPECT_EQ(testing::read_text(dir / "err.log"), message) << options;
  }
}

}  // namespace
}  // namespace gnep::vil
