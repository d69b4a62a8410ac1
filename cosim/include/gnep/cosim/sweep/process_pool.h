#pragma once
// Runs programs as child processes, a bounded number at a time: a sweep's
// runs each need a process of their own (libsumo holds one simulation per
// process). stdin is /dev/null; stdout and stderr go to a log file per child.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace gnep::cosim {

struct ProcessSpec {
  std::vector<std::string> argv;  // argv[0] is the program's path
  std::filesystem::path log_file;
};

struct ProcessOutcome {
  int exit_status = -1;  // when it exited
  int signal = 0;        // when a signal ended it
  double wall_time_s = 0.0;
  bool ok() const { return signal == 0 && exit_status == 0; }
};

class ProcessPool {
 public:
  using OnDone = std::function<void(std::size_t index, const ProcessOutcome&)>;
  using OnTick = std::function<void()>;

  explicit ProcessPool(int max_parallel) : max_parallel_(max_parallel < 1 ? 1 : max_parallel) {}

  // Runs every spec, calling on_done as each child ends and on_tick about
  // five times a second. SIGINT or SIGTERM stop it: the running children get
  // SIGTERM, are waited for, and run() returns false. A job that cannot
  // start (std::runtime_error naming its program) starts no more: the
  // children already running are waited for, on_done called for each, and
  // then the error is thrown.
  bool run(const std::vector<ProcessSpec>& specs, const OnDone& on_done, const OnTick& on_tick);

 private:
  int max_parallel_;
};

}  // namespace gnep::cosim
