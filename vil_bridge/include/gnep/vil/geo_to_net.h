#pragma once
// Frame conversion: geodetic (WGS84) poses -> the SUMO net's x/y.
//
// The net's projection is SUMO's business (the <location> element of the
// .net.xml: projParameter and netOffset; for sumo_nets/two_lane it is UTM
// zone 17). cosim implements GeoToNet with SumoConnection::geo_to_xy
// (Simulation::convertGeo), e.g.
//
//   class SumoGeoToNet : public vil::GeoToNet {
//     core::PointXY to_net(const vil::GeoPoint& p) override {
//       return sumo_.geo_to_xy(p.lon_deg, p.lat_deg);  // note: lon first
//     }
//   };
//
// Poses that arrive in the net frame (PositionFrame::kNet) need no conversion:
// x/y are the net's, heading is radians counter-clockwise from +x.
#include "gnep/core/point_xy.h"
#include "gnep/vil/pose_measurement.h"

namespace gnep::vil {

class GeoToNet {
 public:
  virtual ~GeoToNet() = default;
  // The net x/y (m) of a WGS84 point. May throw (e.g. the net has no
  // projection); to_net_frame passes that on.
  virtual core::PointXY to_net(const GeoPoint& point) = 0;
};

// A pose in the net frame. Net-frame poses come back unchanged. For geodetic
// ones the position goes through `geo`, and the heading (counter-clockwise
// from east) is turned into the net's by converting a second point 1 m ahead
// along it: that carries the projection's grid convergence (up to a few
// degrees in UTM away from the central meridian) and any rotation of the net.
// Speed and acceleration are unchanged (the projection's scale error, below
// 1e-3 in UTM, is well under their noise).
PoseMeasurement to_net_frame(const PoseMeasurement& pose, GeoToNet& geo);

// An equirectangular map about an origin: x east, y north, scaled by the
// WGS84 radii of curvature at the origin's latitude. Within 1 km of the origin
// it differs from a true local tangent plane by less than 0.1 m. For tests
// and the car emulator, which have no SUMO; the bridge uses the net's own
// projection through cosim.
class LocalTangentPlane final : public GeoToNet {
 public:
  // `origin` maps to `origin_net`.
  LocalTangentPlane(GeoPoint origin, core::PointXY origin_net = {});

  core::PointXY to_net(const GeoPoint& point) override;
  GeoPoint to_geo(core::PointXY net) const;  // the exact inverse of to_net

  double metres_per_deg_lat() const { return m_per_deg_lat_; }
  double metres_per_deg_lon() const { return m_per_deg_lon_; }

 private:
  GeoPoint origin_;
  core::PointXY origin_net_;
  double m_per_deg_lat_;
  double m_per_deg_lon_;
};

}  // namespace gnep::vil
