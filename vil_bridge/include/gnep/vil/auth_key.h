#pragma once
// The shared secret that authenticates the pose and command messages
// (HMAC-SHA256, RFC 2104), how it is read from a key file, and the MAC itself.
//
// Key file format: hexadecimal digits (upper or lower case), any whitespace
// between them ignored, lines whose first non-blank character is '#' are
// comments. At least kMinKeyBytes bytes. Generate one with
//   openssl rand -hex 32 > vil.key && chmod 600 vil.key
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gnep::vil {

// RFC 2104 section 3: keys shorter than the hash output (32 bytes for SHA-256)
// weaken the MAC; NIST SP 800-107 asks for a key at least as strong as the
// security level wanted (256 bits here).
inline constexpr std::size_t kMinKeyBytes = 32;
// Longer keys are hashed down to 32 bytes by HMAC anyway; the cap only bounds
// what a key file may hold.
inline constexpr std::size_t kMaxKeyBytes = 1024;
inline constexpr std::size_t kTagBytes = 32;  // HMAC-SHA256 output, sent in full

using AuthTag = std::array<std::uint8_t, kTagBytes>;

class AuthKey {
 public:
  // Throws std::invalid_argument when bytes.size() is outside
  // [kMinKeyBytes, kMaxKeyBytes].
  explicit AuthKey(std::vector<std::uint8_t> bytes);
  AuthKey(const AuthKey&) = default;
  AuthKey& operator=(const AuthKey&) = default;
  AuthKey(AuthKey&&) = default;
  AuthKey& operator=(AuthKey&&) = default;
  ~AuthKey();  // overwrites the key bytes (OPENSSL_cleanse)

  std::size_t size() const { return bytes_.size(); }
  const std::uint8_t* data() const { return bytes_.data(); }

 private:
  std::vector<std::uint8_t> bytes_;
};

// Parses the key file format above. `where` names the source in errors
// (a file name). Throws core::InputError, e.g.
//   "vil.key:2: field 'key': expected hexadecimal digits, got 'z' (column 7)"
//   "vil.key: field 'key': expected at least 32 bytes (64 hex digits), got 16 bytes"
AuthKey parse_auth_key_hex(const std::string& text, const std::string& where);

// Reads and parses a key file; throws core::InputError naming the file when it
// cannot be read or is malformed.
AuthKey load_auth_key(const std::filesystem::path& file);

// HMAC-SHA256 of data[0, size) under key.
AuthTag hmac_sha256(const AuthKey& key, const std::uint8_t* data, std::size_t size);

// Constant-time comparison (CRYPTO_memcmp): the time taken does not depend on
// where the tags differ, so a forger cannot learn a valid tag byte by byte.
bool tags_equal(const std::uint8_t* a, const std::uint8_t* b);

}  // namespace gnep::vil
