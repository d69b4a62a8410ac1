#pragma once
// A pose source reading a GNSS receiver through gpsd (libgps, gpsd 3.22's
// API 11): gps_open, gps_stream(WATCH_ENABLE | WATCH_JSON), then gps_waiting
// and gps_read as reports arrive. Each TPV report with a 2-D or 3-D fix and a
// time becomes a GnssFix (time, latitude, longitude, speed, track).
//
// Addresses are written "gpsd://HOST[:PORT]" (PORT defaults to gpsd's 2947).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gnep/vil/pose_measurement.h"

namespace gnep::vil {

struct GpsdAddress {
  std::string host;
  std::uint16_t port = 2947;      // gpsd's IANA-registered port
  std::string to_string() const;  // "gpsd://127.0.0.1:2947"
};

// Throws core::InputError naming `where`, the field 'address' and the text.
GpsdAddress parse_gpsd_address(const std::string& text, const std::string& where);

struct GnssFix {
  double time_s = 0.0;  // the fix's UTC time, seconds since the Unix epoch
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  std::optional<double> speed_mps;           // speed over ground
  std::optional<double> track_deg;           // course over ground, degrees clockwise from true north
  int mode = 0;                              // gpsd's MODE_2D (2) or MODE_3D (3)
  int status = 0;                            // gpsd's STATUS_* (1 GPS, 2 DGPS, 3 RTK fixed, 4 RTK float, ...)
  std::optional<double> horizontal_error_m;  // gpsd's eph, when the receiver gives one
};

// A geodetic pose: the fix's time, position, speed, and heading from the
// track (heading_from_course_deg); no acceleration (NMEA carries none).
PoseMeasurement to_pose_measurement(const GnssFix& fix);

struct GpsdCounters {
  std::uint64_t reports = 0;              // every JSON report read
  std::uint64_t tpv_reports = 0;          // TPV (time-position-velocity) reports
  std::uint64_t fixes = 0;                // TPV reports turned into a GnssFix
  std::uint64_t without_fix = 0;          // TPV with mode < 2 (no fix)
  std::uint64_t non_finite_position = 0;  // TPV with a fix mode but no finite lat/lon
  std::uint64_t without_time = 0;         // TPV with a fix but no time (gpsd sends some while it syncs)
  // TPV of an epoch already passed on that adds nothing to it (no speed or
  // track the earlier one lacked), or older than it: not passed on
  std::uint64_t repeated_time = 0;
};

enum class GpsdPollStatus : std::uint8_t {
  kOk,      // read what was pending (maybe nothing)
  kClosed,  // gpsd closed the connection or a read failed; open a new GpsdSource
};

class GpsdSource {
 public:
  // Connects and starts watching. Throws std::runtime_error naming the
  // address and libgps's reason (gps_errstr) when gpsd cannot be reached.
  explicit GpsdSource(const GpsdAddress& address);
  ~GpsdSource();  // stops watching and closes
  GpsdSource(const GpsdSource&) = delete;
  GpsdSource& operator=(const GpsdSource&) = delete;

  // Waits up to wait_s for the first report, then reads every report already
  // pending (at most max_reports) and appends the fixes to `out`. A fix is
  // passed on when its time is after the previous fix's, or when it is the
  // same epoch again with speed or track the earlier report lacked (gpsd may
  // report an epoch more than once as its sentences arrive).
  GpsdPollStatus poll(std::vector<GnssFix>& out, double wait_s = 0.0, std::size_t max_reports = 64);

  const GpsdCounters& counters() const { return counters_; }
  const GpsdAddress& address() const { return address_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GpsdAddress address_;
  GpsdCounters counters_;
};

}  // namespace gnep::vil
