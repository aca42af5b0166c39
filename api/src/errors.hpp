// The API's error responses: every 4xx/5xx body is exactly
// {"error": {"code": "...", "message": "...", "field": "..."}}, "field" being "" when no JSON
// field is at fault; and the mapping of the Service's exceptions onto them.
#pragma once

#include <string>
#include <string_view>

#include "message.hpp"
#include "ptzcov/daemon/service_error.hpp"

namespace ptzcov::api {

// The body alone, as above.
std::string error_body(std::string_view code, std::string_view message, std::string_view field);
Response error_response(int status, std::string_view code, std::string_view message,
                        std::string_view field = {});

// The one place a Service refusal becomes an HTTP status.
int http_status_of(daemon::ErrorKind kind) noexcept;

// Called inside a catch block: daemon::ServiceError -> its kind's status, code and field;
// daemon::ConfigError -> 400 "invalid_config" naming the first problem's field, every problem in
// the message; anything else -> 500 "internal" (logged, details not sent).
Response response_for_current_exception(std::string_view context);

}  // namespace ptzcov::api
