#include "gnep/vil/obd/reply_assembler.h"

#include <gtest/gtest.h>

namespace gnep::vil::obd {
namespace {

TEST(ReplyAssembler, WaitsForThePromptAcrossPieces) {
  ReplyAssembler a;
  a.append("41 0C ");
  EXPECT_FALSE(a.take_reply());
  a.append("1A F8 \r");
  EXPECT_FALSE(a.take_reply());
  a.append("\r");
  EXPECT_FALSE(a.take_reply());
  a.append(">");  // the prompt on its own
  const auto reply = a.take_reply();
  ASSERT_TRUE(reply);
  EXPECT_EQ(*reply, "41 0C 1A F8 \r\r");
  EXPECT_EQ(a.pending(), 0u);
}

TEST(ReplyAssembler, KeepsWhatFollowsThePrompt) {
  ReplyAssembler a;
  a.append("OK\r\r>41 0D");
  EXPECT_EQ(*a.take_reply(), "OK\r\r");
  EXPECT_EQ(a.pending(), 5u);
  EXPECT_FALSE(a.take_reply());
  a.clear();
  EXPECT_EQ(a.pending(), 0u);
}

}  // namespace
}  // namespace gnep::vil::obd
