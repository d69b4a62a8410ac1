#include "gnep/vil/pose_rate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gnep/core/input_error.h"

namespace gnep::vil {
namespace {

// The field errors of validate() name this.
constexpr const char* kWhat = "pose rate options";

// A relative margin for the comparison with the bound: 17 m/s * 0.5 s is the
// bound itself and must pass whatever the rounding.
constexpr double kBoundTolerance = 1e-9;

}  // namespace

void PoseRateOptions::validate() const {
  core::require_field(kWhat, window_intervals >= 1, "window_intervals", "at least 1",
                      static_cast<double>(window_intervals));
  core::require_field(kWhat, min_intervals >= 1 && min_intervals <= window_intervals, "min_intervals",
                      "1 to window_intervals", static_cast<double>(min_intervals));
  core::require_field(kWhat, std::isfinite(same_epoch_s) && same_epoch_s >= 0.0, "same_epoch_s", "a non-negative time",
                      same_epoch_s);
  core::require_field(kWhat, std::isfinite(floor_s) && floor_s > 0.0, "floor_s", "a positive time", floor_s);
  core::require_field(kWhat, tolerated_losses >= 0, "tolerated_losses", "0 or more", tolerated_losses);
  core::require_field(kWhat, std::isfinite(top_speed_mps) && top_speed_mps > 0.0, "top_speed_mps", "a positive speed",
                      top_speed_mps);
  core::require_field(kWhat, std::isfinite(max_prediction_m) && max_prediction_m > 0.0, "max_prediction_m",
                      "a positive distance", max_prediction_m);
}

GhostBudget ghost_budget(double period_s, const PoseRateOptions& o) {
  GhostBudget b;
  b.period_s = period_s;
  b.rate_hz = 1.0 / period_s;
  b.stale_after_s = std::max(o.floor_s, (1.0 + o.tolerated_losses) * period_s);
  b.between_fixes_m = o.top_speed_mps * period_s;
  b.worst_prediction_m = o.top_speed_mps * b.stale_after_s;
  b.safe = b.worst_prediction_m <= o.max_prediction_m * (1.0 + kBoundTolerance);
  return b;
}

std::string describe_budget(const GhostBudget& b, const PoseRateOptions& o) {
  char line[320];
  std::snprintf(line, sizeof line,
                "pose stream at %.1f Hz (one fix every %.3f s, from the fix times): stale after %.2f s of silence; "
                "at the top speed of %.1f m/s the ghost is predicted %.1f m between fixes and at most %.1f m past "
                "its last fix (bound %.1f m, --max-prediction-m)",
                b.rate_hz, b.period_s, b.stale_after_s, o.top_speed_mps, b.between_fixes_m, b.worst_prediction_m,
                o.max_prediction_m);
  return line;
}

std::string refusal_text(const GhostBudget& b, const PoseRateOptions& o, std::size_t fixes, double seconds) {
  // The slowest rate whose worst prediction keeps to the bound.
  const double slowest_hz = (1.0 + o.tolerated_losses) * o.top_speed_mps / o.max_prediction_m;
  char line[400];
  std::snprintf(line, sizeof line,
                "pose stream: %.1f Hz (one fix every %.3f s, %zu fixes in %.1f s) is too slow for a safe ghost: until "
                "it is called stale (after %.2f s) the ghost would be predicted up to %.1f m past its last fix at "
                "the top speed of %.1f m/s, more than %.1f m (--max-prediction-m); use %.1f Hz or more, or "
                "--max-prediction-m %.1f to run anyway",
                b.rate_hz, b.period_s, fixes, seconds, b.stale_after_s, b.worst_prediction_m, o.top_speed_mps,
                o.max_prediction_m, slowest_hz, std::ceil(b.worst_prediction_m * 10.0) / 10.0);
  return line;
}

PoseRateEstimator::PoseRateEstimator(PoseRateOptions options) : options_(options) { options_.validate(); }

void PoseRateEstimator::add(double fix_time_s) {
  if (!std::isfinite(fix_time_s)) return;
  ++fixes_;
  if (last_fix_s_) {
    const double dt = fix_time_s - *last_fix_s_;
    // The same epoch again: no interval. A fix before the last (the source's
    // clock stepped back) starts the intervals afresh from it.
    if (std::abs(dt) <= options_.same_epoch_s) return;
    if (dt > 0.0) {
      window_.push_back(dt);
      ++intervals_;
      if (window_.size() > options_.window_intervals) window_.pop_front();
    }
  }
  last_fix_s_ = fix_time_s;
}

std::optional<double> PoseRateEstimator::period_s() const {
  if (window_.size() < options_.min_intervals) return std::nullopt;
  return *std::min_element(window_.begin(), window_.end());
}

}  // namespace gnep::vil
