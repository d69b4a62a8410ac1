#pragma once
// What every harness of tests/fuzz/ shares: how an invariant fails (a
// message naming it, then abort(), which libFuzzer reports as a crash and
// saves the input for), and a reader that takes typed values off the front
// of the fuzzer's bytes, so that a seed is written field by field
// (make_seeds.py).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

namespace gnep::fuzz {

[[noreturn]] inline void invariant_broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz: invariant broken: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

inline void require(bool holds, const char* what, const std::string& detail = {}) {
  if (!holds) invariant_broken(what, detail);
}

// Every harness's LLVMFuzzerTestOneInput: `run` on the input, where an
// exception that escapes is itself a broken invariant (`what_may_throw` says
// what the harness's run lets through, as its message).
template <class Run>
int run_guarded(Run run, const std::uint8_t* data, std::size_t size, const char* what_may_throw = "nothing throws") {
  try {
    run(data, size);
  } catch (const std::exception& e) {
    invariant_broken(what_may_throw, e.what());
  }
  return 0;
}

// Bit-for-bit equality: a round trip must keep -0.0 and every payload bit.
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Big-endian values off the front; once the bytes run out every read gives
// zero (the harness then works on what it has).
class InputReader {
 public:
  InputReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint64_t uint(std::size_t bytes) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < bytes; ++i) v = (v << 8) | (offset_ < size_ ? data_[offset_++] : 0u);
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(uint(2)); }
  double f64() {
    const std::uint64_t bits = uint(8);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  // Up to n bytes (fewer when the input ends), as a pointer into the input.
  const std::uint8_t* take(std::size_t n, std::size_t& got) {
    got = n < remaining() ? n : remaining();
    const std::uint8_t* p = data_ + offset_;
    offset_ += got;
    return p;
  }
  std::size_t remaining() const { return size_ - offset_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

}  // namespace gnep::fuzz
