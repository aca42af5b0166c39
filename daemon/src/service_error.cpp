#include "ptzcov/daemon/service_error.hpp"

namespace ptzcov::daemon {

const char* to_string(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::kInvalid:
      return "invalid";
    case ErrorKind::kNotFound:
      return "not_found";
    case ErrorKind::kConflict:
      return "conflict";
    case ErrorKind::kStorage:
      return "storage";
    case ErrorKind::kUnavailable:
      return "unavailable";
    case ErrorKind::kRender:
      return "render";
  }
  return "render";
}

}  // namespace ptzcov::daemon
