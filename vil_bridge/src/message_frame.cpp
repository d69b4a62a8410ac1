#include "gnep/vil/message_frame.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gnep/vil/byte_order.h"
#include "gnep/vil/vil_clock.h"

namespace gnep::vil {

std::vector<std::uint8_t> seal_frame(const AuthKey& key, const FrameHeader& header,
                                     const std::vector<std::uint8_t>& payload) {
  if (payload.size() > kMaxPayloadBytes) {
    throw std::invalid_argument("message payload of " + std::to_string(payload.size()) +
                                " bytes exceeds the maximum of " + std::to_string(kMaxPayloadBytes));
  }
  ByteWriter w;
  w.bytes(kFrameMagic, sizeof kFrameMagic);
  w.u8(kProtocolVersion);
  w.u8(static_cast<std::uint8_t>(header.type));
  w.u16(static_cast<std::uint16_t>(payload.size()));
  w.u32(header.sender_id);
  w.u64(header.sequence);
  w.f64(header.timestamp_s);
  w.bytes(payload.data(), payload.size());
  const AuthTag tag = hmac_sha256(key, w.data().data(), w.size());
  w.bytes(tag.data(), tag.size());
  return w.take();
}

DecodeStatus open_frame(const AuthKey& key, const std::uint8_t* data, std::size_t size, MessageType expected,
                        PayloadLengthRule rule, OpenedFrame& out) {
  if (data == nullptr) size = 0;
  for (std::size_t i = 0; i < sizeof kFrameMagic; ++i) {
    if (i >= size) return DecodeStatus::kTruncated;
    if (data[i] != kFrameMagic[i]) return DecodeStatus::kBadMagic;
  }
  if (size < 5) return DecodeStatus::kTruncated;
  if (data[4] != kProtocolVersion) return DecodeStatus::kUnsupportedVersion;
  if (size < 6) return DecodeStatus::kTruncated;
  if (data[5] != static_cast<std::uint8_t>(expected)) return DecodeStatus::kWrongType;
  if (size < 8) return DecodeStatus::kTruncated;
  const std::size_t payload_bytes = (std::size_t{data[6]} << 8) | data[7];
  if (payload_bytes > kMaxPayloadBytes || (rule != nullptr && !rule(payload_bytes))) {
    return DecodeStatus::kBadLength;
  }
  const std::size_t frame_bytes = kFrameHeaderBytes + payload_bytes + kTagBytes;
  if (size < frame_bytes) return DecodeStatus::kTruncated;
  if (size > frame_bytes) return DecodeStatus::kBadLength;

  const std::size_t signed_bytes = kFrameHeaderBytes + payload_bytes;
  const AuthTag tag = hmac_sha256(key, data, signed_bytes);
  if (!tags_equal(tag.data(), data + signed_bytes)) return DecodeStatus::kBadTag;

  ByteReader r(data + 8, kFrameHeaderBytes - 8);
  FrameHeader header;
  header.type = expected;
  r.u32(header.sender_id);
  r.u64(header.sequence);
  r.f64(header.timestamp_s);
  if (!std::isfinite(header.timestamp_s) || header.timestamp_s <= 0.0) return DecodeStatus::kInvalidValue;

  out.header = header;
  out.payload = data + kFrameHeaderBytes;
  out.payload_bytes = payload_bytes;
  return DecodeStatus::kOk;
}

std::uint64_t first_sequence_from_clock() { return static_cast<std::uint64_t>(std::llround(wall_clock_s() * 1e6)); }

}  // namespace gnep::vil
