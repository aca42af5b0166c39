// HTTP Digest (RFC 7616, compatible with RFC 2617 servers): header grammar and hashing.
#include "ptzcov/soap/http_digest.hpp"

#include <cstdio>

#include "ptzcov/soap/crypto.hpp"
#include "ptzcov/soap/xml.hpp"

namespace ptzcov::soap {
namespace {

bool is_tchar(char c) {
  if ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) return true;
  switch (c) {
    case '!':
    case '#':
    case '$':
    case '%':
    case '&':
    case '\'':
    case '*':
    case '+':
    case '-':
    case '.':
    case '^':
    case '_':
    case '`':
    case '|':
    case '~':
      return true;
    default:
      return false;
  }
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

// Cursor over a header value implementing the RFC 7230/7235 list grammar.
class Lexer {
 public:
  explicit Lexer(std::string_view s) : s_(s) {}
  void skip_ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
  }
  bool at_end() {
    skip_ws();
    return i_ >= s_.size();
  }
  bool peek(char c) {
    skip_ws();
    return i_ < s_.size() && s_[i_] == c;
  }
  bool eat(char c) {
    if (!peek(c)) return false;
    ++i_;
    return true;
  }
  std::string token() {
    skip_ws();
    const std::size_t b = i_;
    while (i_ < s_.size() && is_tchar(s_[i_])) ++i_;
    return std::string(s_.substr(b, i_ - b));
  }
  // token68 = 1*( ALPHA / DIGIT / "-" / "." / "_" / "~" / "+" / "/" ) *"="
  std::string token68() {
    skip_ws();
    const std::size_t b = i_;
    while (i_ < s_.size() && (is_tchar(s_[i_]) || s_[i_] == '/')) ++i_;
    while (i_ < s_.size() && s_[i_] == '=') ++i_;
    return std::string(s_.substr(b, i_ - b));
  }
  std::optional<std::string> quoted() {
    skip_ws();
    if (i_ >= s_.size() || s_[i_] != '"') return std::nullopt;
    ++i_;
    std::string out;
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return out;
      if (c == '\\') {
        if (i_ >= s_.size()) return std::nullopt;
        out += s_[i_++];
      } else {
        out += c;
      }
    }
    return std::nullopt;  // unterminated
  }
  std::size_t pos() const { return i_; }
  void seek(std::size_t p) { i_ = p; }

 private:
  std::string_view s_;
  std::size_t i_ = 0;
};

// Parses "name=value" (value token or quoted-string). Returns false without consuming if the
// next thing is not a parameter (it is then the next challenge's scheme).
bool parse_param(Lexer& lx, std::pair<std::string, std::string>& out, bool& error) {
  const std::size_t start = lx.pos();
  std::string name = lx.token();
  if (name.empty() || !lx.eat('=')) {
    lx.seek(start);
    return false;
  }
  if (lx.at_end() || lx.peek(',') || lx.peek('=')) {  // "abc==" is a token68, not a param
    lx.seek(start);
    return false;
  }
  if (lx.peek('"')) {
    auto v = lx.quoted();
    if (!v) {
      error = true;
      return false;
    }
    out = {lower(name), std::move(*v)};
  } else {
    std::string v = lx.token();
    if (v.empty()) {
      error = true;
      return false;
    }
    out = {lower(name), std::move(v)};
  }
  return true;
}

std::string hex_hash(DigestAlgorithm a, std::string_view data) {
  const bool sha = a == DigestAlgorithm::kSha256 || a == DigestAlgorithm::kSha256Sess;
  return to_hex(hash(sha ? HashAlgorithm::kSha256 : HashAlgorithm::kMd5, data));
}

bool has_control(std::string_view s) {
  for (const char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == '\x7f') return true;
  }
  return false;
}

bool is_sess(DigestAlgorithm a) {
  return a == DigestAlgorithm::kMd5Sess || a == DigestAlgorithm::kSha256Sess;
}

bool is_sha256(DigestAlgorithm a) {
  return a == DigestAlgorithm::kSha256 || a == DigestAlgorithm::kSha256Sess;
}

// Header values are quoted-strings: escape the two characters that need it.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\r' || c == '\n') continue;  // never allow header injection
    out += c;
  }
  out += '"';
  return out;
}

}  // namespace

const std::string* AuthChallenge::param(std::string_view name) const {
  for (const auto& [k, v] : params) {
    if (iequals(k, name)) return &v;
  }
  return nullptr;
}

