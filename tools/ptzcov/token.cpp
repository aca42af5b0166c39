// ptzcov token: new, list and revoke the API tokens of the daemon's token file, which keeps
// their SHA-256 hashes only; a new token is shown once and never stored.
#include <sys/random.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"
#include "guarded.hpp"
#include "ptzcov/cli/args.hpp"
#include "ptzcov/daemon/tokens.hpp"
#include "ptzcov/soap/crypto.hpp"
#include "token_file.hpp"

namespace ptzcov::cli {
namespace {

constexpr const char* kUsage =
    "usage: ptzcov token new --role ROLE [--id ID] [--file F]\n"
    "       ptzcov token list [--file F]\n"
    "       ptzcov token revoke ID [--file F]\n"
    "\n"
    "Manages the API tokens of ptzcovd's token file (default /etc/ptzcov/tokens), which holds\n"
    "lines \"ROLE sha256:HASH ID\": the hash of each token, never the token.\n"
    "  new     makes a token of 32 random bytes (the kernel's getrandom), prints it once on\n"
    "          stdout (base64url, 43 characters: keep it, it cannot be shown again) and appends\n"
    "          its hash line. ROLE: viewer (reads), operator (also density, events, scan,\n"
    "          pause), admin (also config, cameras, obstacles). --id ID names it for revoke:\n"
    "          1-64 characters of [A-Za-z0-9_.-], default the hash's first 12 hex digits.\n"
    "  list    prints ROLE, ID and the hash's first 12 hex digits per token (plain: an old\n"
    "          \"ROLE TOKEN\" line, the token at rest; replace it with a new one).\n"
    "  revoke  removes the token with that ID.\n"
    "The file is replaced atomically, keeping its mode and owner (a new file is 0640). ptzcovd\n"
    "reads it at start and on SIGHUP: run `systemctl reload ptzcovd` after new or revoke.\n"
    "Exit 0, or 2 with one line on stderr naming the option or the file's line (the file is then\n"
    "unchanged).\n";

constexpr const char* kDefaultFile = "/etc/ptzcov/tokens";

std::string random_token() {
  std::uint8_t bytes[32];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw TokenFileError(std::string("getrandom: ") + std::strerror(errno));
    got += static_cast<std::size_t>(n);
  }
  // base64url (RFC 4648 section 5) without padding: no character a shell or a header quotes.
  std::string text =
      soap::base64_encode(std::string_view(reinterpret_cast<const char*>(bytes), sizeof bytes));
  while (!text.empty() && text.back() == '=') text.pop_back();
  for (char& c : text) c = c == '+' ? '-' : c == '/' ? '_' : c;
  return text;
}

void tell_reload(const std::string& what, const std::string& path) {
  std::fprintf(stderr,
               "ptzcov token: %s %s; run `systemctl reload ptzcovd` (or send ptzcovd SIGHUP) "
               "for the daemon to read it\n",
               what.c_str(), path.c_str());
}

int token_new(const ArgReader& r, const std::string& path) {
  if (r.positional().size() > 1)
    throw UsageError("unexpected argument \"" + r.positional()[1] + "\"");
  const auto role_name = r.value("--role");
  if (!role_name) throw UsageError("--role: missing (viewer, operator or admin)");
  const auto role = daemon::role_from_string(*role_name);
  if (!role) {
    throw UsageError("--role: unknown role \"" + *role_name + "\" (viewer, operator or admin)");
  }
  const auto id_arg = r.value("--id");
  if (id_arg && !daemon::valid_token_id(*id_arg)) {
    throw UsageError("--id: \"" + *id_arg + "\" must be 1-64 characters of [A-Za-z0-9_.-]");
  }
  TokenFile file = read_token_file(path, /*missing_ok=*/true);
  const std::string token = random_token();
  const std::string hash = daemon::token_hash_hex(token);
  const std::string id = id_arg.value_or(daemon::default_token_id(hash));
  for (const auto& e : file.entries) {
    if (e && e->id == id) throw UsageError("--id: \"" + id + "\" is already in " + path);
  }
  std::vector<std::string> lines = file.lines;
  lines.push_back(daemon::format_token_line(*role, hash, id));
  write_token_file(file, lines);
  std::printf("%s\n", token.c_str());
  std::fflush(stdout);
  tell_reload("added the " + std::string(daemon::to_string(*role)) + " token " + id + " to", path);
  return 0;
}

int token_list(const ArgReader& r, const std::string& path) {
  if (r.positional().size() > 1)
    throw UsageError("unexpected argument \"" + r.positional()[1] + "\"");
  const TokenFile file = read_token_file(path, /*missing_ok=*/false);
  for (const auto& e : file.entries) {
    if (!e) continue;
    std::printf("%-8s %-24s %s%s\n", daemon::to_string(e->role), e->id.c_str(),
                e->sha256_hex.substr(0, 12).c_str(), e->plain ? " plain" : "");
  }
  return 0;
}

int token_revoke(const ArgReader& r, const std::string& path) {
  if (r.positional().size() != 2) throw UsageError("revoke: expected one ID");
  const std::string& id = r.positional()[1];
  const TokenFile file = read_token_file(path, /*missing_ok=*/false);
  std::vector<std::string> lines;
  std::size_t removed = 0;
  for (std::size_t i = 0; i < file.lines.size(); ++i) {
    if (file.entries[i] && file.entries[i]->id == id) {
      ++removed;
      continue;
    }
    lines.push_back(file.lines[i]);
  }
  if (removed == 0) throw UsageError("ID: no token \"" + id + "\" in " + path);
  write_token_file(file, lines);
  tell_reload("revoked the token " + id + " in", path);
  return 0;
}

}  // namespace

int run_token(Args args) {
  return run_guarded("token", [&] {
    const ArgReader r(args, {"--role", "--id", "--file"}, {"--help"});
    if (r.has("--help")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (r.positional().empty()) throw UsageError("expected new, list or revoke");
    const std::string& verb = r.positional().front();
    const std::string path = r.value("--file").value_or(kDefaultFile);
    if (path.empty()) throw UsageError("--file: empty");
    try {
      if (verb == "new") return token_new(r, path);
      for (const char* only_new : {"--role", "--id"}) {
        if (r.value(only_new)) throw UsageError(std::string(only_new) + ": only with new");
      }
      if (verb == "list") return token_list(r, path);
      if (verb == "revoke") return token_revoke(r, path);
    } catch (const TokenFileError& e) {
      return command_error("token", e.what());
    }
    throw UsageError("unknown subcommand \"" + verb + "\" (new, list or revoke)");
  });
}

}  // namespace ptzcov::cli
