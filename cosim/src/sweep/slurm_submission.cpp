#include "gnep/cosim/sweep/slurm_submission.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "gnep/core/input_error.h"
#include "gnep/cosim/output/atomic_file.h"
#include "gnep/cosim/sweep/sweep_runs.h"

namespace gnep::cosim {
namespace {

const char* kTaskMapHeader =
    "# task index <TAB> run folder (relative to the sweep directory); written by gnep-cosim sweep --engine slurm\n";

std::optional<int> submission_number(const std::filesystem::path& dir) {
  const std::string name = dir.filename().string();
  if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return std::stoi(name);
}

int latest_number(const std::filesystem::path& slurm_dir) {
  int latest = 0;
  if (!std::filesystem::is_directory(slurm_dir)) return 0;
  for (const auto& entry : std::filesystem::directory_iterator(slurm_dir)) {
    if (auto n = submission_number(entry.path()); n && entry.is_directory()) latest = std::max(latest, *n);
  }
  return latest;
}

nlohmann::json slurm_fields(const SlurmTaskRecord& record, const std::string& note) {
  nlohmann::json slurm = {
      {"state", record.state}, {"array_job_id", record.array_job_id}, {"array_task_id", record.array_task_id}};
  if (!record.job_id.empty() && record.job_id != record.array_job_id) slurm["job_id"] = record.job_id;
  if (!record.exit_code.empty()) slurm["exit_code"] = record.exit_code;
  if (!record.reason.empty() && record.reason != "None") slurm["reason"] = record.reason;
  if (!note.empty()) slurm["note"] = note;
  return slurm;
}

// Adds Slurm's view to the task's own failed.json, or writes one for a task
// that left nothing. Returns whether it wrote.
bool record_outcome(const SweepJob& job, const SlurmTaskRecord& record, const std::string& note) {
  const auto file = job.run_dir / "failed.json";
  auto failure = read_json(file);
  if (failure && failure->is_object() && failure->value("job", nlohmann::json()) == job.spec()) {
    if ((*failure).contains("slurm") && (*failure)["slurm"].contains("state")) return false;
    nlohmann::json slurm = slurm_fields(record, note);
    if ((*failure).contains("slurm") && (*failure)["slurm"].is_object())
      (*failure)["slurm"].update(slurm);
    else
      (*failure)["slurm"] = slurm;
    write_file_atomically(file, failure->dump(2) + "\n");
    return true;
  }
  std::filesystem::create_directories(job.run_dir);
  record_failure(job, ProcessOutcome{}, {{"slurm", slurm_fields(record, note)}});
  return true;
}

// A task of an array that Slurm still knows but has no record of: Slurm
// drops the record of an array task cancelled while pending, and purges
// finished tasks' records MinJobAge after they end.
bool record_missing_task(const SweepJob& job, const SlurmArray& array, int task) {
  if (std::filesystem::exists(job.run_dir / "failed.json")) return false;  // it ran and said why it failed
  SlurmTaskRecord gone;
  gone.array_job_id = array.job_id;
  gone.array_task_id = task;
  if (std::filesystem::exists(job.run_dir / "run.log")) {
    gone.state = "UNKNOWN";
    return record_outcome(job, gone, "it started (run.log) and left no result; Slurm has no record of it any more");
  }
  gone.state = "CANCELLED";
  return record_outcome(job, gone, "cancelled before it started: Slurm keeps no record of such a task");
}

}  // namespace

std::vector<SlurmArray> split_into_arrays(std::size_t tasks, std::size_t max_array_size) {
  const std::size_t size = std::max<std::size_t>(max_array_size, 1);
  std::vector<SlurmArray> arrays;
  for (std::size_t offset = 0; offset < tasks; offset += size) {
    SlurmArray a;
    a.offset = offset;
    a.count = std::min(size, tasks - offset);
    arrays.push_back(a);
  }
  return arrays;
}

std::vector<std::string> SlurmSubmission::job_ids() const {
  std::vector<std::string> ids;
  for (const auto& a : arrays) {
    if (!a.job_id.empty()) ids.push_back(a.job_id);
  }
  if (!collect_job_id.empty()) ids.push_back(collect_job_id);
  return ids;
}

std::string format_task_map(const std::vector<std::filesystem::path>& task_runs) {
  std::string text = kTaskMapHeader;
  for (std::size_t i = 0; i < task_runs.size(); ++i) text += std::to_string(i) + "\t" + task_runs[i].string() + "\n";
  return text;
}

std::vector<std::filesystem::path> parse_task_map(const std::string& text, const std::string& where) {
  std::vector<std::filesystem::path> runs;
  std::stringstream in(text);
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    const std::string at = where + ":" + std::to_string(line_number);
    const auto tab = line.find('\t');
    const std::string index = line.substr(0, tab);
    if (tab == std::string::npos || index != std::to_string(runs.size())) {
      throw core::field_error(at, "task index", "'" + std::to_string(runs.size()) + "<TAB>RUN_FOLDER'",
                              "'" + line + "'");
    }
    const std::filesystem::path run = line.substr(tab + 1);
    if (run.empty() || run.is_absolute()) {
      throw core::field_error(at, "run folder", "a folder relative to the sweep directory", "'" + run.string() + "'");
    }
    runs.push_back(run);
  }
  return runs;
}

