// Transform's constructors: exact quarter turns, any number of turns.
#include <gtest/gtest.h>

#include "csg/base/math.h"

namespace csgrt {
namespace {

TEST(Transform, QuarterTurnsAreExactAtAnyCount) {
  const Mat4 q = Transform::Rotate(Vec3(0, 0, 1), 90).Matrix();
  EXPECT_EQ(q(0, 1), -1);
  EXPECT_EQ(q(1, 0), 1);
  EXPECT_EQ(q(0, 0), 0);
  EXPECT_EQ(Transform::Rotate(Vec3(0, 0, 1), -270).Matrix(), q);
  EXPECT_EQ(Transform::Rotate(Vec3(0, 0, 1), 90 + 360 * 1e6).Matrix(), q);
  // A huge angle (a whole number of quarter turns in doubles) is a rotation, not an integer
  // overflow: 7.2e100 degrees is 8e98 turns of 90, a multiple of 4.
  const Mat4 huge = Transform::Rotate(Vec3(0, 0, 1), 7.2e100).Matrix();
  EXPECT_TRUE(huge.allFinite());
  EXPECT_EQ(huge, Mat4::Identity());
}

}  // namespace
}  // namespace csgrt
