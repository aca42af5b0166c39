// ServiceError: a request the service refused: the HTTP status it maps to, a stable code, a
// message for people and the JSON field at fault. Nothing was changed when one is thrown.
#pragma once

#include <stdexcept>
#include <string>

namespace ptzcov::daemon {

class ServiceError : public std::runtime_error {
 public:
  // code: a stable machine-readable word, e.g. "invalid", "not_found", "conflict".
  ServiceError(int http_status, std::string code, std::string message, std::string field = {})
      : std::runtime_error(message),
        http_status_(http_status),
        code_(std::move(code)),
        field_(std::move(field)) {}

  int http_status() const noexcept { return http_status_; }
  const std::string& code() const noexcept { return code_; }
  const std::string& field() const noexcept { return field_; }

 private:
  int http_status_;
  std::string code_;
  std::string field_;
};

// The common refusals.
inline ServiceError invalid(std::string field, std::string reason) {
  return ServiceError(400, "invalid", std::move(reason), std::move(field));
}
inline ServiceError not_found(std::string what) {
  return ServiceError(404, "not_found", std::move(what));
}
inline ServiceError conflict(std::string field, std::string reason) {
  return ServiceError(409, "conflict", std::move(reason), std::move(field));
}

}  // namespace ptzcov::daemon
