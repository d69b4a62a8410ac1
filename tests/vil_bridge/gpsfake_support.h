#pragma once
// gpsfake (gpsd-clients) for tests: NMEA sentences with checksums, a free
// loopback port, and gpsfake (with the gpsd it starts) in a process group of
// its own that is always ended and reaped.
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "gnep/test_support/wait.h"

namespace gnep::vil::testing {

using namespace std::chrono_literals;

inline std::string with_checksum(const std::string& body) {
  unsigned char sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", sum);
  return "$" + body + tail;
}

// ddmm.mmmmmm / dddmm.mmmmmm and the hemisphere letter.
inline std::string nmea_angle(double deg, bool latitude) {
  const double a = std::abs(deg);
  const int whole = static_cast<int>(a);
  const double minutes = (a - whole) * 60.0;
  char text[32];
  std::snprintf(text, sizeof text, latitude ? "%02d%09.6f,%c" : "%03d%09.6f,%c", whole, minutes,
                latitude ? (deg >= 0 ? 'N' : 'S') : (deg >= 0 ? 'E' : 'W'));
  return text;
}

// An NMEA hhmmss.ss time of day at Unix time t, and its ddmmyy date in
// *date.
inline std::string nmea_time(double t, std::string* date) {
  const std::time_t whole = static_cast<std::time_t>(std::floor(t));
  std::tm utc{};
  gmtime_r(&whole, &utc);
  char hms[32], dmy[16];
  std::snprintf(hms, sizeof hms, "%02d%02d%05.2f", utc.tm_hour % 100, utc.tm_min % 100,
                std::fmod(utc.tm_sec + (t - whole), 100.0));
  std::snprintf(dmy, sizeof dmy, "%02d%02d%02d", utc.tm_mday % 100, (utc.tm_mon + 1) % 100, utc.tm_year % 100);
  *date = dmy;
  return hms;
}

// A free loopback TCP port (free when this returns; gpsd binds it next).
inline std::uint16_t free_tcp_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t length = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length) != 0) {
    if (fd >= 0) ::close(fd);
    return 0;
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

// n loopback TCP ports, distinct (all bound at once, then all freed), for n
// gpsd instances started side by side; empty if the system gave none.
inline std::vector<std::uint16_t> free_tcp_ports(std::size_t n) {
  std::vector<int> fds;
  std::vector<std::uint16_t> ports;
  for (std::size_t i = 0; i < n; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) break;
    fds.push_back(fd);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof a;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length) != 0)
      break;
    ports.push_back(ntohs(a.sin_port));
  }
  for (int fd : fds) ::close(fd);
  if (ports.size() != n) ports.clear();
  return ports;
}

// Whether something listens on a loopback TCP port (gpsd, once it is up).
inline bool tcp_port_open(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  const bool open = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return open;
}

// gpsfake in its own process group, so that gpsd (its child) goes with it.
// The destructor always ends both: SIGTERM to the group, SIGKILL after 3 s,
// and reaps them. This process is made a child subreaper, so that gpsd, should
// gpsfake die first, is reparented here and reaped too (not left a zombie).
class Gpsfake {
 public:
  Gpsfake(std::uint16_t port, const std::filesystem::path& log, const std::filesystem::path& output,
          double cycle_s = 0.1) {
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
    // Everything the child needs is made before the fork: the test may start
    // several at once from threads, and between fork and exec a child of a
    // threaded process should call nothing that allocates.
    const std::string port_text = std::to_string(port);
    const std::string cycle_text = std::to_string(cycle_s);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      const int out = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out >= 0) {
        ::dup2(out, 1);
        ::dup2(out, 2);
      }
      // -1: feed the log once; -q: quiet; -c: seconds between sentences; -P: port.
      ::execl(GPSFAKE_BINARY, GPSFAKE_BINARY, "-1", "-q", "-c", cycle_text.c_str(), "-P", port_text.c_str(),
              log.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    if (pid_ > 0) ::setpgid(pid_, pid_);  // also from here, whichever runs first
  }
  ~Gpsfake() { stop(); }
  bool started() const { return pid_ > 0; }
  bool running() {
    if (pid_ <= 0) return false;
    int status;
    return ::waitpid(pid_, &status, WNOHANG) == 0;
  }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(-pid_, SIGTERM);
    // Reap the whole group (gpsfake, and gpsd once reparented here), one
    // child per look, until nothing of it is left; after 3 s, no more asking.
    const auto group_gone = [this] {
      int status;
      return ::waitpid(-pid_, &status, WNOHANG) < 0 && errno == ECHILD;
    };
    if (!test_support::wait_until(group_gone, 3.0, 0.05)) {
      ::kill(-pid_, SIGKILL);
      test_support::wait_until(group_gone, 2.0, 0.05);
    }
    ::kill(-pid_, SIGKILL);
    while (::waitpid(-pid_, nullptr, WNOHANG) > 0) {
    }
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace gnep::vil::testing
