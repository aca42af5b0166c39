// Hashes, hex, Base64 and secure random bytes (OpenSSL EVP) for WS-Security and HTTP Digest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ptzcov::soap {

using Bytes = std::vector<std::uint8_t>;

enum class HashAlgorithm { kMd5, kSha1, kSha256 };

Bytes hash(HashAlgorithm algorithm, std::string_view data);
inline Bytes md5(std::string_view data) {
  return hash(HashAlgorithm::kMd5, data);
}
inline Bytes sha1(std::string_view data) {
  return hash(HashAlgorithm::kSha1, data);
}
inline Bytes sha256(std::string_view data) {
  return hash(HashAlgorithm::kSha256, data);
}

std::string to_hex(const Bytes& bytes);  // lower case, as HTTP Digest wants
std::string base64_encode(std::string_view data);
inline std::string base64_encode(const Bytes& data) {
  return base64_encode(std::string_view(reinterpret_cast<const char*>(data.data()), data.size()));
}
// Strict RFC 4648 with padding; ASCII whitespace is skipped. nullopt on any other character.
std::optional<std::string> base64_decode(std::string_view text);

// Cryptographically secure (RAND_bytes); nonces must not be predictable.
Bytes random_bytes(std::size_t n);

// Compares in time independent of where the first difference is (digest verification).
bool constant_time_equals(std::string_view a, std::string_view b) noexcept;

inline std::string_view as_chars(const Bytes& b) {
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

}  // namespace ptzcov::soap
