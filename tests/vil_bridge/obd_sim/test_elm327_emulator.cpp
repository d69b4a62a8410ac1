#include "gnep/vil/obd_sim/elm327_emulator.h"

#include <gtest/gtest.h>

namespace gnep::vil::obd_sim {
namespace {

std::string all_bytes(const EmulatorReply& r) {
  std::string out;
  for (const auto& c : r.chunks) out += c.bytes;
  return out;
}

EngineState engine() {
  EngineState e;
  e.speed_kmh = 60.0;
  e.rpm = 1726.0;
  e.load_pct = 20.0;
  e.maf_g_per_s = 5.0;
  e.lambda_commanded = 1.0;
  e.lambda_wideband = 0.9;
  return e;
}

Elm327Emulator make() {
  return Elm327Emulator(full_profile(), [](double) { return engine(); });
}

TEST(Elm327Emulator, PowerOnEchoesAndAtCommandsSwitchSettings) {
  auto em = make();
  EXPECT_EQ(all_bytes(em.handle("ATZ", 0.0)), "ATZ\r\rELM327 v1.5\r\r>");
  EXPECT_EQ(all_bytes(em.handle("ATE0", 0.0)), "ATE0\rOK\r\r>");  // echoed with the old setting
  EXPECT_EQ(all_bytes(em.handle("ATS0", 0.0)), "OK\r\r>");
  EXPECT_EQ(all_bytes(em.handle("at l1", 0.0)), "OK\r\n\r\n>");  // case and spaces do not matter
  EXPECT_EQ(all_bytes(em.handle("ATL0", 0.0)), "OK\r\r>");
  EXPECT_EQ(all_bytes(em.handle("ATXYZ", 0.0)), "?\r\r>");
  EXPECT_EQ(all_bytes(em.handle("ATDPN", 0.0)), "A0\r\r>");  // no protocol found yet
  EXPECT_FALSE(em.echo_on());
}

TEST(Elm327Emulator, EncodesThePidsPerJ1979) {
  auto em = make();
  em.handle("ATE0", 0.0);
  // The first request searches for the protocol.
  EXPECT_EQ(all_bytes(em.handle("010D", 0.0)), "SEARCHING...\r41 0D 3C \r\r>");
  EXPECT_EQ(all_bytes(em.handle("ATDPN", 0.0)), "A6\r\r>");
  EXPECT_EQ(all_bytes(em.handle("010C", 0.0)), "41 0C 1A F8 \r\r>");        // 1726 rpm * 4 = 0x1AF8
  EXPECT_EQ(all_bytes(em.handle("0110", 0.0)), "41 10 01 F4 \r\r>");        // 5 g/s * 100 = 500
  EXPECT_EQ(all_bytes(em.handle("0104", 0.0)), "41 04 33 \r\r>");           // 20 % -> 51
  EXPECT_EQ(all_bytes(em.handle("0144", 0.0)), "41 44 80 00 \r\r>");        // lambda 1 * 32768
  EXPECT_EQ(all_bytes(em.handle("0134", 0.0)), "41 34 73 33 80 00 \r\r>");  // 0.9 * 32768 = 29491; 0 mA
  em.handle("ATS0", 0.0);
  EXPECT_EQ(all_bytes(em.handle("010D", 0.0)), "410D3C\r\r>");
}

TEST(Elm327Emulator, BitmapsFollowTheSupportedPids) {
  auto em = make();
  em.handle("ATE0", 0.0);
  em.handle("ATS0", 0.0);
  em.handle("0100", 0.0);  // the search
  // 0x04, 0x0C, 0x0D, 0x10 and 0x20 (PIDs above 0x20 exist):
  // 0001 0000 | 0001 1001 | 0000 0000 | 0000 0001
  EXPECT_EQ(all_bytes(em.handle("0100", 0.0)), "410010190001\r\r>");
  // 0x34 and 0x40 (0x44 exists): bit 32-0x14 = 12 and bit 0
  EXPECT_EQ(all_bytes(em.handle("0120", 0.0)), "412000001001\r\r>");
  // 0x44 only, nothing above 0x60
  EXPECT_EQ(all_bytes(em.handle("0140", 0.0)), "414010000000\r\r>");
  EXPECT_EQ(all_bytes(em.handle("0160", 0.0)), "NO DATA\r\r>");
  EXPECT_EQ(em.unsupported_requests(), 1u);
}

TEST(Elm327Emulator, FaultsLandOnTheNextDataRequestOnly) {
  auto em = make();
  em.handle("ATE0", 0.0);
  em.handle("0100", 0.0);
  em.inject(Fault::kNoData);
  EXPECT_EQ(all_bytes(em.handle("0100", 0.0)).substr(0, 5), "41 00");  // bitmaps are not faulted
  EXPECT_EQ(all_bytes(em.handle("010D", 0.0)), "NO DATA\r\r>");
  EXPECT_EQ(all_bytes(em.handle("010D", 0.0)), "41 0D 3C \r\r>");
  em.inject(Fault::kSilence);
  EXPECT_TRUE(em.handle("010D", 0.0).chunks.empty());
  em.inject(Fault::kUnplug);
  EXPECT_TRUE(em.handle("010D", 0.0).unplug);
  em.inject(Fault::kSplitReply);
  const auto split = em.handle("010D", 0.0);
  ASSERT_EQ(split.chunks.size(), 3u);
  EXPECT_EQ(all_bytes(split), "41 0D 3C \r\r>");
  EXPECT_GT(split.chunks[1].delay_before_s, 0.0);
  em.inject(Fault::kLatePrompt);
  const auto late = em.handle("010D", 0.0);
  ASSERT_EQ(late.chunks.size(), 2u);
  EXPECT_EQ(late.chunks[1].bytes, ">");
  em.inject(Fault::kEchoOn);
  EXPECT_EQ(all_bytes(em.handle("010D", 0.0)), "010D\r41 0D 3C \r\r>");
  EXPECT_TRUE(em.echo_on());
  em.inject(Fault::kLowVoltageReset);
  EXPECT_EQ(all_bytes(em.handle("010D", 0.0)), "010D\rLV RESET\r\r>");
  EXPECT_EQ(all_bytes(em.handle("010D", 0.0)), "010D\rSEARCHING...\r41 0D 3C \r\r>");  // back at power-on
}

TEST(Elm327Emulator, TheEngineIsSampledAtTheRequestTime) {
  Elm327Emulator em(full_profile(), [](double t) {
    EngineState e;
    e.speed_kmh = 10.0 * t;
    return e;
  });
  em.handle("ATE0", 0.0);
  em.handle("0100", 0.0);
  EXPECT_EQ(all_bytes(em.handle("010D", 2.0)), "41 0D 14 \r\r>");
  EXPECT_EQ(all_bytes(em.handle("010D", 3.0)), "41 0D 1E \r\r>");
}

}  // namespace
}  // namespace gnep::vil::obd_sim
