// Parsing what Slurm's clients print (22.05, Debian 12); the lines are
// scontrol's and squeue's own output on the test cluster, shortened.
#include "gnep/cosim/sweep/slurm_client.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

const std::string kPendingArray =
    "JobId=1 ArrayJobId=1 ArrayTaskId=0-3%2 ArrayTaskThrottle=2 JobName=a.sh UserId=root(0) GroupId=root(0) "
    "MCS_label=N/A Priority=4294901759 Nice=0 Account=(null) QOS=(null) JobState=PENDING Reason=None "
    "Dependency=(null) Requeue=1 Restarts=0 BatchFlag=1 Reboot=0 ExitCode=0:0 RunTime=00:00:00\n";
const std::string kCancelledTask =
    "JobId=19 ArrayJobId=16 ArrayTaskId=1 ArrayTaskThrottle=0 JobName=gnep-sweep-s UserId=root(0) GroupId=root(0) "
    "MCS_label=N/A Priority=4294901755 Nice=0 Account=(null) QOS=(null) JobState=CANCELLED Reason=None "
    "Dependency=(null) Requeue=1 Restarts=0 BatchFlag=1 Reboot=0 ExitCode=0:15 RunTime=00:00:03\n";
const std::string kPlainJob =
    "JobId=17 JobName=gnep-collect-s UserId=root(0) GroupId=root(0) MCS_label=N/A Priority=4294901754 Nice=0 "
    "Account=(null) QOS=(null) JobState=COMPLETED Reason=None Dependency=(null) ExitCode=0:0\n";

TEST(SlurmClient, ScontrolRecordsGiveEveryTaskItsState) {
  const auto records = parse_scontrol_jobs(kPendingArray + kCancelledTask + kPlainJob);
  ASSERT_EQ(records.size(), 6u);  // tasks 0-3 of array 1, task 1 of array 16, job 17
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(records[i].array_job_id, "1");
    EXPECT_EQ(records[i].array_task_id, i);
    EXPECT_EQ(records[i].state, "PENDING");
  }
  EXPECT_EQ(records[4].array_job_id, "16");
  EXPECT_EQ(records[4].array_task_id, 1);
  EXPECT_EQ(records[4].job_id, "19");
  EXPECT_EQ(records[4].state, "CANCELLED");
  EXPECT_EQ(records[4].exit_code, "0:15");
  EXPECT_EQ(records[5].job_id, "17");
  EXPECT_EQ(records[5].array_job_id, "");
  EXPECT_EQ(records[5].state, "COMPLETED");
}

TEST(SlurmClient, ArrayTaskIdsInEveryFormScontrolUses) {
  EXPECT_EQ(parse_array_task_ids("3"), (std::vector<int>{3}));
  EXPECT_EQ(parse_array_task_ids("2-5%2"), (std::vector<int>{2, 3, 4, 5}));
  EXPECT_EQ(parse_array_task_ids("0,4-6"), (std::vector<int>{0, 4, 5, 6}));
  EXPECT_EQ(parse_array_task_ids("0-6:3"), (std::vector<int>{0, 3, 6}));
  EXPECT_THROW(parse_array_task_ids("5-2"), std::invalid_argument);
  EXPECT_THROW(parse_array_task_ids("x"), std::invalid_argument);
}

TEST(SlurmClient, FinalStatesAreThoseThatNeverRunAgain) {
  for (const char* s : {"COMPLETED", "CANCELLED", "FAILED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL", "PREEMPTED"}) {
    EXPECT_TRUE(is_final_slurm_state(s)) << s;
  }
  for (const char* s : {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "SUSPENDED", "REQUEUED"}) {
    EXPECT_FALSE(is_final_slurm_state(s)) << s;
  }
}

TEST(SlurmClient, SbatchJobIdWithAndWithoutCluster) {
  EXPECT_EQ(parse_sbatch_job_id("42\n"), "42");
  EXPECT_EQ(parse_sbatch_job_id("42;gnep-test\n"), "42");
  EXPECT_THROW(parse_sbatch_job_id("sbatch: error: Batch job submission failed\n"), SlurmError);
  EXPECT_THROW(parse_sbatch_job_id(""), SlurmError);
}

TEST(SlurmClient, SqueueLinesAndMaxArraySize) {
  const auto queued = parse_squeue("16_2 PENDING\n16_1 RUNNING\n17 PENDING\n");
  ASSERT_EQ(queued.size(), 3u);
  EXPECT_EQ(queued[0].job_id, "16");
  EXPECT_EQ(queued[0].array_task_id, 2);
  EXPECT_EQ(queued[1].state, "RUNNING");
  EXPECT_EQ(queued[2].job_id, "17");
  EXPECT_EQ(queued[2].array_task_id, -1);
  EXPECT_EQ(parse_max_array_size("MailProg                = /bin/true\nMaxArraySize            = 1001\n"), 1001u);
  EXPECT_FALSE(parse_max_array_size("MailProg = /bin/true\n").has_value());
}

}  // namespace
}  // namespace gnep::cosim
