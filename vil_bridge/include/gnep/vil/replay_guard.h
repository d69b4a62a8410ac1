#pragma once
// Replay protection for authenticated messages: a message is accepted only if
// its timestamp is within a window around the receiver's clock and its
// sequence number is newer than every one accepted before from the same
// sender. The tag check comes first (message_frame.h), so only authentic
// messages ever change this state: a forger cannot advance a sender's
// sequence number to lock it out.
//
// The sequence check alone stops replays for as long as the receiver runs;
// the timestamp window bounds what a recorded stream can do after the
// receiver restarted (and forgot its sequence numbers): only messages from
// the last max_age_s seconds would pass.
#include <cstddef>
#include <cstdint>
#include <map>

#include "gnep/vil/decode_status.h"

namespace gnep::vil {

struct ReplayOptions {
  // How far a timestamp may lag the receiver's clock. 1 s: a pose older than
  // twice the watchdog's silence limit (StreamWatchdogOptions::stale_after_s,
  // 0.5 s) is of no use to the bridge, while 1 s still leaves room for the
  // network delay plus the clock offset of two hosts that are not perfectly
  // synchronised (NTP on a LAN keeps it in the milliseconds).
  double max_age_s = 1.0;
  // How far a timestamp may lead the receiver's clock: only clock offset can
  // cause that, hence a tighter bound than max_age_s. A large lead would let a
  // recorded message outlive the window by that much.
  double max_lead_s = 0.5;
  // The bridge expects one car (one sender) and the car one bridge; a few
  // spare slots allow restarts with new sender ids. Bounds the state only
  // authentic senders can create.
  std::size_t max_senders = 16;
};

class ReplayGuard {
 public:
  explicit ReplayGuard(ReplayOptions options = {});

  // Ok, StaleTimestamp, FutureTimestamp, Replayed, OutOfOrder or
  // TooManySenders. Does not change any state.
  DecodeStatus check(std::uint32_t sender_id, std::uint64_t sequence, double timestamp_s, double receiver_now_s) const;
  // Records an accepted message; call only after check() returned Ok for it.
  void accept(std::uint32_t sender_id, std::uint64_t sequence);
  // check(), then accept() when it returned Ok.
  DecodeStatus check_and_accept(std::uint32_t sender_id, std::uint64_t sequence, double timestamp_s,
                                double receiver_now_s);

  std::size_t sender_count() const { return senders_.size(); }
  const ReplayOptions& options() const { return options_; }

  // How many sequence numbers below a sender's newest one are remembered as
  // "seen": older ones are reported as OutOfOrder since it cannot tell.
  static constexpr std::uint64_t kWindow = 64;

 private:
  struct SenderState {
    std::uint64_t newest = 0;
    // Bit i set: newest - 1 - i was accepted.
    std::uint64_t seen_below = 0;
  };

  ReplayOptions options_;
  std::map<std::uint32_t, SenderState> senders_;
};

}  // namespace gnep::vil
