#include "gnep/cosim/metrics/geometric_collision.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

TEST(GeometricCollision, GapIsCentreDistanceMinusHalfLengths) {
  const Footprint a{0.0, 0.0, 5.0, 1.8}, b{12.0, 0.0, 5.0, 1.8};
  EXPECT_DOUBLE_EQ(bumper_gap_m(a, b), 7.0);
  EXPECT_DOUBLE_EQ(bumper_gap_m(b, a), 7.0);
}

TEST(GeometricCollision, SameLaneOverlapIsACollision) {
  const Footprint a{0.0, 0.0, 5.0, 1.8}, b{4.0, 0.3, 5.0, 1.8};
  EXPECT_TRUE(rectangles_overlap(a, b));
}

TEST(GeometricCollision, NeighbourLaneAlongsideIsNoCollision) {
  // 3.2 m apart laterally, 1.8 m wide: no lateral overlap.
  const Footprint a{0.0, 0.0, 5.0, 1.8}, b{1.0, 3.2, 5.0, 1.8};
  EXPECT_FALSE(laterally_overlapping(a, b));
  EXPECT_FALSE(rectangles_overlap(a, b));
}

TEST(GeometricCollision, HalfWayLaneChangeOverlapsBothLanes) {
  const Footprint changing{0.0, 1.6, 5.0, 1.8}, right{3.0, 0.0, 5.0, 1.8}, left{3.0, 3.2, 5.0, 1.8};
  EXPECT_TRUE(rectangles_overlap(changing, right));
  EXPECT_TRUE(rectangles_overlap(changing, left));
}

TEST(GeometricCollision, YawSwingsACornerIntoTheNextLane) {
  // 2.0 m apart laterally (> 1.8 m): apart when straight, but a yaw of 0.2 rad
  // swings the front corner 0.5 m sideways, into the other vehicle's rear.
  const Footprint ahead{4.0, 0.0, 5.0, 1.8, 0.0};
  Footprint turning{0.0, 2.0, 5.0, 1.8, 0.0};
  EXPECT_FALSE(rectangles_overlap(turning, ahead));
  turning.yaw_rad = -0.2;
  EXPECT_TRUE(rectangles_overlap(turning, ahead));
  EXPECT_TRUE(rectangles_overlap(ahead, turning));
  turning.yaw_rad = 0.2;  // turning away
  EXPECT_FALSE(rectangles_overlap(turning, ahead));
}

}  // namespace
}  // namespace gnep::cosim
