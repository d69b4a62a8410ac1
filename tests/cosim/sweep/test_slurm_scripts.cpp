// The job scripts and sbatch command lines of a Slurm submission.
#include "gnep/cosim/sweep/slurm_scripts.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

SlurmScriptContext context() {
  SlurmScriptContext c;
  c.program = "/opt/gnep/build/gnep-cosim";
  c.sweep_dir = "/shared/study";
  c.submission_dir = "/shared/study/slurm/3";
  c.slurm_bin_dir = "/opt/slurm/bin";
  c.slurm_conf = "/etc/slurm-test/slurm.conf";
  c.options.partition = "short";
  c.options.time = "0:30:00";
  c.options.mem = "2G";
  c.options.sbatch_args = {"--account=traffic", "--qos=low prio"};
  return c;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(SlurmScripts, TaskScriptAsksForTheResourcesAndRunsTheTaskInACleanEnvironment) {
  const std::string s = task_script(context());
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  for (const char* line :
       {"#SBATCH --partition=short\n", "#SBATCH --time=0:30:00\n", "#SBATCH --mem=2G\n", "#SBATCH --cpus-per-task=1\n",
        "#SBATCH --chdir=/shared/study\n", "#SBATCH --output=/shared/study/slurm/3/logs/task-%A_%a.log\n"}) {
    EXPECT_TRUE(has(s, line)) << line << s;
  }
  // #SBATCH lines count only before the first command.
  EXPECT_LT(s.rfind("#SBATCH"), s.find("set -eu"));
  EXPECT_TRUE(has(s, "exec /usr/bin/env -i \\\n")) << s;
  EXPECT_TRUE(has(s, "PATH=/opt/slurm/bin:/usr/local/bin:/usr/bin:/bin")) << s;
  EXPECT_TRUE(has(s, "SLURM_CONF=/etc/slurm-test/slurm.conf")) << s;
  EXPECT_TRUE(has(s, "index=$(( ${1:-0} + ${SLURM_ARRAY_TASK_ID:?")) << s;
  EXPECT_TRUE(has(s,
                  "/opt/gnep/build/gnep-cosim sweep-task --sweep /shared/study --tasks "
                  "/shared/study/slurm/3/tasks.tsv --index \"$index\"\n"))
      << s;
}

TEST(SlurmScripts, ResourcesNotGivenAreLeftToThePartition) {
  SlurmScriptContext c = context();
  c.options = SlurmOptions{};
  c.slurm_conf.clear();
  c.slurm_bin_dir = "/usr/bin";
  const std::string s = task_script(c);
  EXPECT_FALSE(has(s, "--partition") || has(s, "--time") || has(s, "--mem")) << s;
  EXPECT_FALSE(has(s, "SLURM_CONF=/")) << s;
  EXPECT_TRUE(has(s, "PATH=/usr/local/bin:/usr/bin:/bin ")) << "no folder twice: " << s;
}

TEST(SlurmScripts, CollectScriptRunsTheCollectStep) {
  SlurmScriptContext c = context();
  EXPECT_TRUE(has(collect_script(c), "/opt/gnep/build/gnep-cosim sweep-collect /shared/study\n"));
  c.figures = false;
  const std::string s = collect_script(c);
  EXPECT_TRUE(has(s, "sweep-collect /shared/study --no-figures\n")) << s;
  EXPECT_TRUE(has(s, "#SBATCH --output=/shared/study/slurm/3/logs/collect-%j.log\n")) << s;
}

TEST(SlurmScripts, SbatchArgumentsOfTheArraysAndTheCollectJob) {
  SlurmScriptContext c = context();
  c.options.max_running = 8;
  const SlurmArray second{"", 1001, 499};
  EXPECT_EQ(array_sbatch_args(c, second, "77"),
            (std::vector<std::string>{"--account=traffic", "--qos=low prio", "--array=0-498%8",
                                      "--dependency=afterany:77", "/shared/study/slurm/3/task.sbatch", "1001"}));
  c.options.max_running = 0;
  EXPECT_EQ(array_sbatch_args(c, {"", 0, 1}, "")[2], "--array=0-0");
  EXPECT_EQ(collect_sbatch_args(c, {{"77", 0, 1001}, {"78", 1001, 499}}),
            (std::vector<std::string>{"--account=traffic", "--qos=low prio", "--dependency=afterany:77:78",
                                      "/shared/study/slurm/3/collect.sbatch"}));
}

TEST(SlurmScripts, ShellQuoting) {
  EXPECT_EQ(shell_quote("/shared/study/task.sbatch"), "/shared/study/task.sbatch");
  EXPECT_EQ(shell_quote("--qos=low prio"), "'--qos=low prio'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_command({"sbatch", "--comment=a b"}), "sbatch '--comment=a b'");
}

}  // namespace
}  // namespace gnep::cosim
