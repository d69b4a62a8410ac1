#include "gnep/vil/byte_order.h"

#include <cstring>
#include <limits>

namespace gnep::vil {

static_assert(std::numeric_limits<double>::is_iec559 && sizeof(double) == 8,
              "the wire format carries IEEE 754 binary64 doubles");

namespace {

void put(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

void ByteWriter::u8(std::uint8_t v) { bytes_.push_back(v); }
void ByteWriter::u16(std::uint16_t v) { put(bytes_, v, 2); }
void ByteWriter::u32(std::uint32_t v) { put(bytes_, v, 4); }
void ByteWriter::u64(std::uint64_t v) { put(bytes_, v, 8); }
void ByteWriter::f64(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  put(bytes_, bits, 8);
}
void ByteWriter::bytes(const std::uint8_t* data, std::size_t size) { bytes_.insert(bytes_.end(), data, data + size); }

bool ByteReader::take(std::size_t n, std::uint64_t& v) {
  if (remaining() < n) return false;
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < n; ++i) value = (value << 8) | data_[offset_ + i];
  offset_ += n;
  v = value;
  return true;
}

bool ByteReader::u8(std::uint8_t& v) {
  std::uint64_t x;
  if (!take(1, x)) return false;
  v = static_cast<std::uint8_t>(x);
  return true;
}
bool ByteReader::u16(std::uint16_t& v) {
  std::uint64_t x;
  if (!take(2, x)) return false;
  v = static_cast<std::uint16_t>(x);
  return true;
}
bool ByteReader::u32(std::uint32_t& v) {
  std::uint64_t x;
  if (!take(4, x)) return false;
  v = static_cast<std::uint32_t>(x);
  return true;
}
bool ByteReader::u64(std::uint64_t& v) { return take(8, v); }
bool ByteReader::f64(double& v) {
  std::uint64_t bits;
  if (!take(8, bits)) return false;
  std::memcpy(&v, &bits, sizeof v);
  return true;
}

}  // namespace gnep::vil
