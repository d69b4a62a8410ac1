#pragma once
// One localisation sample of the real car, as a pose source delivers it: a
// position in one of two frames, and optionally heading, speed and
// acceleration.
//
// Frames:
//  - Geodetic: WGS84 latitude/longitude in degrees. Heading is measured in
//    the local east-north plane: radians counter-clockwise from east (so
//    0 = east, pi/2 = north). A GNSS course over ground (degrees clockwise
//    from true north) converts with heading_from_course_deg().
//  - Net: the SUMO net's x/y in metres (the frame of the .net.xml, after its
//    netOffset; what SUMO's Vehicle::moveToXY takes). Heading is radians
//    counter-clockwise from +x, the convention of cosim::RoadFrame.
// Speed is the signed speed along the heading (m/s, negative when reversing);
// acceleration is the longitudinal acceleration along the heading (m/s^2).
// The position is that of the car's reference point as the source reports
// it; which point of the car that is (antenna, rear axle, front bumper) is
// the integration's business (SUMO places vehicles by their front bumper).
#include <cstdint>
#include <optional>
#include <string>

#include "gnep/core/point_xy.h"

namespace gnep::vil {

enum class PositionFrame : std::uint8_t {
  kGeodetic = 0,
  kNet = 1,
};

struct GeoPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

struct PoseMeasurement {
  // When the car was at this pose: seconds since the Unix epoch, on the
  // sender's clock (the time of the GNSS/INS solution, not of sending).
  double time_s = 0.0;
  PositionFrame frame = PositionFrame::kNet;
  GeoPoint geo;       // meaningful when frame == Geodetic
  core::PointXY net;  // meaningful when frame == Net
  std::optional<double> heading_rad;
  std::optional<double> speed_mps;
  std::optional<double> accel_mps2;
};

// Plausibility bounds that every received or sent pose must satisfy; values
// beyond them mean a broken sender, not a car.
// |x|, |y| in a net: UTM northings reach 1e7 m, and a net built without a
// netOffset keeps them.
inline constexpr double kMaxAbsNetCoordinate_m = 1e7;
// 100 m/s = 360 km/h, beyond any road vehicle in a ViL test.
inline constexpr double kMaxAbsSpeed_mps = 100.0;
// 50 m/s^2 (about 5 g) is beyond the tyre-road friction limit of any car
// (about 1 g); a measurement above it is a sensor or sender fault.
inline constexpr double kMaxAbsAccel_mps2 = 50.0;
// Headings are accepted in [-2 pi, 2 pi], so both (-pi, pi] and [0, 2 pi)
// senders are fine.
inline constexpr double kMaxAbsHeading_rad = 6.283185307179586;

// Empty when every field is finite and within the bounds above (latitude in
// [-90, 90], longitude in [-180, 180], time positive); otherwise what is wrong,
// e.g. "speed_mps = nan: expected a finite value in [-100, 100]".
std::string pose_problem(const PoseMeasurement& pose);

// GNSS course over ground (degrees clockwise from true north) <-> heading in
// the east-north plane (radians counter-clockwise from east), in (-pi, pi].
double heading_from_course_deg(double course_deg);
double course_deg_from_heading(double heading_rad);

}  // namespace gnep::vil
