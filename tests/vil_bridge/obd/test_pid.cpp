#include "gnep/vil/obd/pid.h"

#include <gtest/gtest.h>

namespace gnep::vil::obd {
namespace {

// Byte values worked by hand from the J1979 scalings (OBD.md).
TEST(Pid, DecodesEachQuantityInItsUnit) {
  EXPECT_DOUBLE_EQ(*decode_value(pid::kEngineLoad, {0xFF}), 100.0);
  EXPECT_DOUBLE_EQ(*decode_value(pid::kEngineLoad, {0x33}), 20.0);         // 51 * 100 / 255
  EXPECT_DOUBLE_EQ(*decode_value(pid::kEngineRpm, {0x1A, 0xF8}), 1726.0);  // 6904 / 4
  EXPECT_DOUBLE_EQ(*decode_value(pid::kVehicleSpeed, {0x3C}), 60.0);
  EXPECT_DOUBLE_EQ(*decode_value(pid::kMafRate, {0x01, 0xF4}), 5.0);  // 500 / 100
  EXPECT_DOUBLE_EQ(*decode_value(pid::kCommandedEquivalenceRatio, {0x80, 0x00}), 1.0);
  EXPECT_DOUBLE_EQ(*decode_value(pid::kCommandedEquivalenceRatio, {0x79, 0x99}), 31129.0 / 32768.0);
  // Wideband: lambda in A,B; the voltage or current in C,D is not the value.
  EXPECT_DOUBLE_EQ(*decode_value(0x34, {0x73, 0x33, 0x80, 0x00}), 29491.0 / 32768.0);
  EXPECT_DOUBLE_EQ(*decode_value(0x24, {0x80, 0x00, 0x0E, 0x66}), 1.0);
}

TEST(Pid, RefusesTooFewBytesBitmapsAndUnknownPids) {
  EXPECT_FALSE(decode_value(pid::kMafRate, {0x01}));
  EXPECT_FALSE(decode_value(0x34, {0x80, 0x00, 0x80}));
  EXPECT_FALSE(decode_value(pid::kSupported01To20, {0xBE, 0x1F, 0xA8, 0x13}));
  EXPECT_FALSE(decode_value(0x05, {0x7B}));  // coolant temperature: not decoded here
  EXPECT_EQ(data_length(0x05), 0u);
  EXPECT_EQ(quantity_of(0x05), Quantity::kUnknown);
}

TEST(Pid, ExtraBytesAreIgnored) { EXPECT_DOUBLE_EQ(*decode_value(pid::kVehicleSpeed, {0x10, 0xAA, 0x55}), 16.0); }

TEST(Pid, QuantitiesAndLengthsOfTheUsedPids) {
  EXPECT_EQ(quantity_of(0x44), Quantity::kLambda);
  for (std::uint8_t p = 0x24; p <= 0x2B; ++p) EXPECT_EQ(quantity_of(p), Quantity::kLambda);
  for (std::uint8_t p = 0x34; p <= 0x3B; ++p) EXPECT_EQ(quantity_of(p), Quantity::kLambda);
  EXPECT_EQ(quantity_of(0x2C), Quantity::kUnknown);  // EGR, right after the wideband range
  EXPECT_EQ(quantity_of(0x3C), Quantity::kUnknown);  // catalyst temperature
  EXPECT_EQ(data_length(0x00), 4u);
  EXPECT_EQ(data_length(0x0C), 2u);
  EXPECT_EQ(data_length(0x3B), 4u);
}

TEST(Pid, BitmapBitsStandForTheFollowingPids) {
  // 0x00 reply BE 1F A8 13: the example bitmap of the J1979 summaries.
  SupportedPids s;
  s.add_bitmap(pid::kSupported01To20, *decode_bitmap({0xBE, 0x1F, 0xA8, 0x13}));
  const std::vector<std::uint8_t> expected{0x01, 0x03, 0x04, 0x05, 0x06, 0x07, 0x0C, 0x0D, 0x0E,
                                           0x0F, 0x10, 0x11, 0x13, 0x15, 0x1C, 0x1F, 0x20};
  EXPECT_EQ(s.list(), expected);
  EXPECT_TRUE(s.supports(0x00));  // always askable
  EXPECT_FALSE(s.supports(0x44));
  s.add_bitmap(pid::kSupported41To60, 0x08000000);  // bit 27: PID 0x45
  EXPECT_TRUE(s.supports(0x45));
  EXPECT_FALSE(s.supports(0x44));
}

TEST(Pid, LambdaSourceFollowsThePreferenceAndPrefersSensorOne) {
  SupportedPids none;
  EXPECT_EQ(choose_lambda_source(none, LambdaPreference::kCommandedFirst).kind,
            LambdaSourceKind::kAssumedStoichiometric);
  SupportedPids both;
  both.add(0x44);
  both.add(0x25);  // sensor 2, voltage type
  both.add(0x34);  // sensor 1, current type
  both.add(0x24);  // sensor 1, voltage type
  const auto commanded = choose_lambda_source(both, LambdaPreference::kCommandedFirst);
  EXPECT_EQ(commanded.kind, LambdaSourceKind::kCommanded);
  EXPECT_EQ(commanded.pid, 0x44);
  const auto wideband = choose_lambda_source(both, LambdaPreference::kWidebandFirst);
  EXPECT_EQ(wideband.kind, LambdaSourceKind::kWideband);
  EXPECT_EQ(wideband.pid, 0x34);
  SupportedPids only_voltage_2;
  only_voltage_2.add(0x25);
  EXPECT_EQ(choose_lambda_source(only_voltage_2, LambdaPreference::kCommandedFirst).pid, 0x25);
  EXPECT_EQ(to_string(wideband), "wideband (0x34)");
}

TEST(Pid, ValueRangesAreWhatTheEncodingCarries) {
  EXPECT_DOUBLE_EQ(value_range(pid::kMafRate)->second, 655.35);
  EXPECT_DOUBLE_EQ(value_range(pid::kEngineRpm)->second, 16383.75);
  EXPECT_LT(value_range(0x44)->second, 2.0);
  EXPECT_FALSE(value_range(0x00));
}

TEST(Pid, LabelsAndHex) {
  EXPECT_EQ(pid_hex(0x0C), "0x0C");
  EXPECT_EQ(pid_label(0x10), "maf");
  EXPECT_EQ(pid_label(0x35), "lambda_o2s2_current");
  EXPECT_EQ(pid_label(0x24), "lambda_o2s1_voltage");
}

}  // namespace
}  // namespace gnep::vil::obd
