#include "gnep/vil/replay_guard.h"

#include <cmath>

namespace gnep::vil {

ReplayGuard::ReplayGuard(ReplayOptions options) : options_(options) {}

DecodeStatus ReplayGuard::check(std::uint32_t sender_id, std::uint64_t sequence, double timestamp_s,
                                double receiver_now_s) const {
  // Written so that NaN in either time fails the check.
  if (!(receiver_now_s - timestamp_s <= options_.max_age_s)) return DecodeStatus::kStaleTimestamp;
  if (!(timestamp_s - receiver_now_s <= options_.max_lead_s)) return DecodeStatus::kFutureTimestamp;
  const auto it = senders_.find(sender_id);
  if (it == senders_.end()) {
    return senders_.size() >= options_.max_senders ? DecodeStatus::kTooManySenders : DecodeStatus::kOk;
  }
  const SenderState& s = it->second;
  if (sequence > s.newest) return DecodeStatus::kOk;
  if (sequence == s.newest) return DecodeStatus::kReplayed;
  const std::uint64_t below = s.newest - sequence;  // >= 1
  if (below <= kWindow && ((s.seen_below >> (below - 1)) & 1u) != 0) return DecodeStatus::kReplayed;
  return DecodeStatus::kOutOfOrder;
}

void ReplayGuard::accept(std::uint32_t sender_id, std::uint64_t sequence) {
  auto [it, inserted] = senders_.try_emplace(sender_id);
  SenderState& s = it->second;
  if (inserted) {
    s.newest = sequence;
    s.seen_below = 0;
    return;
  }
  if (sequence <= s.newest) return;  // check() would not have returned Ok
  const std::uint64_t shift = sequence - s.newest;
  // The previous newest becomes "shift below" the new one.
  if (shift > kWindow) {
    s.seen_below = 0;
  } else {
    s.seen_below = (shift == kWindow ? 0 : (s.seen_below << shift)) | (std::uint64_t{1} << (shift - 1));
  }
  s.newest = sequence;
}

DecodeStatus ReplayGuard::check_and_accept(std::uint32_t sender_id, std::uint64_t sequence, double timestamp_s,
                                           double receiver_now_s) {
  const DecodeStatus status = check(sender_id, sequence, timestamp_s, receiver_now_s);
  if (status == DecodeStatus::kOk) accept(sender_id, sequence);
  return status;
}

}  // namespace gnep::vil
