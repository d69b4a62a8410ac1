#pragma once
// The sender and receiver halves every message type shares, so that the pose
// and command messages differ only in their payloads: a sender owns a key,
// an id and its sequence numbers; a receiver runs the checks of a sealed
// frame in one fixed order and counts every outcome.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "gnep/vil/auth_key.h"
#include "gnep/vil/decode_status.h"
#include "gnep/vil/message_frame.h"
#include "gnep/vil/replay_guard.h"

namespace gnep::vil {

// One sender id and its own sequence numbers under one key.
class SealedSender {
 public:
  SealedSender(AuthKey key, std::uint32_t sender_id, std::uint64_t first_sequence = first_sequence_from_clock())
      : key_(std::move(key)), sender_id_(sender_id), sequence_(first_sequence) {}

  std::uint64_t next_sequence() const { return sequence_.peek(); }
  std::uint32_t sender_id() const { return sender_id_; }

 protected:
  // seal(key, sender_id, sequence) builds the frame. The number is used up
  // only when seal returns: a message refused for its values (seal throws)
  // leaves no gap the receiver could mistake for loss.
  template <typename Seal>
  std::vector<std::uint8_t> seal_next(Seal seal) {
    std::vector<std::uint8_t> bytes = seal(key_, sender_id_, sequence_.peek());
    sequence_.next();
    return bytes;
  }

 private:
  AuthKey key_;
  std::uint32_t sender_id_;
  SequenceCounter sequence_;
};

// A receiver of one message type. Wire describes how that type travels:
//   using Message = ...;                      what decode fills
//   static constexpr MessageType kType;       the frame's type byte
//   static bool payload_length(std::size_t);  the payload lengths it allows
//   static DecodeStatus parse(const OpenedFrame&, Message&);
//       the payload and the header into a Message whose values are all
//       valid: Ok, else InvalidValue (or BadLength when the payload's own
//       counts disagree with its length)
// Checks every datagram (frame, tag, values, freshness, replay; in that
// order) and counts the outcome. Never throws on any input bytes.
template <typename Wire>
class SealedDecoder {
 public:
  using Message = typename Wire::Message;

  explicit SealedDecoder(AuthKey key, ReplayOptions options = {}) : key_(std::move(key)), guard_(options) {}

  // receiver_now_s: the receiver's wall clock (vil_clock.h), seconds since
  // the Unix epoch. `out` is written only when the result is Ok.
  DecodeStatus decode(const std::uint8_t* data, std::size_t size, double receiver_now_s, Message& out) {
    OpenedFrame frame;
    Message message;
    DecodeStatus status = open_frame(key_, data, size, Wire::kType, &Wire::payload_length, frame);
    if (status == DecodeStatus::kOk) status = Wire::parse(frame, message);
    if (status == DecodeStatus::kOk) {
      status = guard_.check_and_accept(frame.header.sender_id, frame.header.sequence, frame.header.timestamp_s,
                                       receiver_now_s);
    }
    counters_.record(status);
    if (status == DecodeStatus::kOk) out = std::move(message);
    return status;
  }
  DecodeStatus decode(const std::vector<std::uint8_t>& datagram, double receiver_now_s, Message& out) {
    return decode(datagram.data(), datagram.size(), receiver_now_s, out);
  }

  const DropCounters& counters() const { return counters_; }

 private:
  AuthKey key_;
  ReplayGuard guard_;
  DropCounters counters_;
};

}  // namespace gnep::vil
