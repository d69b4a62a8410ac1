#pragma once
// The input of the message harnesses (fuzz_pose_decoder.cpp,
// fuzz_command_decoder.cpp): the receiver's clock (f64), then records, each a
// kind byte, a length (u16) and that many bytes. Kind bit 0 clear: the bytes
// are a datagram as received ("raw"). Set: they are a frame without its
// tag, and the valid HMAC is appended ("sealed"), so that mutations of the
// header and payload get past the tag check to the value checks and the
// replay guard.
//
// The key is 0x00, 0x01, ..., 0x1f; make_seeds.py seals the raw seeds with
// it, so that they are authentic too.
#include <cstddef>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "fuzz_support.h"
#include "gnep/vil/auth_key.h"
#include "gnep/vil/decode_status.h"

namespace gnep::fuzz {

inline vil::AuthKey harness_key() {
  std::vector<std::uint8_t> bytes(vil::kMinKeyBytes);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i);
  return vil::AuthKey(bytes);
}

// Calls on_datagram(datagram) for each record, after the clock was read
// into now_s.
template <typename OnDatagram>
void each_datagram(InputReader& in, const vil::AuthKey& key, OnDatagram on_datagram) {
  while (in.remaining() > 0) {
    const bool sealed = in.u8() & 1u;
    std::size_t got = 0;
    const std::uint8_t* bytes = in.take(in.u16(), got);
    std::vector<std::uint8_t> datagram(bytes, bytes + got);
    if (sealed) {
      const vil::AuthTag tag = vil::hmac_sha256(key, datagram.data(), datagram.size());
      datagram.insert(datagram.end(), tag.begin(), tag.end());
    }
    on_datagram(datagram);
  }
}

// The invariants both decoder harnesses check on a stream of datagrams: an
// accepted message is valid (check_valid(message)), no (sender, sequence) is
// accepted twice, the round trip holds (check_round_trip(message, datagram)),
// the same datagram again is Replayed, and the decoder counts every decode
// once and every acceptance once.
template <class Message, class Decoder, class CheckValid, class CheckRoundTrip>
void check_decoder_stream(InputReader& in, const vil::AuthKey& key, Decoder& decoder, double now_s,
                          CheckValid check_valid, CheckRoundTrip check_round_trip) {
  std::set<std::pair<std::uint32_t, std::uint64_t>> accepted;
  std::uint64_t decodes = 0, oks = 0;
  each_datagram(in, key, [&](const std::vector<std::uint8_t>& datagram) {
    Message m;
    const vil::DecodeStatus status = decoder.decode(datagram, now_s, m);
    ++decodes;
    if (status != vil::DecodeStatus::kOk) return;
    ++oks;
    check_valid(m);
    require(accepted.insert({m.sender_id, m.sequence}).second, "no (sender, sequence) is accepted twice");
    check_round_trip(m, datagram);
    Message replayed;
    ++decodes;
    require(decoder.decode(datagram, now_s, replayed) == vil::DecodeStatus::kReplayed,
            "the same datagram again is Replayed");
  });
  require(decoder.counters().total() == decodes, "every datagram is counted once");
  require(decoder.counters().accepted() == oks, "accepted counts the accepted datagrams");
}

}  // namespace gnep::fuzz
