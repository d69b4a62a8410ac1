#include "gnep/vil/obd/reply_status.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace gnep::vil::obd {
namespace {

template <typename E>
void expect_distinct_names(std::size_t count) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < count; ++i) {
    const std::string name = to_string(static_cast<E>(i));
    EXPECT_NE(name, "Unknown") << "enumerator " << i << " has no name";
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
  }
  EXPECT_EQ(std::string(to_string(static_cast<E>(count))), "Unknown");  // outside the enum
}

TEST(ReplyStatus, EveryStatusAndEventHasItsOwnName) {
  expect_distinct_names<ReplyStatus>(kReplyStatusCount);
  expect_distinct_names<AdapterEvent>(kAdapterEventCount);
  // The enumerator's name without the k.
  EXPECT_STREQ(to_string(ReplyStatus::kOk), "Ok");
  EXPECT_STREQ(to_string(ReplyStatus::kDeviceLost), "DeviceLost");
  EXPECT_STREQ(to_string(AdapterEvent::kEchoStripped), "EchoStripped");
  EXPECT_STREQ(to_string(AdapterEvent::kDiscoveryFailed), "DiscoveryFailed");
}

TEST(ReplyStatus, CountersCountPerReasonAndSummariseTheNonZeroInEnumOrder) {
  ReplyDropCounters drops;
  EXPECT_EQ(drops.summary(), "none");
  EXPECT_EQ(drops.total(), 0u);
  drops.record(ReplyStatus::kTimeout);
  drops.record(ReplyStatus::kNoData);
  drops.record(ReplyStatus::kNoData);
  drops.record(static_cast<ReplyStatus>(200));  // not a status: ignored, not out of bounds
  EXPECT_EQ(drops.count(ReplyStatus::kNoData), 2u);
  EXPECT_EQ(drops.count(ReplyStatus::kTimeout), 1u);
  EXPECT_EQ(drops.count(ReplyStatus::kMalformed), 0u);
  EXPECT_EQ(drops.count(static_cast<ReplyStatus>(200)), 0u);
  EXPECT_EQ(drops.total(), 3u);
  EXPECT_EQ(drops.summary(), "NoData 2, Timeout 1");
  AdapterEventCounters events;
  events.record(AdapterEvent::kOpened);
  EXPECT_EQ(events.summary(), "Opened 1");
}

}  // namespace
}  // namespace gnep::vil::obd
