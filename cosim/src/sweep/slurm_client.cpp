#include "gnep/cosim/sweep/slurm_client.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "gnep/cosim/sweep/captured_command.h"

namespace gnep::cosim {
namespace {

// Slurm's own default MaxArraySize (slurm.conf(5)).
constexpr std::size_t kDefaultMaxArraySize = 1001;

// The value of KEY=VALUE among space-separated fields; empty when absent.
std::string field(const std::string& line, const std::string& key) {
  const std::string needle = key + "=";
  for (std::size_t pos = line.find(needle); pos != std::string::npos; pos = line.find(needle, pos + 1)) {
    if (pos != 0 && line[pos - 1] != ' ') continue;
    const std::size_t start = pos + needle.size();
    return line.substr(start, line.find(' ', start) - start);
  }
  return "";
}

std::string trimmed(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

std::string one_line(const CapturedOutput& r) {
  std::string message = trimmed(r.err.empty() ? r.out : r.err);
  std::replace(message.begin(), message.end(), '\n', ' ');
  return message;
}

CapturedOutput run_slurm(const std::vector<std::string>& argv) {
  CapturedOutput r = run_captured(argv);
  if (!r.started) {
    throw SlurmError("cannot run " + argv[0] + ": " + r.error +
                     " (Slurm's client commands, Debian package slurm-client, must be on PATH)");
  }
  return r;
}

bool unknown_job(const CapturedOutput& r) { return r.err.find("Invalid job id") != std::string::npos; }

int parse_index(const std::string& text) {
  if (text.empty() || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw std::invalid_argument("not an array task id: '" + text + "'");
  }
  return std::stoi(text);
}

}  // namespace

std::vector<int> parse_array_task_ids(const std::string& spec) {
  const std::string ids = spec.substr(0, spec.find('%'));  // "%N" is the throttle
  std::vector<int> out;
  std::stringstream in(ids);
  for (std::string part; std::getline(in, part, ',');) {
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      out.push_back(parse_index(part));
      continue;
    }
    const auto colon = part.find(':');  // "0-9:2": a step
    const int first = parse_index(part.substr(0, dash));
    const int last =
        parse_index(part.substr(dash + 1, colon == std::string::npos ? std::string::npos : colon - dash - 1));
    const int step = colon == std::string::npos ? 1 : parse_index(part.substr(colon + 1));
    if (last < first || step < 1) throw std::invalid_argument("not an array task range: '" + part + "'");
    for (int i = first; i <= last; i += step) out.push_back(i);
  }
  if (out.empty()) throw std::invalid_argument("no array task ids in '" + spec + "'");
  return out;
}

std::vector<SlurmTaskRecord> parse_scontrol_jobs(const std::string& text) {
  std::vector<SlurmTaskRecord> records;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (field(line, "JobId").empty()) continue;
    const std::string tasks = field(line, "ArrayTaskId");
    SlurmTaskRecord base;
    base.array_job_id = field(line, "ArrayJobId");
    base.job_id = field(line, "JobId");
    base.state = field(line, "JobState");
    base.exit_code = field(line, "ExitCode");
    base.reason = field(line, "Reason");
    if (tasks.empty() || tasks == "N/A") {  // not an array task
      records.push_back(base);
      continue;
    }
    for (int id : parse_array_task_ids(tasks)) {
      records.push_back(base);
      records.back().array_task_id = id;
    }
  }
  return records;
}

bool is_final_slurm_state(const std::string& state) {
  static const std::vector<std::string> final_states = {"COMPLETED",     "CANCELLED",   "FAILED",    "TIMEOUT",
                                                        "OUT_OF_MEMORY", "NODE_FAIL",   "PREEMPTED", "BOOT_FAIL",
                                                        "DEADLINE",      "SPECIAL_EXIT"};
  return std::find(final_states.begin(), final_states.end(), state) != final_states.end();
}

std::string parse_sbatch_job_id(const std::string& out) {
  const std::string id = trimmed(out).substr(0, trimmed(out).find(';'));
  if (id.empty() || !std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw SlurmError("sbatch printed no job id: '" + trimmed(out) + "'");
  }
  return id;
}

std::optional<std::size_t> parse_max_array_size(const std::string& show_config) {
  std::stringstream in(show_config);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MaxArraySize", 0) != 0) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    try {
      return static_cast<std::size_t>(std::stoul(trimmed(line.substr(eq + 1))));
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

std::vector<SlurmQueued> parse_squeue(const std::string& text) {
  std::vector<SlurmQueued> queued;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::stringstream fields(line);
    std::string id, state;
    if (!(fields >> id >> state)) continue;
    SlurmQueued q;
    q.state = state;
    const auto underscore = id.find('_');
    q.job_id = id.substr(0, underscore);
    if (underscore != std::string::npos) {
      try {
        q.array_task_id = parse_index(id.substr(underscore + 1));
      } catch (const std::invalid_argument&) {
        q.array_task_id = -1;  // "12_[3-7]": squeue without -r; not asked for
      }
    }
    queued.push_back(q);
  }
  return queued;
}

std::string slurm_submit(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  const CapturedOutput r = run_slurm(argv);
  if (!r.ok()) throw SlurmError("sbatch failed: " + one_line(r));
  return parse_sbatch_job_id(r.out);
}

std::vector<SlurmTaskRecord> slurm_job_records(const std::string& job_id) {
  const CapturedOutput r = run_slurm({"scontrol", "-o", "show", "job", job_id});
  if (!r.ok()) {
    if (unknown_job(r)) return {};
    throw SlurmError("scontrol show job " + job_id + " failed: " + one_line(r));
  }
  try {
    return parse_scontrol_jobs(r.out);
  } catch (const std::invalid_argument& e) {
    throw SlurmError("scontrol show job " + job_id + ": " + e.what());
  }
}

std::optional<std::vector<SlurmQueued>> slurm_queued(const std::vector<std::string>& job_ids) {
  std::string ids;
  for (const auto& id : job_ids) ids += (ids.empty() ? "" : ",") + id;
  const CapturedOutput r = run_slurm({"squeue", "--noheader", "--array", "--jobs=" + ids, "--format=%i %T"});
  if (r.ok()) return parse_squeue(r.out);
  if (unknown_job(r)) return std::vector<SlurmQueued>{};
  return std::nullopt;
}

std::size_t slurm_max_array_size() {
  const CapturedOutput r = run_slurm({"scontrol", "show", "config"});
  if (!r.ok()) throw SlurmError("scontrol show config failed: " + one_line(r));
  return parse_max_array_size(r.out).value_or(kDefaultMaxArraySize);
}

std::string slurm_bin_dir() {
  const char* path = std::getenv("PATH");
  std::stringstream in(path ? path : "");
  for (std::string dir; std::getline(in, dir, ':');) {
    if (!dir.empty() && ::access((std::filesystem::path(dir) / "sbatch").c_str(), X_OK) == 0) {
      return std::filesystem::absolute(dir).lexically_normal().string();
    }
  }
  return "";
}

}  // namespace gnep::cosim
