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
#include <vector>

#include "fuzz_support.h"
#include "gnep/vil/auth_key.h"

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

}  // namespace gnep::fuzz