std::optional<std::vector<AuthChallenge>> parse_www_authenticate(std::string_view header,
                                                                 std::string& error) {
  Lexer lx(header);
  std::vector<AuthChallenge> out;
  while (!lx.at_end()) {
    if (lx.eat(',')) continue;  // empty list elements are allowed
    AuthChallenge ch;
    ch.scheme = lx.token();
    if (ch.scheme.empty()) {
      error = "WWW-Authenticate: expected an auth scheme at offset " + std::to_string(lx.pos());
      return std::nullopt;
    }
    // Either token68, or a comma-separated list of auth-params, or nothing.
    bool first = true;
    while (!lx.at_end()) {
      std::pair<std::string, std::string> p;
      bool bad = false;
      if (parse_param(lx, p, bad)) {
        ch.params.push_back(std::move(p));
        first = false;
        if (!lx.eat(',')) break;
        continue;
      }
      if (bad) {
        error = "WWW-Authenticate: malformed parameter value in the " + ch.scheme + " challenge";
        return std::nullopt;
      }
      if (first && !lx.peek(',')) {
        const std::size_t before = lx.pos();
        std::string t68 = lx.token68();
        if (!t68.empty() && (lx.at_end() || lx.peek(','))) {
          ch.token68 = std::move(t68);
          lx.eat(',');
          break;
        }
        lx.seek(before);
      }
      break;  // the next token starts a new challenge
    }
    out.push_back(std::move(ch));
    if (!lx.at_end() && !lx.peek(',')) {
      // Anything left must be the next scheme; the loop's token() check reports junk.
      const std::size_t before = lx.pos();
      if (lx.token().empty()) {
        error = "WWW-Authenticate: unexpected character at offset " + std::to_string(before);
        return std::nullopt;
      }
      lx.seek(before);
    }
  }
  if (out.empty()) {
    error = "WWW-Authenticate: no challenge";
    return std::nullopt;
  }
  return out;
}

std::string_view to_string(DigestAlgorithm a) noexcept {
  switch (a) {
    case DigestAlgorithm::kMd5:
      return "MD5";
    case DigestAlgorithm::kMd5Sess:
      return "MD5-sess";
    case DigestAlgorithm::kSha256:
      return "SHA-256";
    case DigestAlgorithm::kSha256Sess:
      return "SHA-256-sess";
  }
  return "MD5";
}

std::optional<DigestAlgorithm> parse_digest_algorithm(std::string_view name) noexcept {
  name = trim(name);
  if (name.empty() || iequals(name, "MD5")) return DigestAlgorithm::kMd5;
  if (iequals(name, "MD5-sess")) return DigestAlgorithm::kMd5Sess;
  if (iequals(name, "SHA-256")) return DigestAlgorithm::kSha256;
  if (iequals(name, "SHA-256-sess")) return DigestAlgorithm::kSha256Sess;
  return std::nullopt;
}

std::optional<DigestChallenge> select_digest_challenge(const std::vector<AuthChallenge>& challenges,
                                                       std::string& error) {
  std::optional<DigestChallenge> best;
  auto rank = [](const DigestChallenge& d) {
    return 2 * (is_sha256(d.algorithm) ? 1 : 0) + (d.qop_auth ? 1 : 0);
  };
  error = "no Digest challenge we can answer";
  for (const auto& ch : challenges) {
    if (!iequals(ch.scheme, "Digest")) continue;
    const std::string* nonce = ch.param("nonce");
    if (nonce == nullptr) {
      error = "Digest challenge without a nonce";
      continue;
    }
    const std::string* alg = ch.param("algorithm");
    const auto algorithm = parse_digest_algorithm(alg ? *alg : "");
    if (!algorithm) {
      error = "unsupported Digest algorithm '" + *alg + "'";
      continue;
    }
    DigestChallenge d;
    d.nonce = *nonce;
    d.algorithm = *algorithm;
    if (const auto* r = ch.param("realm")) d.realm = *r;
    if (const auto* o = ch.param("opaque")) d.opaque = *o;
    if (const auto* s = ch.param("stale")) d.stale = iequals(trim(*s), "true");
    if (const auto* q = ch.param("qop")) {
      d.qop_present = true;
      // qop is a quoted comma list: "auth,auth-int" or "auth, auth-int".
      std::string_view rest = *q;
      while (!rest.empty()) {
        const auto comma = rest.find(',');
        if (iequals(trim(rest.substr(0, comma)), "auth")) d.qop_auth = true;
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
      }
      if (!d.qop_auth) {
        error = "Digest challenge offers only qop=auth-int";
        continue;
      }
    }
    // Control characters could only be echoed back by header injection; refuse the challenge.
    if (has_control(d.realm) || has_control(d.nonce) || has_control(d.opaque)) {
      error = "Digest challenge contains control characters";
      continue;
    }
    if (!best || rank(d) > rank(*best)) best = std::move(d);
  }
  if (best) error.clear();
  return best;
}

std::string describe_strength(const DigestChallenge& c) {
  return std::string(to_string(c.algorithm)) + (c.qop_auth ? " with qop=auth" : " without qop");
}

std::string weaker_than_sha256_auth(const DigestChallenge& c) {
  if (!is_sha256(c.algorithm)) {
    return "the camera offers only " + std::string(to_string(c.algorithm)) + " Digest";
  }
  if (!c.qop_auth)
    return "the camera offers " + std::string(to_string(c.algorithm)) + " Digest without qop=auth";
  return {};
}

std::string digest_downgrade(const DigestChallenge& before, const DigestChallenge& later) {
  const bool weaker_algorithm = is_sha256(before.algorithm) && !is_sha256(later.algorithm);
  const bool lost_qop = before.qop_auth && !later.qop_auth;
  if (!weaker_algorithm && !lost_qop) return {};
  return "the camera offered Digest " + describe_strength(before) + " before and now offers only " +
         describe_strength(later);
}

