#pragma once
// SIGINT and SIGTERM as a request to stop, for the loops that run or wait
// for a sweep's runs: they finish what they must (stop children, keep what
// is written) instead of dying mid-write.
#include <csignal>

namespace gnep::cosim {

// Installs the handlers for its lifetime and restores the old ones.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Whether SIGINT or SIGTERM arrived since construction.
  static bool requested();

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

}  // namespace gnep::cosim
