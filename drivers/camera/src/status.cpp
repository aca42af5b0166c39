// Names of the driver status codes, for logs and the API's last_error.
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

const char* to_string(StatusCode code) noexcept {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kTimeout:
      return "timeout";
    case StatusCode::kUnreachable:
      return "unreachable";
    case StatusCode::kAuthFailed:
      return "auth_failed";
    case StatusCode::kSoapFault:
      return "soap_fault";
    case StatusCode::kHttpError:
      return "http_error";
    case StatusCode::kBadResponse:
      return "bad_response";
    case StatusCode::kUnsupported:
      return "unsupported";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
  }
  return "unknown";
}

}  // namespace ptzcov::drivers
