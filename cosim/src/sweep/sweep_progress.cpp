#include "gnep/cosim/sweep/sweep_progress.h"

#include <unistd.h>

#include <cstdio>

namespace gnep::cosim {
namespace {

std::string clock_text(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
  return buffer;
}

}  // namespace

SweepProgress::SweepProgress(int total, int already_done)
    : total_(total),
      skipped_(already_done),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {
  if (skipped_ > 0) std::fprintf(stderr, "sweep: %d of %d runs already complete, skipped\n", skipped_, total_);
}

std::string SweepProgress::line() const {
  constexpr int kWidth = 30;
  const int finished = skipped_ + done_;
  const int filled = total_ > 0 ? kWidth * finished / total_ : kWidth;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int remaining = total_ - finished;
  // The ETA extrapolates from the runs done in this invocation only.
  const std::string eta = done_ > 0 ? clock_text(elapsed / done_ * remaining) : "--:--:--";
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "[%s%s] %d/%d done, %d failed, elapsed %s, ETA %s",
                std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), finished, total_, failed_,
                clock_text(elapsed).c_str(), eta.c_str());
  return buffer;
}

void SweepProgress::run_finished(bool ok, const std::string& label) {
  ++done_;
  if (!ok) ++failed_;
  if (terminal_) {
    if (!ok) std::fprintf(stderr, "\r\033[Ksweep: FAILED %s\n", label.c_str());
    redraw();
  } else {
    std::fprintf(stderr, "%s  %s %s\n", line().c_str(), ok ? "ok" : "FAILED", label.c_str());
  }
}

void SweepProgress::redraw() {
  if (terminal_) std::fprintf(stderr, "\r\033[K%s", line().c_str());
}

void SweepProgress::finish() {
  if (terminal_) std::fprintf(stderr, "\r\033[K%s\n", line().c_str());
}

}  // namespace gnep::cosim
