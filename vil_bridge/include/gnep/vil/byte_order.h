#pragma once
// Big-endian ("network byte order") writing and bounds-checked reading of the
// integers and IEEE 754 binary64 doubles that make up the wire messages
// (PROTOCOL.md). A double goes on the wire as its 64-bit pattern, big-endian.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gnep::vil {

class ByteWriter {
 public:
  void u8(std::uint8_t v);
  void u16(std::uint16_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void f64(double v);
  void bytes(const std::uint8_t* data, std::size_t size);

  std::size_t size() const { return bytes_.size(); }
  const std::vector<std::uint8_t>& data() const { return bytes_; }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

// Every read returns false (and leaves `v` untouched) when fewer bytes remain
// than the value needs; it never reads past `size`.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool u8(std::uint8_t& v);
  bool u16(std::uint16_t& v);
  bool u32(std::uint32_t& v);
  bool u64(std::uint64_t& v);
  bool f64(double& v);

  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return size_ - offset_; }

 private:
  bool take(std::size_t n, std::uint64_t& v);

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

}  // namespace gnep::vil
