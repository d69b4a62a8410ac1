#include "gnep/vil/auth_key.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "gnep/core/input_error.h"

namespace gnep::vil {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string shown(char c) {
  if (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f) {
    return std::string("'") + c + "'";
  }
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "byte 0x%02x", static_cast<unsigned char>(c));
  return buffer;
}

}  // namespace

AuthKey::AuthKey(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {
  if (bytes_.size() < kMinKeyBytes || bytes_.size() > kMaxKeyBytes) {
    const std::size_t n = bytes_.size();
    OPENSSL_cleanse(bytes_.data(), bytes_.size());
    throw std::invalid_argument("authentication key: expected " + std::to_string(kMinKeyBytes) + " to " +
                                std::to_string(kMaxKeyBytes) + " bytes, got " + std::to_string(n));
  }
}

AuthKey::~AuthKey() {
  if (!bytes_.empty()) OPENSSL_cleanse(bytes_.data(), bytes_.size());
}

AuthKey parse_auth_key_hex(const std::string& text, const std::string& where) {
  std::vector<std::uint8_t> bytes;
  int pending = -1;  // high nibble waiting for its low nibble
  std::size_t line = 1;
  std::size_t column = 0;
  bool line_has_content = false;
  bool in_comment = false;
  for (char c : text) {
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      line_has_content = false;
      in_comment = false;
      continue;
    }
    if (in_comment) continue;
    if (is_blank(c)) continue;
    if (c == '#' && !line_has_content) {
      in_comment = true;
      continue;
    }
    line_has_content = true;
    const int v = hex_value(c);
    if (v < 0) {
      OPENSSL_cleanse(bytes.data(), bytes.size());
      throw core::field_error(where + ":" + std::to_string(line), "key", "hexadecimal digits",
                              shown(c) + " (column " + std::to_string(column) + ")");
    }
    if (pending < 0) {
      pending = v;
    } else {
      bytes.push_back(static_cast<std::uint8_t>(pending * 16 + v));
      pending = -1;
    }
    if (bytes.size() > kMaxKeyBytes) {
      OPENSSL_cleanse(bytes.data(), bytes.size());
      throw core::field_error(where, "key", "at most " + std::to_string(kMaxKeyBytes) + " bytes", "more");
    }
  }
  if (pending >= 0) {
    OPENSSL_cleanse(bytes.data(), bytes.size());
    throw core::field_error(where, "key", "an even number of hexadecimal digits (two per byte)", "an odd number");
  }
  if (bytes.size() < kMinKeyBytes) {
    const std::size_t n = bytes.size();
    OPENSSL_cleanse(bytes.data(), bytes.size());
    throw core::field_error(
        where, "key",
        "at least " + std::to_string(kMinKeyBytes) + " bytes (" + std::to_string(2 * kMinKeyBytes) + " hex digits)",
        std::to_string(n) + " bytes");
  }
  return AuthKey(std::move(bytes));
}

AuthKey load_auth_key(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw core::InputError(file.string() + ": cannot read key file: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw core::InputError(file.string() + ": cannot read key file");
  std::string contents = text.str();
  try {
    AuthKey key = parse_auth_key_hex(contents, file.string());
    OPENSSL_cleanse(contents.data(), contents.size());
    return key;
  } catch (...) {
    OPENSSL_cleanse(contents.data(), contents.size());
    throw;
  }
}

AuthTag hmac_sha256(const AuthKey& key, const std::uint8_t* data, std::size_t size) {
  AuthTag tag{};
  unsigned int length = 0;
  // HMAC() (one-shot) is part of OpenSSL 3's non-deprecated API.
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), data, size, tag.data(), &length) == nullptr ||
      length != kTagBytes) {
    throw std::runtime_error("HMAC-SHA256 failed in libcrypto");
  }
  return tag;
}

bool tags_equal(const std::uint8_t* a, const std::uint8_t* b) { return CRYPTO_memcmp(a, b, kTagBytes) == 0; }

}  // namespace gnep::vil
