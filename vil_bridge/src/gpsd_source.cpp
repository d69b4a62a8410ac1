#include "gnep/vil/gpsd_source.h"

#include <gps.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "gnep/core/input_error.h"

namespace gnep::vil {
namespace {

constexpr const char* kScheme = "gpsd://";

[[noreturn]] void bad_address(const std::string& text, const std::string& where, const std::string& why) {
  throw core::field_error(where, "address", "gpsd://HOST[:PORT] (PORT 1-65535, default 2947)",
                          "'" + text + "' (" + why + ")");
}

std::optional<double> finite(double v) {
  if (std::isfinite(v)) return v;
  return std::nullopt;
}

}  // namespace

std::string GpsdAddress::to_string() const {
  const bool ipv6 = host.find(':') != std::string::npos;
  return std::string(kScheme) + (ipv6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

GpsdAddress parse_gpsd_address(const std::string& text, const std::string& where) {
  if (text.compare(0, std::strlen(kScheme), kScheme) != 0) bad_address(text, where, "it does not start with gpsd://");
  const std::string rest = text.substr(std::strlen(kScheme));
  GpsdAddress a;
  std::string port_text;
  if (!rest.empty() && rest[0] == '[') {
    const auto close = rest.find(']');
    if (close == std::string::npos) bad_address(text, where, "no closing ']'");
    a.host = rest.substr(1, close - 1);
    const std::string after = rest.substr(close + 1);
    if (!after.empty()) {
      if (after[0] != ':') bad_address(text, where, "expected :PORT after ']'");
      port_text = after.substr(1);
      if (port_text.empty()) bad_address(text, where, "empty port");
    }
  } else {
    const auto colon = rest.find(':');
    a.host = rest.substr(0, colon);
    if (colon != std::string::npos) {
      port_text = rest.substr(colon + 1);
      if (port_text.find(':') != std::string::npos) bad_address(text, where, "IPv6 addresses go in brackets");
      if (port_text.empty()) bad_address(text, where, "empty port");
    }
  }
  if (a.host.empty()) bad_address(text, where, "no host");
  if (a.host.find_first_of("/?# ") != std::string::npos) bad_address(text, where, "not a host name");
  if (!port_text.empty()) {
    if (port_text.size() > 5 || port_text.find_first_not_of("0123456789") != std::string::npos) {
      bad_address(text, where, "the port is not a number");
    }
    const long port = std::stol(port_text);
    if (port < 1 || port > 65535) bad_address(text, where, "port out of range");
    a.port = static_cast<std::uint16_t>(port);
  }
  return a;
}

PoseMeasurement to_pose_measurement(const GnssFix& fix) {
  PoseMeasurement m;
  m.time_s = fix.time_s;
  m.frame = PositionFrame::kGeodetic;
  m.geo = {fix.lat_deg, fix.lon_deg};
  m.speed_mps = fix.speed_mps;
  if (fix.track_deg) m.heading_rad = heading_from_course_deg(*fix.track_deg);
  return m;
}

struct GpsdSource::Impl {
  gps_data_t data{};
  bool open = false;
  bool have_last = false;
  GnssFix last;
  // gps_read copies each JSON report here, which tells a TPV from the rest.
  char message[4096] = {0};
};

GpsdSource::GpsdSource(const GpsdAddress& address) : impl_(std::make_unique<Impl>()), address_(address) {
  const std::string port = std::to_string(address.port);
  if (::gps_open(address.host.c_str(), port.c_str(), &impl_->data) != 0) {
    throw std::runtime_error(address.to_string() + ": cannot connect to gpsd: " + ::gps_errstr(errno));
  }
  impl_->open = true;
  if (::gps_stream(&impl_->data, WATCH_ENABLE | WATCH_JSON, nullptr) != 0) {
    const std::string reason = ::gps_errstr(errno);
    ::gps_close(&impl_->data);
    impl_->open = false;
    throw std::runtime_error(address.to_string() + ": cannot start watching gpsd: " + reason);
  }
}

GpsdSource::~GpsdSource() {
  if (impl_ && impl_->open) {
    ::gps_stream(&impl_->data, WATCH_DISABLE, nullptr);
    ::gps_close(&impl_->data);
  }
}

GpsdPollStatus GpsdSource::poll(std::vector<GnssFix>& out, double wait_s, std::size_t max_reports) {
  Impl& g = *impl_;
  if (!g.open) return GpsdPollStatus::kClosed;
  // gps_waiting takes microseconds as an int: at most about 35 minutes.
  const int wait_us = wait_s <= 0.0 ? 0 : static_cast<int>(std::min(wait_s, 60.0) * 1e6);
  // A closed connection reads as "waiting", and gps_read then reports it.
  if (!::gps_waiting(&g.data, wait_us)) return GpsdPollStatus::kOk;
  for (std::size_t n = 0; n < max_reports; ++n) {
    if (n > 0 && !::gps_waiting(&g.data, 0)) break;
    g.data.set = 0;
    g.message[0] = '\0';
    const int r = ::gps_read(&g.data, g.message, static_cast<int>(sizeof g.message));
    if (r < 0) {
      ::gps_close(&g.data);
      g.open = false;
      return GpsdPollStatus::kClosed;
    }
    if (r == 0) break;  // a partial report: the rest comes with the next read
    ++counters_.reports;
    if (std::strstr(g.message, "\"class\":\"TPV\"") == nullptr) continue;
    ++counters_.tpv_reports;
    const gps_fix_t& f = g.data.fix;
    if (f.mode < MODE_2D) {
      ++counters_.without_fix;
      continue;
    }
    if (!std::isfinite(f.latitude) || !std::isfinite(f.longitude)) {
      ++counters_.non_finite_position;
      continue;
    }
    if (f.time.tv_sec == 0 && f.time.tv_nsec == 0) {
      ++counters_.without_time;
      continue;
    }
    GnssFix fix;
    fix.time_s = static_cast<double>(f.time.tv_sec) + 1e-9 * static_cast<double>(f.time.tv_nsec);
    fix.lat_deg = f.latitude;
    fix.lon_deg = f.longitude;
    fix.speed_mps = finite(f.speed);
    fix.track_deg = finite(f.track);
    fix.mode = f.mode;
    fix.status = f.status;
    fix.horizontal_error_m = finite(f.eph);
    if (g.have_last) {
      const bool newer = fix.time_s > g.last.time_s;
      const bool adds =
          fix.time_s == g.last.time_s && ((fix.speed_mps && !g.last.speed_mps) || (fix.track_deg && !g.last.track_deg));
      if (!newer && !adds) {
        ++counters_.repeated_time;
        continue;
      }
    }
    g.last = fix;
    g.have_last = true;
    ++counters_.fixes;
    out.push_back(fix);
  }
  return GpsdPollStatus::kOk;
}

}  // namespace gnep::vil
