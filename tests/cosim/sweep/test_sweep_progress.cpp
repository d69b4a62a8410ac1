// The sweep's progress line. Under ctest stderr is not a terminal, so each
// finished run prints one line (the redrawn line is for terminals only).
#include "gnep/cosim/sweep/sweep_progress.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace gnep::cosim {
namespace {

// Times are the clock's (h:mm:ss); a test takes far less than a second, but
// only their form is checked.
const std::string kTime = R"(\d+:\d\d:\d\d)";

TEST(SweepProgress, SaysWhatWasSkippedAndOneLinePerFinishedRun) {
  ::testing::internal::CaptureStderr();
  SweepProgress progress(4, 1);
  progress.run_finished(true, "paper_1/gnep/trial0");
  progress.run_finished(false, "paper_1/baseline/trial0");
  progress.redraw();  // nothing without a terminal
  progress.finish();
  const std::string out = ::testing::internal::GetCapturedStderr();
  const std::regex expected(
      "sweep: 1 of 4 runs already complete, skipped\n"
      R"(\[#{15}\.{15}\] 2/4 done, 0 failed, elapsed )" +
      kTime + ", ETA " + kTime +
      "  ok paper_1/gnep/trial0\n"
      R"(\[#{22}\.{8}\] 3/4 done, 1 failed, elapsed )" +
      kTime + ", ETA " + kTime + "  FAILED paper_1/baseline/trial0\n");
  EXPECT_TRUE(std::regex_match(out, expected)) << out;
  EXPECT_EQ(progress.failed(), 1);
}

TEST(SweepProgress, NothingToSkipSaysNothingAndAFullBarAtTheEnd) {
  ::testing::internal::CaptureStderr();
  SweepProgress progress(2, 0);
  progress.run_finished(true, "a");
  progress.run_finished(true, "b");
  const std::string out = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out.find("skipped"), std::string::npos) << out;
  EXPECT_NE(out.find("[" + std::string(30, '#') + "] 2/2 done, 0 failed"), std::string::npos) << out;
  EXPECT_EQ(progress.failed(), 0);
}

}  // namespace
}  // namespace gnep::cosim
