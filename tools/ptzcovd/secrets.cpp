#include "secrets.hpp"

#include <grp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <vector>

#include "ptzcov/daemon/log.hpp"

namespace ptzcov::daemon_cli {
namespace {

std::string group_name(gid_t gid) {
  std::vector<char> buffer(16384);
  group g{};
  group* found = nullptr;
  if (::getgrgid_r(gid, &g, buffer.data(), buffer.size(), &found) == 0 && found)
    return found->gr_name;
  return std::to_string(gid);
}

std::string octal(unsigned mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", mode);
  return text;
}

}  // namespace

std::optional<std::string> secret_file_warning(const std::string& path, const std::string& what) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return std::nullopt;
  const unsigned mode = st.st_mode & 07777;
  const bool own_group = st.st_gid == ::getegid();
  std::string why;
  if (mode & S_IROTH) {
    why = "readable by every user";
  } else if (mode & (S_IWOTH | S_IXOTH)) {
    why = "open to every user";
  } else if (mode & S_IWGRP) {
    why = "writable by its group " + group_name(st.st_gid);
  } else if ((mode & S_IRGRP) && !own_group) {
    why = "readable by the group " + group_name(st.st_gid) + ", not the daemon's";
  } else {
    return std::nullopt;
  }
  const std::string daemon_group = group_name(::getegid());
  const std::string fix = own_group ? "chmod 0640 " + path
                                    : "chmod 0600 " + path + ", or chgrp " + daemon_group + " " +
                                          path + " && chmod 0640 " + path;
  return what + " " + path + " is mode " + octal(mode) + ", " + why +
         ": secrets at rest; fix: " + fix;
}

void warn_about_secrets(const std::string& config_path, const std::string& token_file,
                        const std::string& tls_key) {
  const std::pair<const std::string*, const char*> files[] = {{&config_path, "the config file"},
                                                              {&token_file, "the token file"},
                                                              {&tls_key, "the TLS key"}};
  for (const auto& [path, what] : files) {
    if (const auto warning = secret_file_warning(*path, what)) daemon::log_warning(*warning);
  }
}

}  // namespace ptzcov::daemon_cli
