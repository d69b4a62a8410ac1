// A Slurm sweep's scripts run by hand, without Slurm, in an environment that
// has nothing of the submitting shell; sweep-status and sweep-collect on
// either engine's directories; the engine options' errors. The `sumo`
// planner keeps the runs cheap.
#include <gtest/gtest.h>

#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::fresh_temp_dir;
using testing::read_text;
using testing::run_process;

const std::string kSweep = testing::kCosimBinary + " sweep --planners sumo --trials 1 --no-figures";

TEST(SweepSubcommands, SlurmJobScriptsRunByHandGiveTheLocalEnginesTables) {
  const auto dir = fresh_temp_dir("slurm_by_hand");
  const auto s = dir / "s";
  // No Slurm on PATH: the submission stops at the first Slurm command, after
  // the run folders, the task map and the scripts are written.
  const auto r = run_process("env PATH=/nonexistent " + kSweep + " --engine slurm --out " + s.string(), dir);
  EXPECT_EQ(r.exit_status, 1) << r.err;
  EXPECT_NE(r.err.find("slurm-client"), std::string::npos) << r.err;
  const auto task = s / "slurm/1/task.sbatch", collect = s / "slurm/1/collect.sbatch";
  ASSERT_TRUE(std::filesystem::exists(task) && std::filesystem::exists(collect));
  // The scripts need nothing from the caller's environment.
  for (int k = 0; k < 4; ++k) {
    const auto t = run_process(
        "env -i PATH=/nonexistent SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " /bin/bash " + task.string(), dir);
    EXPECT_EQ(t.exit_status, 0) << t.out << t.err;
  }
  const auto c = run_process("env -i PATH=/nonexistent /bin/bash " + collect.string(), dir);
  EXPECT_EQ(c.exit_status, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("4 of 4 runs complete"), std::string::npos) << c.out;
  ASSERT_EQ(run_process(kSweep + " --out " + (dir / "local").string(), dir).exit_status, 0);
  EXPECT_EQ(read_text(s / "table.csv"), read_text(dir / "local/table.csv"));
  EXPECT_EQ(read_text(s / "table.md"), read_text(dir / "local/table.md"));
  // A task run again by hand has nothing to do.
  const auto again = run_process("SLURM_ARRAY_TASK_ID=0 /bin/bash " + task.string(), dir);
  EXPECT_EQ(again.exit_status, 0);
  EXPECT_NE(again.out.find("already complete"), std::string::npos) << again.out;
  const auto bad = run_process("env -i /bin/bash " + task.string(), dir);
  EXPECT_NE(bad.exit_status, 0);
  EXPECT_NE(bad.err.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << bad.err;
}

TEST(SweepSubcommands, StatusCountsDoneFailedAndPendingOfALocalSweep) {
  const auto dir = fresh_temp_dir("sweep_status");
  const auto s = dir / "s";
  ASSERT_EQ(run_process(kSweep + " --out " + s.string(), dir).exit_status, 0);
  auto status = run_process(testing::kCosimBinary + " sweep-status " + s.string(), dir);
  EXPECT_EQ(status.exit_status, 0) << status.err;
  EXPECT_NE(status.out.find("4 runs, 4 done, 0 failed, 0 pending"), std::string::npos) << status.out;
  EXPECT_EQ(status.out.find("slurm"), std::string::npos) << "no Slurm submission: " << status.out;
  // One run failed, one never ran.
  std::filesystem::remove(s / "runs/paper_2/sumo/trial0/summary.json");
  testing::write_text(
      s / "runs/paper_2/sumo/trial0/failed.json",
      read_text(s / "runs/paper_2/sumo/trial0/job.json").insert(0, "{\"exit_status\": 3, \"job\": ") + "}");
  std::filesystem::remove_all(s / "runs/paper_4");
  status = run_process(testing::kCosimBinary + " sweep-status " + s.string(), dir);
  EXPECT_EQ(status.exit_status, 1);
  EXPECT_NE(status.out.find("4 runs, 2 done, 1 failed, 1 pending"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("paper_2/sumo/trial0: exit status 3"), std::string::npos) << status.out;
  // sweep-collect writes the tables from what is there.
  const auto collected = run_process(testing::kCosimBinary + " sweep-collect " + s.string() + " --no-figures", dir);
  EXPECT_EQ(collected.exit_status, 0) << collected.err;
  EXPECT_NE(collected.out.find("2 of 4 runs complete"), std::string::npos) << collected.out;
  EXPECT_NE(read_text(s / "table.md").find("- paper_4/sumo/trial0"), std::string::npos);
}

TEST(SweepSubcommands, BadEngineOptionsAreInputErrorsBeforeAnythingIsWritten) {
  const auto dir = fresh_temp_dir("sweep_engine_bad");
  const std::string out = " --out " + (dir / "s").string();
  for (const std::string& bad :
       {std::string(" --engine pbs"), std::string(" --wait"), std::string(" --slurm-time 2:00:00"),
        std::string(" --engine slurm --slurm-time 5h"), std::string(" --engine slurm --slurm-mem lots"),
        std::string(" --engine slurm --slurm-max-running 0"), std::string(" --engine slurm --slurm-partition 'a b'"),
        std::string(" --engine slurm --slurm-sbatch-arg --array=0-3"),
        std::string(" --engine slurm --slurm-sbatch-arg account")}) {
    const auto r = run_process(kSweep + bad + out, dir);
    EXPECT_EQ(r.exit_status, 2) << bad << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
  }
  EXPECT_EQ(run_process(kSweep + " --engine slurm --out 'with space'", dir).exit_status, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "s"));
  EXPECT_EQ(run_process(testing::kCosimBinary + " sweep-status " + dir.string(), dir).exit_status,
            2);  // no sweep there
  EXPECT_EQ(run_process(testing::kCosimBinary + " sweep-collect", dir).exit_status, 2);
  EXPECT_EQ(run_process(testing::kCosimBinary + " sweep-task --sweep " + dir.string(), dir).exit_status, 2);
}

}  // namespace
}  // namespace gnep::cosim
