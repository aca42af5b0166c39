// WS-Security UsernameToken Profile 1.0, PasswordDigest variant.
#include "ptzcov/soap/wsse.hpp"

#include <cstdio>
#include <ctime>

#include "ptzcov/soap/crypto.hpp"
#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/xml_writer.hpp"

namespace ptzcov::soap {
namespace {

bool read_int(std::string_view s, std::size_t pos, std::size_t len, int& out) {
  if (pos + len > s.size()) return false;
  int v = 0;
  for (std::size_t i = pos; i < pos + len; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
  }
  out = v;
  return true;
}

// Days since 1970-01-01 of a proleptic Gregorian date (Howard Hinnant's algorithm).
long long days_from_civil(int y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const int era = (y >= 0 ? y : y - 399) / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return static_cast<long long>(era) * 146097 + doe - 719468;
}

}  // namespace

std::string wsse_password_digest(std::string_view nonce_raw, std::string_view created,
                                 std::string_view password) {
  std::string input;
  input.reserve(nonce_raw.size() + created.size() + password.size());
  input.append(nonce_raw).append(created).append(password);
  return base64_encode(sha1(input));
}

std::string format_utc(std::chrono::system_clock::time_point t) {
  using namespace std::chrono;
  const auto ms = duration_cast<milliseconds>(t.time_since_epoch()).count();
  auto secs = static_cast<std::time_t>(ms / 1000);
  long long frac = ms % 1000;
  if (frac < 0) {
    frac += 1000;
    --secs;
  }
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03lldZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, frac);
  return buf;
}

std::optional<std::chrono::system_clock::time_point> parse_utc(std::string_view s) {
  s = trim(s);
  int y, mo, d, h, mi, sec;
  if (s.size() < 19 || s[4] != '-' || s[7] != '-' || (s[10] != 'T' && s[10] != 't') ||
      s[13] != ':' || s[16] != ':')
    return std::nullopt;
  if (!read_int(s, 0, 4, y) || !read_int(s, 5, 2, mo) || !read_int(s, 8, 2, d) ||
      !read_int(s, 11, 2, h) || !read_int(s, 14, 2, mi) || !read_int(s, 17, 2, sec))
    return std::nullopt;
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || sec > 60) return std::nullopt;
  // system_clock counts nanoseconds in 64 bits: about 1678..2262. Keep well inside it.
  if (y < 1900 || y > 2200) return std::nullopt;
  std::size_t pos = 19;
  long long millis = 0;
  if (pos < s.size() && s[pos] == '.') {
    ++pos;
    long long scale = 100;
    std::size_t digits = 0;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
      millis += (s[pos] - '0') * scale;
      scale /= 10;
      ++pos;
      ++digits;
    }
    if (digits == 0) return std::nullopt;
  }
  long long offset_s = 0;
  if (pos < s.size()) {
    if (s[pos] == 'Z' || s[pos] == 'z') {
      ++pos;
    } else if (s[pos] == '+' || s[pos] == '-') {
      int oh, om;
      if (pos + 6 > s.size() || s[pos + 3] != ':' || !read_int(s, pos + 1, 2, oh) ||
          !read_int(s, pos + 4, 2, om))
        return std::nullopt;
      offset_s = (oh * 3600 + om * 60) * (s[pos] == '+' ? 1 : -1);
      pos += 6;
    }
  }
  if (pos != s.size()) return std::nullopt;
  const long long secs = days_from_civil(y, mo, d) * 86400 + h * 3600 + mi * 60 + sec - offset_s;
  return std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::milliseconds(secs * 1000 + millis)));
}

UsernameToken make_username_token(std::string_view username, std::string_view password,
                                  std::chrono::system_clock::time_point created) {
  UsernameToken t;
  t.username = std::string(username);
  const Bytes nonce = random_bytes(16);
  t.nonce_b64 = base64_encode(nonce);
  t.created = format_utc(created);
  t.password_type = std::string(ns::kPasswordDigest);
  t.password = wsse_password_digest(as_chars(nonce), t.created, password);
  return t;
}

std::string security_header_xml(const UsernameToken& token) {
  XmlWriter w;
  w.open("wsse:Security")
      .attr("xmlns:wsse", ns::kWsse)
      .attr("xmlns:wsu", ns::kWsu)
      .attr("s:mustUnderstand", "1");  // "s" is bound by build_envelope()
  w.open("wsse:UsernameToken");
  w.leaf("wsse:Username", token.username);
  w.open("wsse:Password").attr("Type", token.password_type).text(token.password).close();
  w.open("wsse:Nonce").attr("EncodingType", ns::kBase64Binary).text(token.nonce_b64).close();
  w.leaf("wsu:Created", token.created);
  w.close().close();
  return w.take();
}

std::optional<UsernameToken> extract_username_token(const Element& envelope, std::string& error) {
  const Element header = envelope.child(kAnyNs, "Header");
  if (!header) {
    error = "no SOAP Header";
    return std::nullopt;
  }
  const Element security = header.child(ns::kWsse, "Security");
  if (!security) {
    error = "no wsse:Security header";
    return std::nullopt;
  }
  const Element ut = security.child(ns::kWsse, "UsernameToken");
  if (!ut) {
    error = "no wsse:UsernameToken in the Security header";
    return std::nullopt;
  }
  UsernameToken t;
  const Element user = ut.child(ns::kWsse, "Username");
  const Element pass = ut.child(ns::kWsse, "Password");
  if (!user || !pass) {
    error = user ? "UsernameToken has no Password" : "UsernameToken has no Username";
    return std::nullopt;
  }
  t.username = user.trimmed_text();
  t.password = pass.trimmed_text();
  t.password_type = pass.attr("Type").value_or(std::string(ns::kPasswordText));
  if (const Element nonce = ut.child(ns::kWsse, "Nonce")) t.nonce_b64 = nonce.trimmed_text();
  // Created belongs to wsu, but some clients put it in wsse; accept both.
  Element created = ut.child(ns::kWsu, "Created");
  if (!created) created = ut.child(ns::kWsse, "Created");
  if (created) t.created = created.trimmed_text();
  if (t.password_type == ns::kPasswordDigest && (t.nonce_b64.empty() || t.created.empty())) {
    error = "PasswordDigest needs both Nonce and Created";
    return std::nullopt;
  }
  return t;
}

bool verify_username_token(const UsernameToken& token, std::string_view password) {
  if (token.password_type == ns::kPasswordText) {
    return constant_time_equals(token.password, password);
  }
  if (token.password_type != ns::kPasswordDigest) return false;
  const auto nonce = base64_decode(token.nonce_b64);
  if (!nonce) return false;
  return constant_time_equals(wsse_password_digest(*nonce, token.created, password),
                              token.password);
}

}  // namespace ptzcov::soap
