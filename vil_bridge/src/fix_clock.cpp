#include "gnep/vil/fix_clock.h"

#include <cmath>
#include <ostream>

#include "gnep/core/input_error.h"

namespace gnep::vil {
namespace {

// The field errors of validate() name this.
constexpr const char* kWhat = "clock options";

}  // namespace

const char* to_string(ClockPolicy policy) {
  switch (policy) {
    case ClockPolicy::kAuto:
      return "auto";
    case ClockPolicy::kFix:
      return "fix";
    case ClockPolicy::kReceive:
      return "receive";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& out, ClockPolicy value) { return out << to_string(value); }

ClockPolicy parse_clock_policy(const std::string& text, const std::string& where) {
  for (ClockPolicy p : {ClockPolicy::kAuto, ClockPolicy::kFix, ClockPolicy::kReceive}) {
    if (text == to_string(p)) return p;
  }
  throw core::field_error("command line", where, "auto, fix or receive", "'" + text + "'");
}

void FixClockOptions::validate() const {
  core::require_field(kWhat, std::isfinite(window_s) && window_s > 0.0, "window_s", "a positive number of seconds",
                      window_s);
  core::require_field(kWhat, std::isfinite(jump_threshold_s) && jump_threshold_s > 0.0, "jump_threshold_s",
                      "a positive number of seconds", jump_threshold_s);
  core::require_field(kWhat, jump_confirm_fixes >= 1, "jump_confirm_fixes", "at least 1", jump_confirm_fixes);
}

FixClock::FixClock(FixClockOptions options) : options_(options) { options_.validate(); }

std::optional<double> FixClock::offset_s() const {
  switch (options_.policy) {
    case ClockPolicy::kFix:
      return 0.0;
    case ClockPolicy::kReceive:
      return std::nullopt;
    case ClockPolicy::kAuto:
      return estimate_s_;
  }
  return std::nullopt;
}

bool FixClock::take_jump() {
  const bool j = jumped_;
  jumped_ = false;
  return j;
}

void FixClock::record_change(double host_time_s, std::optional<double> from_s, double to_s) {
  ++change_count_;
  if (from_s) jumped_ = true;
  if (changes_.size() < options_.max_recorded_changes) changes_.push_back({host_time_s, from_s, to_s});
}

// A monotone deque: each sample evicts the later-received ones it undercuts,
// so the front is the window's minimum.
void FixClock::add_sample(Sample sample) {
  while (!window_.empty() && window_.back().delay_s >= sample.delay_s) window_.pop_back();
  window_.push_back(sample);
  while (window_.front().receive_s < sample.receive_s - options_.window_s) window_.pop_front();
}

double FixClock::to_host(double fix_time_s, double receive_time_s) {
  if (options_.policy == ClockPolicy::kFix) return fix_time_s;
  if (options_.policy == ClockPolicy::kReceive) return receive_time_s;
  // A time that is no time says nothing about the offset.
  if (!std::isfinite(fix_time_s) || !std::isfinite(receive_time_s)) return fix_time_s + estimate_s_.value_or(0.0);
  const Sample sample{receive_time_s, receive_time_s - fix_time_s};
  if (!estimate_s_) {
    add_sample(sample);
    estimate_s_ = sample.delay_s;
    record_change(receive_time_s, std::nullopt, *estimate_s_);
    return fix_time_s + *estimate_s_;
  }
  if (sample.delay_s > *estimate_s_ + options_.jump_threshold_s) {
    if (++above_streak_ >= options_.jump_confirm_fixes)
      window_.clear();
    else
      return fix_time_s + *estimate_s_;  // late, or the first fixes of a step: wait and see
  }
  above_streak_ = 0;
  add_sample(sample);
  const double previous = *estimate_s_;
  estimate_s_ = window_.front().delay_s;
  if (std::abs(*estimate_s_ - previous) > options_.jump_threshold_s) {
    record_change(receive_time_s, previous, *estimate_s_);
  }
  return fix_time_s + *estimate_s_;
}

}  // namespace gnep::vil
