#include "gnep/cosim/sweep/process_pool.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <map>
#include <set>

#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::fresh_temp_dir;
using testing::read_text;

ProcessSpec shell(const std::string& script, const std::filesystem::path& log) {
  return {{"/bin/sh", "-c", script}, log};
}

int count_files(const std::filesystem::path& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

TEST(ProcessPool, RunsEveryJobAtMostKAtOnceAndReportsEachExitStatus) {
  const auto dir = fresh_temp_dir("process_pool");
  const auto live = dir / "live";
  std::filesystem::create_directories(live);
  const int jobs = 6, parallel = 2;
  std::vector<ProcessSpec> specs;
  for (int i = 0; i < jobs; ++i) {
    // Each child holds a file in `live` while it runs and notes how many it saw.
    const std::string mark = (live / std::to_string(i)).string();
    specs.push_back(shell("touch " + mark + "; ls " + live.string() + " | wc -l > " +
                              (dir / ("seen" + std::to_string(i))).string() + "; echo out " + std::to_string(i) +
                              "; echo err >&2; sleep 0.5; rm " + mark + "; exit " + std::to_string(i),
                          dir / ("log" + std::to_string(i))));
  }
  std::map<std::size_t, ProcessOutcome> done;
  int most_live = 0;
  ProcessPool pool(parallel);
  const bool finished = pool.run(
      specs, [&](std::size_t i, const ProcessOutcome& o) { EXPECT_TRUE(done.emplace(i, o).second) << i; },
      [&] { most_live = std::max(most_live, count_files(live)); });
  EXPECT_TRUE(finished);
  ASSERT_EQ(done.size(), static_cast<size_t>(jobs));
  int most_seen = 0;
  for (int i = 0; i < jobs; ++i) {
    const ProcessOutcome& o = done.at(i);
    EXPECT_EQ(o.exit_status, i);
    EXPECT_EQ(o.signal, 0);
    EXPECT_EQ(o.ok(), i == 0);
    EXPECT_GT(o.wall_time_s, 0.4);  // it slept 0.5 s
    // stdout and stderr both in the child's own log.
    EXPECT_EQ(read_text(dir / ("log" + std::to_string(i))), "out " + std::to_string(i) + "\nerr\n");
    most_seen = std::max(most_seen, std::stoi(read_text(dir / ("seen" + std::to_string(i)))));
  }
  EXPECT_LE(most_seen, parallel);
  EXPECT_LE(most_live, parallel);
  EXPECT_EQ(most_seen, parallel) << "the pool never ran two at once";
}

TEST(ProcessPool, AChildEndedByASignalReportsTheSignal) {
  const auto dir = fresh_temp_dir("process_pool_signal");
  ProcessOutcome got;
  ProcessPool(1).run(
      {shell("kill -KILL $$", dir / "log")}, [&](std::size_t, const ProcessOutcome& o) { got = o; }, [] {});
  EXPECT_EQ(got.signal, SIGKILL);
  EXPECT_FALSE(got.ok());
}

TEST(ProcessPool, AProgramThatCannotStartIsAnErrorNamingIt) {
  const auto dir = fresh_temp_dir("process_pool_missing");
  try {
    ProcessPool(1).run(
        {{{"/nonexistent_gnep_program"}, dir / "log"}}, [](std::size_t, const ProcessOutcome&) {}, [] {});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_gnep_program"), std::string::npos) << e.what();
  }
}

// A later job that cannot start must not strand the ones already running:
// they run to their end and are reaped (their outcomes reported, so a sweep
// keeps their results), nothing more starts, and then the error comes.
TEST(ProcessPool, AJobThatCannotStartLeavesNoChildBehind) {
  const auto dir = fresh_temp_dir("process_pool_late_failure");
  const auto pid_file = dir / "pid0";
  std::vector<ProcessSpec> specs{
      shell("echo $$ > " + pid_file.string() + "; sleep 0.5; echo done", dir / "log0"),
      {{"/nonexistent_gnep_program"}, dir / "log1"},
      shell("echo started", dir / "log2"),
  };
  std::map<std::size_t, ProcessOutcome> done;
  try {
    ProcessPool(3).run(
        specs, [&](std::size_t i, const ProcessOutcome& o) { done.emplace(i, o); }, [] {});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_gnep_program"), std::string::npos) << e.what();
  }
  errno = 0;
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD) << "a child of this process is left";
  ASSERT_TRUE(std::filesystem::exists(pid_file)) << "the first job never ran";
  const pid_t pid = std::stoi(read_text(pid_file));
  EXPECT_NE(::kill(pid, 0), 0) << "child " << pid << " still exists";
  ASSERT_EQ(done.count(0), 1u) << "the started job's outcome was not reported";
  EXPECT_TRUE(done.at(0).ok());
  EXPECT_EQ(read_text(dir / "log0"), "done\n");
  EXPECT_EQ(done.count(2), 0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "log2")) << "a job started after the failure";
}

TEST(ProcessPool, SigtermStopsTheRunningChildrenByPidAndStartsNoMore) {
  const auto dir = fresh_temp_dir("process_pool_stop");
  std::vector<ProcessSpec> specs;
  for (int i = 0; i < 4; ++i)
    specs.push_back(shell("echo $$ > " + (dir / ("pid" + std::to_string(i))).string() + "; exec sleep 60",
                          dir / ("log" + std::to_string(i))));
  bool raised = false;
  int ended = 0;
  const bool finished = ProcessPool(2).run(
      specs, [&](std::size_t, const ProcessOutcome&) { ++ended; },
      [&] {
        // Once both running children have written their pids: a stop request
        // to this process, as a user's Ctrl-C or a batch system's SIGTERM.
        if (!raised && std::filesystem::exists(dir / "pid0") && std::filesystem::exists(dir / "pid1") &&
            !read_text(dir / "pid0").empty() && !read_text(dir / "pid1").empty()) {
          raised = true;
          std::raise(SIGTERM);
        }
      });
  EXPECT_TRUE(raised);
  EXPECT_FALSE(finished);
  EXPECT_EQ(ended, 0);
  for (int i = 0; i < 2; ++i) {
    const pid_t pid = std::stoi(read_text(dir / ("pid" + std::to_string(i))));
    EXPECT_NE(::kill(pid, 0), 0) << "child " << pid << " still exists";  // ended and reaped
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "log2")) << "a job started after the stop";
  EXPECT_FALSE(std::filesystem::exists(dir / "log3"));
  // The pool's handlers are gone again: SIGTERM has its default action.
  struct sigaction now {};
  sigaction(SIGTERM, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
}

}  // namespace
}  // namespace gnep::cosim
