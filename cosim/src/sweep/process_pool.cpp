#include "gnep/cosim/sweep/process_pool.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <exception>
#include <map>
#include <stdexcept>
#include <thread>

#include "gnep/cosim/sweep/stop_signals.h"

extern char** environ;

namespace gnep::cosim {
namespace {

pid_t spawn(const ProcessSpec& spec) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, spec.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("cannot start " + spec.argv[0] + ": " + std::strerror(error));
  return pid;
}

ProcessOutcome outcome_of(int status, double wall_time_s) {
  ProcessOutcome outcome;
  outcome.wall_time_s = wall_time_s;
  if (WIFEXITED(status)) outcome.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  return outcome;
}

}  // namespace

bool ProcessPool::run(const std::vector<ProcessSpec>& specs, const OnDone& on_done, const OnTick& on_tick) {
  using Clock = std::chrono::steady_clock;
  const StopSignals stop_signals;
  struct Running {
    std::size_t index;
    Clock::time_point started;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  // A job that cannot start ends the starting, not the children already
  // running: they are waited for as usual, so that none is left unreaped
  // and their outcomes (a sweep's finished runs) still reach on_done.
  std::exception_ptr start_failure;
  auto last_tick = Clock::now();
  while ((next < specs.size() && !start_failure) || !running.empty()) {
    if (StopSignals::requested()) {
      for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
      for (const auto& [pid, r] : running) ::waitpid(pid, nullptr, 0);
      if (start_failure) std::rethrow_exception(start_failure);
      return false;
    }
    while (!start_failure && next < specs.size() && static_cast<int>(running.size()) < max_parallel_) {
      try {
        running[spawn(specs[next])] = {next, Clock::now()};
        ++next;
      } catch (const std::runtime_error&) {
        start_failure = std::current_exception();
      }
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const Running r = running[pid];
      running.erase(pid);
      on_done(r.index, outcome_of(status, std::chrono::duration<double>(Clock::now() - r.started).count()));
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (Clock::now() - last_tick > std::chrono::milliseconds(200)) {
      on_tick();
      last_tick = Clock::now();
    }
  }
  if (start_failure) std::rethrow_exception(start_failure);
  on_tick();
  return true;
}

}  // namespace gnep::cosim
