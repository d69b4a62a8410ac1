#include "gnep/cosim/sweep/captured_command.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

TEST(CapturedCommand, CapturesStdoutStderrAndTheExitStatus) {
  const CapturedOutput r = run_captured({"sh", "-c", "echo to out; echo to err >&2; exit 3"});
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.exit_status, 3);
  EXPECT_EQ(r.out, "to out\n");
  EXPECT_EQ(r.err, "to err\n");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(run_captured({"true"}).ok());  // looked up in PATH
}

TEST(CapturedCommand, OutputLargerThanAPipeOnBothStreamsIsReadWhole) {
  // 1 MB on each stream, interleaved: reading one pipe at a time would block
  // the child on the other.
  const CapturedOutput r = run_captured({"sh", "-c",
                                         "i=0; while [ $i -lt 16 ]; do head -c 65536 /dev/zero | tr '\\0' a; "
                                         "head -c 65536 /dev/zero | tr '\\0' b >&2; i=$((i+1)); done"});
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.out, std::string(16 * 65536, 'a'));
  EXPECT_EQ(r.err, std::string(16 * 65536, 'b'));
}

TEST(CapturedCommand, StdinIsEmpty) {
  const CapturedOutput r = run_captured({"cat"});  // would wait forever on a terminal
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.out, "");
}

TEST(CapturedCommand, AMissingProgramIsNotStartedAndSaysWhy) {
  const CapturedOutput r = run_captured({"gnep_no_such_program_here"});
  EXPECT_FALSE(r.started);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.error.empty());
}

TEST(CapturedCommand, AChildEndedByASignalHasNoExitStatus) {
  const CapturedOutput r = run_captured({"sh", "-c", "echo before; kill -KILL $$"});
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.exit_status, -1);
  EXPECT_EQ(r.out, "before\n");
  EXPECT_FALSE(r.ok());
}

}  // namespace
}  // namespace gnep::cosim
