// ServiceError: a request the service refused: what kind of refusal it is, a message for people
// and the JSON field at fault. Nothing was changed when one is thrown. The daemon knows no
// protocol: the API maps each kind to its HTTP status in one place (api/src/errors.cpp).
#pragma once

#include <stdexcept>
#include <string>

namespace ptzcov::daemon {

enum class ErrorKind {
  kInvalid,      // the request is malformed or out of bounds (names the field)
  kNotFound,     // it names something that is not there
  kConflict,     // it clashes with what is there (a taken id)
  kStorage,      // valid, but it could not be made durable: nothing changed
  kUnavailable,  // not yet possible (no iteration has run); retry later
  kRender,       // the coverage picture could not be drawn (a fault of ours)
};

// A stable machine-readable word per kind: "invalid", "not_found", "conflict", "storage",
// "unavailable", "render".
const char* to_string(ErrorKind kind) noexcept;

class ServiceError : public std::runtime_error {
 public:
  ServiceError(ErrorKind kind, std::string message, std::string field = {})
      : std::runtime_error(message), kind_(kind), field_(std::move(field)) {}

  ErrorKind kind() const noexcept { return kind_; }
  const char* code() const noexcept { return to_string(kind_); }
  const std::string& field() const noexcept { return field_; }

 private:
  ErrorKind kind_;
  std::string field_;
};

// The common refusals.
inline ServiceError invalid(std::string field, std::string reason) {
  return ServiceError(ErrorKind::kInvalid, std::move(reason), std::move(field));
}
inline ServiceError not_found(std::string what) {
  return ServiceError(ErrorKind::kNotFound, std::move(what));
}
inline ServiceError conflict(std::string field, std::string reason) {
  return ServiceError(ErrorKind::kConflict, std::move(reason), std::move(field));
}

}  // namespace ptzcov::daemon
