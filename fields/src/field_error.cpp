#include "ptzcov/fields/field_error.hpp"

namespace ptzcov::fields {

FieldError::FieldError(std::string field, std::string reason)
    : std::runtime_error(field.empty() ? reason : field + ": " + reason),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

}  // namespace ptzcov::fields