std::vector<std::filesystem::path> read_task_map(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw core::InputError(file.string() + ": cannot read the task map");
  std::stringstream text;
  text << in.rdbuf();
  return parse_task_map(text.str(), file.string());
}

SlurmSubmission new_submission(const std::filesystem::path& sweep_dir) {
  SlurmSubmission s;
  s.number = latest_number(sweep_dir / "slurm") + 1;
  s.dir = sweep_dir / "slurm" / std::to_string(s.number);
  std::filesystem::create_directories(s.dir / "logs");
  return s;
}

void write_submission_jobs(const SlurmSubmission& s) {
  nlohmann::json arrays = nlohmann::json::array();
  for (const auto& a : s.arrays) arrays.push_back({{"job_id", a.job_id}, {"offset", a.offset}, {"count", a.count}});
  const nlohmann::json jobs = {
      {"arrays", arrays}, {"collect_job_id", s.collect_job_id}, {"sbatch_commands", s.commands}};
  write_file_atomically(s.jobs_file(), jobs.dump(2) + "\n");
}

std::optional<SlurmSubmission> latest_submission(const std::filesystem::path& sweep_dir) {
  const int number = latest_number(sweep_dir / "slurm");
  if (number == 0) return std::nullopt;
  SlurmSubmission s;
  s.number = number;
  s.dir = sweep_dir / "slurm" / std::to_string(number);
  s.task_runs = read_task_map(s.task_map_file());
  const auto jobs = read_json(s.jobs_file());
  if (!jobs) return s;  // the submission stopped before sbatch answered
  try {
    for (const auto& a : jobs->at("arrays")) {
      s.arrays.push_back(
          {a.at("job_id").get<std::string>(), a.at("offset").get<std::size_t>(), a.at("count").get<std::size_t>()});
    }
    s.collect_job_id = jobs->at("collect_job_id").get<std::string>();
    s.commands = jobs->at("sbatch_commands").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(s.jobs_file().string() + ": not a submission record: " + e.what());
  }
  return s;
}

std::vector<SweepJob> jobs_of_tasks(const SlurmSubmission& submission, const std::vector<SweepJob>& plan,
                                    const std::filesystem::path& sweep_dir) {
  std::map<std::filesystem::path, const SweepJob*> by_folder;
  for (const auto& job : plan) by_folder[job.run_dir.lexically_relative(sweep_dir)] = &job;
  std::vector<SweepJob> jobs;
  for (const auto& run : submission.task_runs) {
    auto it = by_folder.find(run);
    if (it == by_folder.end()) {
      throw core::InputError(submission.task_map_file().string() + ": run folder " + run.string() +
                             " is not in the plan of " + (sweep_dir / "sweep.json").string() +
                             " (was the sweep changed after it was submitted?)");
    }
    jobs.push_back(*it->second);
  }
  return jobs;
}

int record_slurm_outcomes(const SlurmSubmission& submission, const std::vector<SweepJob>& task_jobs,
                          const std::vector<SlurmTaskRecord>& records) {
  int written = 0;
  for (const auto& array : submission.arrays) {
    std::map<int, const SlurmTaskRecord*> by_task;
    for (const auto& r : records) {
      if (r.array_job_id == array.job_id) by_task[r.array_task_id] = &r;
    }
    if (by_task.empty()) continue;  // Slurm has forgotten this array
    for (std::size_t k = 0; k < array.count && array.offset + k < task_jobs.size(); ++k) {
      const SweepJob& job = task_jobs[array.offset + k];
      if (complete_result(job)) continue;
      auto it = by_task.find(static_cast<int>(k));
      if (it == by_task.end()) {
        written += record_missing_task(job, array, static_cast<int>(k));
      } else if (is_final_slurm_state(it->second->state)) {
        written += record_outcome(job, *it->second, "");
      }
    }
  }
  return written;
}

std::vector<SlurmTaskRecord> submission_records(const SlurmSubmission& submission) {
  std::vector<SlurmTaskRecord> records;
  for (const auto& a : submission.arrays) {
    if (a.job_id.empty()) continue;
    const auto r = slurm_job_records(a.job_id);
    records.insert(records.end(), r.begin(), r.end());
  }
  return records;
}

}  // namespace gnep::cosim
