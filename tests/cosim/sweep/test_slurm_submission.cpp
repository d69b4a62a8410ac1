// A Slurm submission on disk: the arrays, the task map, and how Slurm's
// records of finished tasks end up in failed.json.
#include "gnep/cosim/sweep/slurm_submission.h"

#include <gtest/gtest.h>

#include "gnep/core/input_error.h"
#include "gnep/cosim/sweep/sweep_runs.h"
#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::fresh_temp_dir;
using testing::read_text;
using testing::write_text;

TEST(SlurmSubmission, ArraysHoldAtMostMaxArraySizeTasks) {
  EXPECT_TRUE(split_into_arrays(0, 1001).empty());
  const auto one = split_into_arrays(720, 1001);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].offset, 0u);
  EXPECT_EQ(one[0].count, 720u);
  const auto three = split_into_arrays(2500, 1001);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[1].offset, 1001u);
  EXPECT_EQ(three[2].offset, 2002u);
  EXPECT_EQ(three[2].count, 498u);
  EXPECT_EQ(split_into_arrays(1001, 1001).size(), 1u);
  EXPECT_EQ(split_into_arrays(1002, 1001).size(), 2u);
}

TEST(SlurmSubmission, TaskMapRoundTripsAndRejectsWhatItDidNotWrite) {
  const std::vector<std::filesystem::path> runs = {"runs/paper_1/gnep/trial0", "runs/paper_3/baseline/trial2"};
  const std::string text = format_task_map(runs);
  EXPECT_NE(text.find("0\truns/paper_1/gnep/trial0\n1\truns/paper_3/baseline/trial2\n"), std::string::npos) << text;
  EXPECT_EQ(parse_task_map(text, "tasks.tsv"), runs);
  EXPECT_THROW(parse_task_map("1\truns/a\n", "tasks.tsv"), core::InputError);       // indices start at 0
  EXPECT_THROW(parse_task_map("0 runs/a\n", "tasks.tsv"), core::InputError);        // no tab
  EXPECT_THROW(parse_task_map("0\t/abs/runs/a\n", "tasks.tsv"), core::InputError);  // relative folders only
  try {
    parse_task_map("0\truns/a\n2\truns/b\n", "DIR/tasks.tsv");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("DIR/tasks.tsv:2"), std::string::npos) << e.what();
  }
}

class SlurmOutcomes : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fresh_temp_dir("slurm_outcomes");
    SweepOptions options;
    options.out_dir = dir_;
    options.trials = 1;
    options.planners = {"gnep", "baseline"};
    plan_ = make_sweep_plan(options);
    submission_ = new_submission(dir_);
    for (const auto& job : plan_) {
      prepare_run_dir(job);
      submission_.task_runs.push_back(job.run_dir.lexically_relative(dir_));
    }
    submission_.arrays = {{"40", 0, 5}, {"50", 5, 3}};
    submission_.collect_job_id = "60";
    write_file(submission_.task_map_file(), format_task_map(submission_.task_runs));
    write_submission_jobs(submission_);
  }
  static void write_file(const std::filesystem::path& f, const std::string& text) { write_text(f, text); }
  static SlurmTaskRecord record(const std::string& array, int task, const std::string& state,
                                const std::string& exit_code = "0:0") {
    SlurmTaskRecord r;
    r.array_job_id = array;
    r.array_task_id = task;
    r.job_id = array + std::to_string(task);
    r.state = state;
    r.exit_code = exit_code;
    return r;
  }
  std::string failure(std::size_t task) const { return read_text(plan_[task].run_dir / "failed.json"); }

  std::filesystem::path dir_;
  std::vector<SweepJob> plan_;
  SlurmSubmission submission_;
};

TEST_F(SlurmOutcomes, FinishedTasksWithoutAResultNameSlurmsState) {
  write_text(plan_[0].run_dir / "summary.json", "{}");    // task 0: complete
  record_failure(plan_[1], ProcessOutcome{-1, 15, 0.0});  // task 1: stopped by SIGTERM
  record_failure(plan_[2], ProcessOutcome{1, 0, 0.0});    // task 2: the run failed
  write_text(plan_[3].run_dir / "run.log", "started\n");  // task 3: killed, left only its log
  // task 4: no record at all (cancelled while pending); array 50: forgotten.
  const std::vector<SlurmTaskRecord> records = {record("40", 0, "COMPLETED"), record("40", 1, "CANCELLED", "0:15"),
                                                record("40", 2, "FAILED", "1:0"), record("40", 3, "TIMEOUT")};
  const int written = record_slurm_outcomes(submission_, plan_, records);
  EXPECT_EQ(written, 4);
  EXPECT_FALSE(std::filesystem::exists(plan_[0].run_dir / "failed.json"));
  EXPECT_NE(failure(1).find("\"state\": \"CANCELLED\""), std::string::npos) << failure(1);
  EXPECT_NE(failure(1).find("\"signal\": 15"), std::string::npos) << "the task's own record is kept";
  EXPECT_NE(failure(2).find("\"state\": \"FAILED\""), std::string::npos) << failure(2);
  EXPECT_NE(failure(3).find("\"state\": \"TIMEOUT\""), std::string::npos) << failure(3);
  EXPECT_NE(failure(3).find("started\\n"), std::string::npos) << "the end of its log";
  EXPECT_NE(failure(4).find("\"state\": \"CANCELLED\""), std::string::npos) << failure(4);
  EXPECT_NE(failure(4).find("before it started"), std::string::npos) << failure(4);
  for (std::size_t t = 5; t < 8; ++t) EXPECT_FALSE(std::filesystem::exists(plan_[t].run_dir / "failed.json")) << t;
  // Once recorded, nothing more to do.
  EXPECT_EQ(record_slurm_outcomes(submission_, plan_, records), 0);
}

TEST_F(SlurmOutcomes, TasksStillQueuedOrRunningAreLeftAlone) {
  const std::vector<SlurmTaskRecord> records = {
      record("40", 0, "RUNNING"), record("40", 1, "PENDING"), record("40", 2, "PENDING"), record("40", 3, "COMPLETING"),
      record("40", 4, "PENDING"), record("50", 0, "PENDING"), record("50", 1, "PENDING"), record("50", 2, "PENDING")};
  EXPECT_EQ(record_slurm_outcomes(submission_, plan_, records), 0);
  for (const auto& job : plan_) EXPECT_EQ(run_state(job), RunState::kPending);
}

TEST_F(SlurmOutcomes, TheLatestSubmissionIsReadBack) {
  const auto read = latest_submission(dir_);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->number, 1);
  EXPECT_EQ(read->task_runs, submission_.task_runs);
  ASSERT_EQ(read->arrays.size(), 2u);
  EXPECT_EQ(read->arrays[1].job_id, "50");
  EXPECT_EQ(read->arrays[1].offset, 5u);
  EXPECT_EQ(read->job_ids(), (std::vector<std::string>{"40", "50", "60"}));
  EXPECT_EQ(jobs_of_tasks(*read, plan_, dir_)[6].spec(), plan_[6].spec());
  EXPECT_EQ(new_submission(dir_).number, 2);
  EXPECT_FALSE(latest_submission(dir_ / "elsewhere"));
}

}  // namespace
}  // namespace gnep::cosim
