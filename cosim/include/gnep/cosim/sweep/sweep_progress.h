#pragma once
// The sweep's progress line on stderr: done/total, failures, elapsed, ETA.
// On a terminal it redraws one line; otherwise it prints a line per finished run.
#include <chrono>
#include <string>

namespace gnep::cosim {

class SweepProgress {
 public:
  SweepProgress(int total, int already_done);
  void run_finished(bool ok, const std::string& label);
  void redraw();
  void finish();
  int failed() const { return failed_; }

 private:
  std::string line() const;

  int total_;
  int skipped_;
  int done_ = 0;
  int failed_ = 0;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gnep::cosim
