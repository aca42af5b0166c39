// TokenFile: the daemon's token file as `ptzcov token` edits it: every line kept as written,
// each parsed by the daemon's own rules, and written back atomically with its mode and owner.
#pragma once

#include <sys/types.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ptzcov/daemon/tokens.hpp"

namespace ptzcov::cli {

// A file that cannot be read or written: the message names the file and the reason.
class TokenFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TokenFile {
  std::string path;
  bool exists = false;
  mode_t mode = 0640;  // a new file's; an existing file's own otherwise
  uid_t uid = 0;
  gid_t gid = 0;
  std::vector<std::string> lines;                         // without their newlines
  std::vector<std::optional<daemon::TokenLine>> entries;  // per line; nothing: blank or comment
};

// Reads and parses `path`. A missing file is an empty one when `missing_ok` (it is created by
// the first `token new`), else a TokenFileError; a malformed line is std::invalid_argument
// "PATH:LINE: reason", the daemon's own message.
TokenFile read_token_file(const std::string& path, bool missing_ok);

// Replaces the file with `lines` (each followed by a newline): a temporary file beside it,
// written, given the old file's mode and owner (a new file: 0640), fsynced and renamed over it,
// then the directory fsynced. The old file is untouched on any failure.
void write_token_file(const TokenFile& file, const std::vector<std::string>& lines);

}  // namespace ptzcov::cli
