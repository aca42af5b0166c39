// WS-Security UsernameToken with PasswordDigest: building the client header, verifying on a server.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include "ptzcov/soap/xml.hpp"

namespace ptzcov::soap {

// Base64(SHA1(nonce_raw + created + password)), nonce_raw being the decoded nonce bytes.
std::string wsse_password_digest(std::string_view nonce_raw, std::string_view created,
                                 std::string_view password);

// "2026-12-13T15:06:20.000Z": the Created format ONVIF devices accept.
std::string format_utc(std::chrono::system_clock::time_point t);
// Parses xs:dateTime in UTC ("Z" or no zone; "+hh:mm" offsets applied). nullopt on bad input.
std::optional<std::chrono::system_clock::time_point> parse_utc(std::string_view text);

struct UsernameToken {
  std::string username;
  std::string password;       // the digest (or the clear text when password_type says so)
  std::string password_type;  // ns::kPasswordDigest or ns::kPasswordText
  std::string nonce_b64;
  std::string created;
};

// Fresh 16-byte nonce; created is the camera's clock, not ours (see OnvifCamera).
UsernameToken make_username_token(std::string_view username, std::string_view password,
                                  std::chrono::system_clock::time_point created);
// The <wsse:Security> element, namespaces declared on it, ready for the SOAP Header.
std::string security_header_xml(const UsernameToken& token);

// Server side. Finds Header/Security/UsernameToken in a parsed envelope; nullopt (with the
// reason in error) when absent or malformed.
std::optional<UsernameToken> extract_username_token(const Element& envelope, std::string& error);
// Checks the digest (or text password) only; staleness of Created and nonce replay are the
// caller's policy.
bool verify_username_token(const UsernameToken& token, std::string_view password);

}  // namespace ptzcov::soap
