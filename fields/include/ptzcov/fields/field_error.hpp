// FieldError: one refused input value: the JSON path of the field at fault and the reason.
#pragma once

#include <stdexcept>
#include <string>

namespace ptzcov::fields {

class FieldError : public std::runtime_error {
 public:
  // `field` is a JSON path such as "cameras[2].direction", or empty when the input as a whole
  // is at fault; what() is "field: reason" (the reason alone when no field is named).
  FieldError(std::string field, std::string reason);

  const std::string& field() const noexcept { return field_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

}  // namespace ptzcov::fields
