#include "gnep/vil/vil_clock.h"

#include <time.h>

namespace gnep::vil {
namespace {

double read(clockid_t clock) {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

double wall_clock_s() { return read(CLOCK_REALTIME); }
double monotonic_clock_s() { return read(CLOCK_MONOTONIC); }

}  // namespace gnep::vil