std::string digest_response(DigestAlgorithm algorithm, std::string_view username,
                            std::string_view realm, std::string_view password,
                            std::string_view method, std::string_view uri, std::string_view nonce,
                            std::string_view nc, std::string_view cnonce, std::string_view qop) {
  std::string a1 = std::string(username) + ":" + std::string(realm) + ":" + std::string(password);
  std::string ha1 = hex_hash(algorithm, a1);
  if (is_sess(algorithm)) {
    ha1 = hex_hash(algorithm, ha1 + ":" + std::string(nonce) + ":" + std::string(cnonce));
  }
  const std::string ha2 = hex_hash(algorithm, std::string(method) + ":" + std::string(uri));
  if (qop.empty()) {  // RFC 2069 compatibility: servers that send no qop
    return hex_hash(algorithm, ha1 + ":" + std::string(nonce) + ":" + ha2);
  }
  return hex_hash(algorithm, ha1 + ":" + std::string(nonce) + ":" + std::string(nc) + ":" +
                                 std::string(cnonce) + ":" + std::string(qop) + ":" + ha2);
}

std::string digest_authorization(const DigestChallenge& ch, std::string_view username,
                                 std::string_view password, std::string_view method,
                                 std::string_view uri, std::uint32_t nc, std::string cnonce) {
  if (cnonce.empty()) cnonce = to_hex(random_bytes(16));
  char nc_buf[16];
  std::snprintf(nc_buf, sizeof nc_buf, "%08x", nc);
  const std::string_view qop = ch.qop_auth ? "auth" : "";
  const std::string response = digest_response(ch.algorithm, username, ch.realm, password, method,
                                               uri, ch.nonce, nc_buf, cnonce, qop);
  std::string h = "Digest username=" + quote(username) + ", realm=" + quote(ch.realm) +
                  ", nonce=" + quote(ch.nonce) + ", uri=" + quote(uri) +
                  ", algorithm=" + std::string(to_string(ch.algorithm)) +
                  ", response=" + quote(response);
  if (!ch.opaque.empty()) h += ", opaque=" + quote(ch.opaque);
  if (!qop.empty()) {
    h += ", qop=auth, nc=" + std::string(nc_buf) + ", cnonce=" + quote(cnonce);
  } else if (is_sess(ch.algorithm)) {
    h += ", cnonce=" + quote(cnonce);  // -sess hashes the cnonce into HA1 even without qop
  }
  return h;
}

std::string make_digest_challenge(std::string_view realm, std::string_view nonce,
                                  DigestAlgorithm algorithm, std::string_view opaque, bool stale) {
  std::string h = "Digest realm=" + quote(realm) +
                  ", qop=\"auth\", algorithm=" + std::string(to_string(algorithm)) +
                  ", nonce=" + quote(nonce);
  if (!opaque.empty()) h += ", opaque=" + quote(opaque);
  if (stale) h += ", stale=true";
  return h;
}

std::optional<DigestAuthorization> parse_digest_authorization(std::string_view header,
                                                              std::string& error) {
  auto parsed = parse_www_authenticate(header, error);  // same credentials grammar
  if (!parsed) return std::nullopt;
  if (parsed->size() != 1 || !iequals((*parsed)[0].scheme, "Digest")) {
    error = "Authorization is not a single Digest credential";
    return std::nullopt;
  }
  const AuthChallenge& c = (*parsed)[0];
  DigestAuthorization a;
  auto get = [&](std::string_view name, std::string& out, bool required) {
    if (const auto* v = c.param(name)) {
      out = *v;
      return true;
    }
    if (required) error = "Digest Authorization lacks '" + std::string(name) + "'";
    return !required;
  };
  if (!get("username", a.username, true) || !get("realm", a.realm, true) ||
      !get("nonce", a.nonce, true) || !get("uri", a.uri, true) ||
      !get("response", a.response, true))
    return std::nullopt;
  get("cnonce", a.cnonce, false);
  get("opaque", a.opaque, false);
  get("qop", a.qop, false);
  get("nc", a.nc, false);
  std::string alg;
  get("algorithm", alg, false);
  const auto algorithm = parse_digest_algorithm(alg);
  if (!algorithm) {
    error = "unsupported Digest algorithm '" + alg + "'";
    return std::nullopt;
  }
  a.algorithm = *algorithm;
  if (!a.qop.empty() && (!iequals(a.qop, "auth") || a.nc.empty() || a.cnonce.empty())) {
    error = "Digest Authorization: qop=" + a.qop + " needs nc and cnonce (only auth supported)";
    return std::nullopt;
  }
  return a;
}

bool verify_digest_authorization(const DigestAuthorization& a, std::string_view method,
                                 std::string_view password) {
  const std::string expected = digest_response(a.algorithm, a.username, a.realm, password, method,
                                               a.uri, a.nonce, a.nc, a.cnonce, a.qop);
  return constant_time_equals(expected, lower(a.response));
}

}  // namespace ptzcov::soap
