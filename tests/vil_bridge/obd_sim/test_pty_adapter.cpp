#include "gnep/vil/obd_sim/pty_adapter.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <thread>

#include <gtest/gtest.h>

#include <chrono>

#include "../obd/obd_test_support.h"

namespace gnep::vil::obd_sim {
namespace {

// Sends one command line, returns what comes back up to the prompt.
std::string ask(int fd, const std::string& command) {
  const std::string line = command + "\r";
  EXPECT_EQ(::write(fd, line.data(), line.size()), static_cast<ssize_t>(line.size()));
  std::string got;
  while (got.find('>') == std::string::npos) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 2000) <= 0) break;
    char buf[128];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  return got;
}

TEST(PtyAdapter, ServesTheEmulatorBehindALinkAndAdvancesTheClock) {
  obd::test::TempDir dir;
  auto clock = std::make_shared<ManualClock>(10.0);
  Elm327Emulator em(full_profile(), [](double t) {
    EngineState e;
    e.speed_kmh = t;  // the request time shows in the reply
    return e;
  });
  PtyAdapter adapter(em, PtyAdapterOptions{dir.path() + "/tty", clock, 0.5});
  std::string error;
  ASSERT_TRUE(adapter.plug(&error)) << error;
  struct stat st {};
  ASSERT_EQ(::lstat(adapter.link_path().c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  const int fd = ::open(adapter.link_path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  EXPECT_EQ(ask(fd, "ATE0"), "ATE0\rOK\r\r>");
  EXPECT_EQ(ask(fd, "0100").substr(0, 13), "SEARCHING...\r");
  EXPECT_EQ(ask(fd, "010D"), "41 0D 0C \r\r>");  // third command: t = 10 + 3 * 0.5 = 11.5 -> 12 km/h
  EXPECT_DOUBLE_EQ(clock->now(), 11.5);
  // Unplugged: the open descriptor hangs up, the name is gone.
  adapter.unplug();
  EXPECT_FALSE(adapter.plugged());
  char c;
  EXPECT_LE(::read(fd, &c, 1), 0);
  EXPECT_NE(::lstat(adapter.link_path().c_str(), &st), 0);
  ::close(fd);
  // Plugged in again: a new pty behind the same name, at power-on settings.
  ASSERT_TRUE(adapter.plug(&error)) << error;
  const int fd2 = ::open(adapter.link_path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd2, 0);
  EXPECT_EQ(ask(fd2, "ATI"), "ATI\rELM327 v1.5\r\r>");  // echo is on again
  ::close(fd2);
}

// Each command takes the adapter's reply time plus its bytes and the reply's
// on the serial line (10 bits a byte).
TEST(PtyAdapter, TheSerialLineTakesItsTimePerByte) {
  obd::test::TempDir dir;
  auto clock = std::make_shared<ManualClock>(0.0);
  Elm327Emulator em(full_profile(), [](double) { return EngineState{}; });
  PtyAdapter adapter(em, PtyAdapterOptions{dir.path() + "/tty", clock, 0.05, 10000.0});
  std::string error;
  ASSERT_TRUE(adapter.plug(&error)) << error;
  const int fd = ::open(adapter.link_path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  const std::string reply = ask(fd, "ATE0");  // "ATE0\rOK\r\r>": 11 bytes; the command 5
  EXPECT_EQ(reply, "ATE0\rOK\r\r>");
  EXPECT_NEAR(clock->now(), 0.05 + (5 + 10) * 10 / 10000.0, 1e-12);
  ::close(fd);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A stalled link: the reply comes late, and a command sent meanwhile is
// answered after it. An outage: what is sent meanwhile is lost.
TEST(PtyAdapter, LateRepliesHoldWhatFollowsAndOutagesLoseIt) {
  obd::test::TempDir dir;
  Elm327Emulator em(full_profile(), [](double) { return EngineState{}; });
  PtyAdapter adapter(em, PtyAdapterOptions{dir.path() + "/tty", nullptr, 0.0});
  std::string error;
  ASSERT_TRUE(adapter.plug(&error)) << error;
  const int fd = ::open(adapter.link_path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  ask(fd, "ATE0");
  ask(fd, "0100");
  em.inject(Fault::kLateReply, 0.3);
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::write(fd, "010D\r\r", 6), 6);  // the request and a bare CR behind it
  std::string got;
  while (std::count(got.begin(), got.end(), '>') < 2) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 2000) <= 0) break;
    char buf[128];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    if (got.empty()) {
      EXPECT_GE(seconds_since(t0), 0.3);
    }
    got.append(buf, static_cast<std::size_t>(n));
  }
  EXPECT_EQ(got, "41 0D 00 \r\r>41 0D 00 \r\r>");  // the late reply, then the repeat
  em.inject(Fault::kOutage, 0.3);
  t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::write(fd, "010D\r", 5), 5);
  // The second request 0.1 s into the 0.3 s outage: the timing is the
  // behaviour under test.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(::write(fd, "010C\r", 5), 5);  // lost
  pollfd p{fd, POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 400), 0) << "nothing comes back";
  EXPECT_EQ(ask(fd, "0104"), "41 04 00 \r\r>");
  const auto commands = em.commands();
  EXPECT_EQ(std::count(commands.begin(), commands.end(), "010C"), 0);
  ::close(fd);
}

}  // namespace
}  // namespace gnep::vil::obd_sim
