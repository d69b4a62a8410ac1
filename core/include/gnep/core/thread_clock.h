// The calling thread's CPU time. Unlike the wall clock it does not
// count the time the thread waits for a core, so solve times measured on a
// machine shared with other work stay comparable.
#pragma once

#include <ctime>

namespace gnep::core {

inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace gnep::core
