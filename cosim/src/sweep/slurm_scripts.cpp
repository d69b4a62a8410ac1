#include "gnep/cosim/sweep/slurm_scripts.h"

#include <algorithm>
#include <cctype>

namespace gnep::cosim {
namespace {

// A run is one single-threaded process (libsumo embedded, the planner
// serial), and so is the collect step.
constexpr int kCpusPerTask = 1;

// The jobs' PATH besides Slurm's own folder: Debian's, where python3 (the
// figures) and the system tools are. The programs themselves are absolute.
const char* kSystemPath = "/usr/local/bin:/usr/bin:/bin";

std::string resource_lines(const SlurmScriptContext& c, const std::string& job_name, const std::string& log_file) {
  std::string lines = "#SBATCH --job-name=" + job_name + "\n" + "#SBATCH --output=" + log_file + "\n" +
                      "#SBATCH --chdir=" + c.sweep_dir.string() + "\n" + "#SBATCH --ntasks=1\n" +
                      "#SBATCH --cpus-per-task=" + std::to_string(kCpusPerTask) + "\n";
  if (!c.options.partition.empty()) lines += "#SBATCH --partition=" + c.options.partition + "\n";
  if (!c.options.time.empty()) lines += "#SBATCH --time=" + c.options.time + "\n";
  if (!c.options.mem.empty()) lines += "#SBATCH --mem=" + c.options.mem + "\n";
  return lines;
}

// The environment of the program the script starts, one VAR=value per line.
std::string environment_lines(const SlurmScriptContext& c) {
  std::string path = kSystemPath;
  const std::string system_path = std::string(":") + kSystemPath + ":";
  if (!c.slurm_bin_dir.empty() && system_path.find(":" + c.slurm_bin_dir + ":") == std::string::npos) {
    path = c.slurm_bin_dir + ":" + path;
  }
  std::string lines = "  PATH=" + shell_quote(path) +
                      " \\\n  LC_ALL=C \\\n  MPLCONFIGDIR=" + shell_quote((c.submission_dir / "matplotlib").string()) +
                      " \\\n";
  if (!c.slurm_conf.empty()) lines += "  SLURM_CONF=" + shell_quote(c.slurm_conf) + " \\\n";
  if (!c.sumo_home.empty()) lines += "  SUMO_HOME=" + shell_quote(c.sumo_home) + " \\\n";
  for (const char* v : {"SLURM_JOB_ID", "SLURM_ARRAY_JOB_ID", "SLURM_ARRAY_TASK_ID"}) {
    lines += std::string("  ") + v + "=\"${" + v + ":-}\" \\\n";
  }
  return lines;
}

std::string sweep_name(const SlurmScriptContext& c) { return c.sweep_dir.filename().string(); }

}  // namespace

std::filesystem::path task_script_file(const SlurmScriptContext& c) { return c.submission_dir / "task.sbatch"; }
std::filesystem::path collect_script_file(const SlurmScriptContext& c) { return c.submission_dir / "collect.sbatch"; }

std::string task_script(const SlurmScriptContext& c) {
  const std::string tasks = (c.submission_dir / "tasks.tsv").string();
  return "#!/bin/bash\n"
         "# One run of the sweep in " +
         c.sweep_dir.string() +
         ": array task K runs the run\n"
         "# on line K + OFFSET of " +
         tasks +
         "\n"
         "# (OFFSET, the script's argument, is 0 unless the sweep is split into several\n"
         "# arrays). The run writes into its folder under runs/; a failure leaves\n"
         "# failed.json there.\n"
         "#\n"
         "# Written by gnep-cosim sweep --engine slurm, which submits it with\n"
         "#   sbatch --array=0-(COUNT-1)[%N] " +
         task_script_file(c).string() +
         " OFFSET\n"
         "# (the exact commands are in jobs.json). To run task K by hand on a machine\n"
         "# that sees the sweep directory:\n"
         "#   SLURM_ARRAY_TASK_ID=K bash " +
         task_script_file(c).string() + "\n" +
         resource_lines(c, "gnep-sweep-" + sweep_name(c), (c.submission_dir / "logs" / "task-%A_%a.log").string()) +
         "set -eu\n"
         "index=$(( ${1:-0} + ${SLURM_ARRAY_TASK_ID:?is not set: submit with sbatch --array, or set it to run a task "
         "by hand} ))\n"
         "# The run sees this environment only.\n"
         "exec /usr/bin/env -i \\\n" +
         environment_lines(c) + "  " + shell_quote(c.program) + " sweep-task --sweep " +
         shell_quote(c.sweep_dir.string()) + " --tasks " + shell_quote(tasks) + " --index \"$index\"\n";
}

std::string collect_script(const SlurmScriptContext& c) {
  return "#!/bin/bash\n"
         "# The collect step of the sweep in " +
         c.sweep_dir.string() +
         ": after every array\n"
         "# task has ended (however it ended), it records Slurm's state in the failed.json\n"
         "# of tasks that left no result, and writes table.md, table.csv and the\n"
         "# figures, as the local engine does.\n"
         "#\n"
         "# Written by gnep-cosim sweep --engine slurm, which submits it with\n"
         "#   sbatch --dependency=afterany:ARRAY_JOB_ID " +
         collect_script_file(c).string() +
         "\n"
         "# By hand: bash " +
         collect_script_file(c).string() + "\n" +
         resource_lines(c, "gnep-collect-" + sweep_name(c), (c.submission_dir / "logs" / "collect-%j.log").string()) +
         "set -eu\n"
         "exec /usr/bin/env -i \\\n" +
         environment_lines(c) + "  " + shell_quote(c.program) + " sweep-collect " + shell_quote(c.sweep_dir.string()) +
         (c.figures ? "" : " --no-figures") + "\n";
}

std::vector<std::string> array_sbatch_args(const SlurmScriptContext& c, const SlurmArray& array,
                                           const std::string& after) {
  std::vector<std::string> args = c.options.sbatch_args;
  std::string range = "--array=0-" + std::to_string(array.count - 1);
  if (c.options.max_running > 0) range += "%" + std::to_string(c.options.max_running);
  args.push_back(range);
  if (!after.empty()) args.push_back("--dependency=afterany:" + after);
  args.push_back(task_script_file(c).string());
  args.push_back(std::to_string(array.offset));
  return args;
}

std::vector<std::string> collect_sbatch_args(const SlurmScriptContext& c, const std::vector<SlurmArray>& arrays) {
  std::vector<std::string> args = c.options.sbatch_args;
  std::string dependency = "--dependency=afterany";
  for (const auto& a : arrays) dependency += ":" + a.job_id;
  args.push_back(dependency);
  args.push_back(collect_script_file(c).string());
  return args;
}

std::string shell_quote(const std::string& text) {
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || std::string("/._-+=:,%@").find(ch) != std::string::npos;
  });
  if (plain) return text;
  std::string quoted = "'";
  for (char ch : text) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return quoted + "'";
}

std::string shell_command(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) line += (line.empty() ? "" : " ") + shell_quote(a);
  return line;
}

}  // namespace gnep::cosim
