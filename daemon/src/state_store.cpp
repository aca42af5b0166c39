#include "ptzcov/daemon/state_store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <utility>

#include "ptzcov/fields/reader.hpp"

namespace ptzcov::daemon {
namespace {

constexpr std::string_view kMagic = "ptzcov-state 1 ";

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string errno_text(const std::string& what, const std::filesystem::path& p) {
  return p.string() + ": " + what + ": " + std::strerror(errno);
}

// A file descriptor that is always closed.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const noexcept { return fd_; }
  int release() noexcept { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

void write_all(int fd, std::string_view data, const std::filesystem::path& p) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw StoreError(errno_text("write failed", p));
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void fsync_dir(const std::filesystem::path& dir) {
  Fd fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0 || ::fsync(fd.get()) != 0) throw StoreError(errno_text("fsync failed", dir));
}

}  // namespace

std::string encode_state(const nlohmann::json& doc) {
  const std::string body = doc.dump(1) + "\n";
  char header[80];
  std::snprintf(header, sizeof header, "%.*s%zu %016" PRIx64 "\n", static_cast<int>(kMagic.size()),
                kMagic.data(), body.size(), fnv1a64(body));
  return header + body;
}

std::optional<nlohmann::json> decode_state(const std::string& bytes, std::string& problem) {
  const auto eol = bytes.find('\n');
  if (bytes.compare(0, kMagic.size(), kMagic) != 0 || eol == std::string::npos) {
    problem = "not a ptzcov state file (bad header)";
    return std::nullopt;
  }
  std::size_t length = 0;
  std::uint64_t hash = 0;
  if (std::sscanf(bytes.c_str() + kMagic.size(), "%zu %" SCNx64, &length, &hash) != 2) {
    problem = "bad header";
    return std::nullopt;
  }
  const std::string_view body = std::string_view(bytes).substr(eol + 1);
  if (body.size() != length) {
    problem = "truncated or padded: " + std::to_string(body.size()) + " bytes, header says " +
              std::to_string(length);
    return std::nullopt;
  }
  if (fnv1a64(body) != hash) {
    problem = "checksum mismatch (corrupt)";
    return std::nullopt;
  }
  try {
    return fields::parse(std::string(body), "state");
  } catch (const fields::FieldError& e) {
    problem = "invalid JSON: " + e.reason();
    return std::nullopt;
  }
}

StateStore::StateStore(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw StoreError(dir_.string() + ": cannot create: " + ec.message());
  ::chmod(dir_.c_str(), 0700);  // holds camera passwords and token hashes
  if (!std::filesystem::is_directory(dir_, ec))
    throw StoreError(dir_.string() + ": not a directory");
  const std::filesystem::path lock = dir_ / "lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (lock_fd_ < 0) throw StoreError(lock.string() + ": cannot open: " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char holder[32] = {};
    const ssize_t n = ::pread(lock_fd_, holder, sizeof holder - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (error == EWOULDBLOCK) {
      std::string pid(holder, n > 0 ? static_cast<std::size_t>(n) : 0);
      pid.erase(pid.find_last_not_of("\n ") + 1);
      throw StoreError(dir_.string() + ": in use by another ptzcovd" +
                       (pid.empty() ? std::string() : " (pid " + pid + ")") +
                       "; one state directory serves one daemon");
    }
    throw StoreError(lock.string() + ": cannot lock: " + std::strerror(error));
  }
  // Who holds it, for the message above (informative only: the flock is the lock).
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) == 0) (void)!::pwrite(lock_fd_, pid.data(), pid.size(), 0);
}

StateStore::~StateStore() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

StateStore::StateStore(StateStore&& other) noexcept
    : dir_(std::move(other.dir_)), lock_fd_(std::exchange(other.lock_fd_, -1)) {}

std::filesystem::path StateStore::path_of(std::string_view name) const {
  if (name.empty() || name.size() > 64 ||
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string_view::npos) {
    throw StoreError("state name '" + std::string(name) + "': must be [a-z0-9_-]{1,64}");
  }
  return dir_ / (std::string(name) + ".json");
}

void StateStore::save(std::string_view name, const nlohmann::json& doc) const {
  const std::filesystem::path target = path_of(name);
  const std::filesystem::path tmp = target.string() + ".tmp";
  const std::filesystem::path prev = target.string() + ".prev";
  const std::filesystem::path prev_tmp = prev.string() + ".tmp";
  const std::string bytes = encode_state(doc);
  {
    Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600));
    if (fd.get() < 0) throw StoreError(errno_text("cannot create", tmp));
    try {
      write_all(fd.get(), bytes, tmp);
      if (::fsync(fd.get()) != 0) throw StoreError(errno_text("fsync failed", tmp));
    } catch (...) {
      ::unlink(tmp.c_str());
      throw;
    }
    if (::close(fd.release()) != 0) {
      ::unlink(tmp.c_str());
      throw StoreError(errno_text("close failed", tmp));
    }
  }
  // Keep the current file as .prev without ever leaving the current name empty.
  ::unlink(prev_tmp.c_str());
  if (::link(target.c_str(), prev_tmp.c_str()) == 0) {
    if (::rename(prev_tmp.c_str(), prev.c_str()) != 0) ::unlink(prev_tmp.c_str());
  } else if (errno != ENOENT) {
    ::unlink(tmp.c_str());
    throw StoreError(errno_text("cannot keep the previous copy", target));
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string message = errno_text("rename failed", tmp);
    ::unlink(tmp.c_str());
    throw StoreError(message);
  }
  fsync_dir(dir_);
}

bool StateStore::remove(std::string_view name) const {
  const std::filesystem::path target = path_of(name);
  bool removed = false;
  for (const auto& p : {target, std::filesystem::path(target.string() + ".prev")}) {
    if (::unlink(p.c_str()) == 0) {
      removed = true;
    } else if (errno != ENOENT) {
      throw StoreError(errno_text("cannot remove", p));
    }
  }
  if (removed) fsync_dir(dir_);
  return removed;
}

StateStore::Loaded StateStore::load(std::string_view name) const {
  const std::filesystem::path target = path_of(name);
  const std::filesystem::path prev = target.string() + ".prev";
  Loaded result;
  // One candidate: false when it is missing or bad (a bad one is reported).
  const auto try_file = [&](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::string problem;
    if (in) {
      std::ostringstream s;
      s << in.rdbuf();
      if (!in.bad()) {
        if (auto doc = decode_state(s.str(), problem)) {
          result.doc = std::move(doc);
          result.file = p;
          return true;
        }
      } else {
        problem = "unreadable";
      }
    } else if (std::filesystem::exists(p)) {
      problem = "unreadable";
    } else {
      return false;
    }
    if (!result.problem.empty()) result.problem += "; ";
    result.problem += p.string() + ": " + problem;
    result.bad_files.push_back(p);
    return false;
  };
  if (try_file(target)) return result;
  result.from_backup = try_file(prev);
  return result;
}

std::filesystem::path StateStore::set_aside(const std::filesystem::path& file) const {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  std::filesystem::path aside = file.string() + ".unusable-" + stamp;
  for (int n = 2; std::filesystem::exists(aside); ++n)
    aside = file.string() + ".unusable-" + stamp + "-" + std::to_string(n);
  if (::rename(file.c_str(), aside.c_str()) != 0)
    throw StoreError(errno_text("cannot set aside", file));
  fsync_dir(dir_);
  return aside;
}

}  // namespace ptzcov::daemon
