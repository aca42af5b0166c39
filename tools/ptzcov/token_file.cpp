#include "token_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "guarded.hpp"

namespace ptzcov::cli {
namespace {

std::string errno_text(const std::string& what, const std::string& path) {
  return path + ": " + what + ": " + std::strerror(errno);
}

// Closes on scope exit; the temporary file is removed unless committed.
struct TempFile {
  std::string path;
  int fd = -1;
  bool committed = false;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!committed && !path.empty()) ::unlink(path.c_str());
  }
};

void write_all(int fd, const std::string& bytes, const std::string& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw TokenFileError(errno_text("cannot write", path));
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

TokenFile read_token_file(const std::string& path, bool missing_ok) {
  TokenFile file;
  file.path = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT && missing_ok) return file;
    throw TokenFileError(errno_text("cannot read the token file", path));
  }
  if (!S_ISREG(st.st_mode)) throw TokenFileError(path + ": not a regular file");
  file.exists = true;
  file.mode = st.st_mode & 07777;
  file.uid = st.st_uid;
  file.gid = st.st_gid;
  std::string text;
  try {
    text = read_input_file(path);
  } catch (const std::exception& e) {
    throw TokenFileError(e.what());
  }
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t eol = std::min(text.find('\n', start), text.size());
    file.lines.push_back(text.substr(start, eol - start));
    start = eol + 1;
  }
  for (std::size_t i = 0; i < file.lines.size(); ++i) {
    file.entries.push_back(
        daemon::parse_token_line(file.lines[i], path + ":" + std::to_string(i + 1)));
  }
  return file;
}

void write_token_file(const TokenFile& file, const std::vector<std::string>& lines) {
  std::string bytes;
  for (const auto& line : lines) bytes += line + "\n";
  const std::filesystem::path target(file.path);
  const std::filesystem::path dir =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  TempFile tmp;
  std::string pattern = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  tmp.fd = ::mkstemp(pattern.data());
  if (tmp.fd < 0)
    throw TokenFileError(errno_text("cannot create a temporary file in", dir.string()));
  tmp.path = pattern;
  // The mode first, so that the tokens' hashes are never readable beyond what the file allows.
  if (::fchmod(tmp.fd, file.mode) != 0) throw TokenFileError(errno_text("cannot chmod", tmp.path));
  if (file.exists) {
    struct stat st {};
    if (::fstat(tmp.fd, &st) != 0) throw TokenFileError(errno_text("cannot stat", tmp.path));
    if ((st.st_uid != file.uid || st.st_gid != file.gid) &&
        ::fchown(tmp.fd, file.uid, file.gid) != 0) {
      throw TokenFileError(errno_text("cannot keep the owner " + std::to_string(file.uid) + ":" +
                                          std::to_string(file.gid) + " of",
                                      file.path));
    }
    // chown may clear set-id bits; the mode is set again after it.
    if (::fchmod(tmp.fd, file.mode) != 0)
      throw TokenFileError(errno_text("cannot chmod", tmp.path));
  }
  write_all(tmp.fd, bytes, tmp.path);
  if (::fsync(tmp.fd) != 0) throw TokenFileError(errno_text("cannot fsync", tmp.path));
  if (::close(tmp.fd) != 0) {
    tmp.fd = -1;
    throw TokenFileError(errno_text("cannot close", tmp.path));
  }
  tmp.fd = -1;
  if (::rename(tmp.path.c_str(), file.path.c_str()) != 0)
    throw TokenFileError(errno_text("cannot replace", file.path));
  tmp.committed = true;
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // the rename is durable; a failure here leaves a correct file
    ::close(dfd);
  }
}

}  // namespace ptzcov::cli
