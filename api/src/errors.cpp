#include "errors.hpp"

#include <exception>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/config.hpp"
#include "ptzcov/daemon/log.hpp"
#include "ptzcov/daemon/service_error.hpp"

namespace ptzcov::api {

std::string error_body(std::string_view code, std::string_view message, std::string_view field) {
  const nlohmann::json j = {{"error", {{"code", code}, {"message", message}, {"field", field}}}};
  // Messages may echo client bytes (an id in the path): never let bad UTF-8 throw here.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Response error_response(int status, std::string_view code, std::string_view message,
                        std::string_view field) {
  return text_response(status, "application/json", error_body(code, message, field));
}

int http_status_of(daemon::ErrorKind kind) noexcept {
  switch (kind) {
    case daemon::ErrorKind::kInvalid:
      return 400;
    case daemon::ErrorKind::kNotFound:
      return 404;
    case daemon::ErrorKind::kConflict:
      return 409;
    case daemon::ErrorKind::kStorage:
    case daemon::ErrorKind::kUnavailable:
      return 503;
    case daemon::ErrorKind::kRender:
      return 500;
  }
  return 500;
}

Response response_for_current_exception(std::string_view context) {
  try {
    throw;
  } catch (const daemon::ServiceError& e) {
    const int status = http_status_of(e.kind());
    // A 500 is a fault worth a line; a 503 is a state the Service reports (no iteration yet)
    // or has logged itself (storage), and clients may poll into it.
    if (status == 500) {
      daemon::log_warning("api: " + std::string(context) + ": " + e.what());
    } else if (status > 500) {
      daemon::log_debug("api: " + std::string(context) + ": " + e.what());
    }
    return error_response(status, e.code(), e.what(), e.field());
  } catch (const daemon::ConfigError& e) {
    std::string message;
    for (const auto& p : e.problems()) {
      if (!message.empty()) message += "; ";
      message += p.field.empty() ? p.reason : p.field + ": " + p.reason;
    }
    if (message.empty()) message = e.what();
    const std::string field = e.problems().empty() ? std::string() : e.problems().front().field;
    return error_response(400, "invalid_config", message, field);
  } catch (const std::exception& e) {
    daemon::log_error("api: " + std::string(context) + ": " + e.what());
  } catch (...) {
    daemon::log_error("api: " + std::string(context) + ": unknown exception");
  }
  return error_response(500, "internal", "internal error; see the ptzcovd log");
}

}  // namespace ptzcov::api
