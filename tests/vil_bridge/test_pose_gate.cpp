#include "gnep/vil/pose_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gnep/core/input_error.h"

namespace gnep::vil {
namespace {

PoseMeasurement at(double t, double x, double y = -4.8) {
  PoseMeasurement p;
  p.time_s = t;
  p.frame = PositionFrame::kNet;
  p.net = {x, y};
  p.speed_mps = 17.0;
  return p;
}

TEST(PoseGate, ReasonsHaveTheirSummaryNames) {
  EXPECT_STREQ(to_string(PoseDropReason::kInvalidValue), "invalid_value");
  EXPECT_STREQ(to_string(PoseDropReason::kNoFix), "no_fix");
  EXPECT_STREQ(to_string(PoseDropReason::kOffRoad), "off_road");
  EXPECT_STREQ(to_string(PoseDropReason::kImplausibleJump), "implausible_jump");
}

TEST(PoseGate, NanIsAnInvalidValueEvenAsTheFirstPose) {
  PoseGate gate;
  PoseMeasurement p = at(1000.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(gate.check(p), PoseDropReason::kInvalidValue);
  p = at(1000.0, 20.0);
  p.heading_rad = std::numeric_limits<double>::infinity();
  EXPECT_EQ(gate.check(p), PoseDropReason::kInvalidValue);
}

TEST(PoseGate, AJumpBeyondTheSpeedLimitIsDroppedAndTheNextPlausiblePosePasses) {
  PoseGate gate;  // 17 m/s * 1.25 + 3 m slack
  gate.accept(at(1000.0, 20.0));
  // 0.1 s later: up to 2.125 + 3 m is fine ...
  EXPECT_FALSE(gate.check(at(1000.1, 25.0)));
  // ... 60 m is a teleport, and so is 6 m sideways.
  EXPECT_EQ(gate.check(at(1000.1, 80.0)), PoseDropReason::kImplausibleJump);
  EXPECT_EQ(gate.check(at(1000.1, 20.0, 1.2)), PoseDropReason::kImplausibleJump);
  // Distance is measured from the last accepted pose, so 2 s on 40 m is fine.
  EXPECT_FALSE(gate.check(at(1002.0, 60.0)));
  // After a reset any valid pose anchors the gate again.
  gate.reset();
  EXPECT_FALSE(gate.check(at(1000.1, 500.0)));
}

TEST(PoseGate, BadOptionsAreNamed) {
  PoseGateOptions o;
  o.speed_margin_factor = 0.5;
  try {
    PoseGate{o};
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("speed_margin_factor"), std::string::npos);
  }
  o = {};
  o.speed_limit_mps = std::nan("");
  EXPECT_THROW(o.validate(), core::InputError);
}

}  // namespace
}  // namespace gnep::vil
