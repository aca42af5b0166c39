// TLS helpers for the API tests: a throwaway self-signed certificate (OpenSSL, in process) and
// HTTPS / WSS clients that accept it.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "client.hpp"

namespace ptzcov::api_test {

// Writes cert.pem and key.pem (P-256, CN and SAN 127.0.0.1, valid for a day) into `dir`.
void write_self_signed(const std::filesystem::path& dir);

// One HTTPS request; nothing when the TLS handshake or the exchange fails.
std::optional<HttpReply> tls_request(unsigned short port, const std::string& method,
                                     const std::string& target, const Headers& headers = {},
                                     std::chrono::milliseconds timeout = 20s);

// The first message of a WSS stream, offering `protocols`; nothing when refused.
std::optional<std::string> wss_first_message(unsigned short port,
                                             const std::vector<std::string>& protocols,
                                             std::chrono::milliseconds timeout = 20s);

}  // namespace ptzcov::api_test
