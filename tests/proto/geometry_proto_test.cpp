// The generated wire types build, link and carry packed point data intact.

#include <gtest/gtest.h>

#include "vfreg/v1/geometry.pb.h"

namespace {

TEST(GeometryProto, PackedPointSetRoundTrips) {
  vfreg::v1::PointSet set;
  for (int i = 0; i < 300; ++i) set.add_xyz(i * 0.25 - 10.0);
  const std::string wire = set.SerializeAsString();
  // Packed doubles: 8 bytes each plus a short tag and length, not a tag per value.
  EXPECT_LT(wire.size(), 300u * 8u + 8u);
  vfreg::v1::PointSet back;
  ASSERT_TRUE(back.ParseFromString(wire));
  ASSERT_EQ(back.xyz_size(), 300);
  EXPECT_DOUBLE_EQ(back.xyz(299), 299 * 0.25 - 10.0);
  EXPECT_FALSE(back.ParseFromString(wire.substr(0, wire.size() / 2)));
}

}  // namespace
