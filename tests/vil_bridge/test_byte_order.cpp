#include "gnep/vil/byte_order.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gnep::vil {
namespace {

TEST(ByteOrder, WritesBigEndian) {
  ByteWriter w;
  w.u8(0x01);
  w.u16(0x0203);
  w.u32(0x04050607);
  w.u64(0x08090a0b0c0d0e0fULL);
  w.f64(1.0);  // 0x3ff0000000000000
  const std::vector<std::uint8_t> expected = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0a, 0x0b, 0x0c,
                                              0x0d, 0x0e, 0x0f, 0x3f, 0xf0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(w.data(), expected);
}

TEST(ByteOrder, ReadsBackWhatWasWritten) {
  ByteWriter w;
  w.u16(65535);
  w.u32(123456789);
  w.u64(std::numeric_limits<std::uint64_t>::max());
  w.f64(-1234.5678e-9);
  w.f64(std::numeric_limits<double>::infinity());
  const auto bytes = w.take();
  ByteReader r(bytes.data(), bytes.size());
  std::uint16_t a;
  std::uint32_t b;
  std::uint64_t c;
  double d, e;
  ASSERT_TRUE(r.u16(a) && r.u32(b) && r.u64(c) && r.f64(d) && r.f64(e));
  EXPECT_EQ(a, 65535);
  EXPECT_EQ(b, 123456789u);
  EXPECT_EQ(c, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(d, -1234.5678e-9);
  EXPECT_TRUE(std::isinf(e));
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(ByteOrder, ReadingPastTheEndFailsWithoutMoving) {
  const std::uint8_t bytes[3] = {1, 2, 3};
  ByteReader r(bytes, sizeof bytes);
  std::uint32_t v = 42;
  EXPECT_FALSE(r.u32(v));
  EXPECT_EQ(v, 42u);
  EXPECT_EQ(r.offset(), 0u);
  std::uint16_t h;
  EXPECT_TRUE(r.u16(h));
  EXPECT_EQ(h, 0x0102);
  double d;
  EXPECT_FALSE(r.f64(d));
  std::uint8_t last;
  EXPECT_TRUE(r.u8(last));
  EXPECT_EQ(last, 3);
  EXPECT_FALSE(r.u8(last));
}

}  // namespace
}  // namespace gnep::vil
