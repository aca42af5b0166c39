#include "ptzcov/fields/reader.hpp"

#include <algorithm>
#include <cmath>

namespace ptzcov::fields {
namespace {

std::string got(const Json& v) {
  return std::string(", got ") + v.type_name();
}

}  // namespace

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

double number(const Json& v, const std::string& path) {
  if (!v.is_number()) throw FieldError(path, "expected a number" + got(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw FieldError(path, "must be finite");
  return x;
}

double positive(const Json& v, const std::string& path) {
  const double x = number(v, path);
  if (!(x > 0.0)) throw FieldError(path, "must be > 0");
  return x;
}

double non_negative(const Json& v, const std::string& path) {
  const double x = number(v, path);
  if (!(x >= 0.0)) throw FieldError(path, "must be >= 0");
  return x;
}

std::int64_t integer(const Json& v, const std::string& path, std::int64_t lo, std::int64_t hi) {
  std::optional<std::int64_t> n;
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() <=
        static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      n = static_cast<std::int64_t>(v.get<std::uint64_t>());
  } else if (v.is_number_integer()) {
    n = v.get<std::int64_t>();
  } else if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 9.0e15)
      n = static_cast<std::int64_t>(x);
  }
  const bool bounded = lo != std::numeric_limits<std::int64_t>::min() ||
                       hi != std::numeric_limits<std::int64_t>::max();
  const std::string expected =
      bounded ? "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"
              : "expected an integer";
  if (!n) throw FieldError(path, expected + got(v));
  if (*n < lo || *n > hi) throw FieldError(path, expected);
  return *n;
}

std::string string(const Json& v, const std::string& path) {
  if (!v.is_string()) throw FieldError(path, "expected a string" + got(v));
  return v.get<std::string>();
}

bool boolean(const Json& v, const std::string& path) {
  if (!v.is_boolean()) throw FieldError(path, "expected true or false" + got(v));
  return v.get<bool>();
}

const Json& array(const Json& v, const std::string& path) {
  if (!v.is_array()) throw FieldError(path, "expected an array" + got(v));
  return v;
}

Eigen::VectorXd vector(const Json& v, const std::string& path, int dim) {
  array(v, path);
  if (v.size() != static_cast<std::size_t>(dim)) {
    throw FieldError(
        path, "expected " + std::to_string(dim) + " numbers, got " + std::to_string(v.size()));
  }
  Eigen::VectorXd out(dim);
  for (int d = 0; d < dim; ++d) {
    const auto i = static_cast<std::size_t>(d);
    out[d] = number(v[i], index(path, i));
  }
  return out;
}

Eigen::Vector3d vec3(const Json& v, const std::string& path) {
  return vector(v, path, 3);
}

Object::Object(const Json& j, std::string path) : j_(&j), path_(std::move(path)) {
  if (!j.is_object()) throw FieldError(path_, "expected an object" + got(j));
}

const Json* Object::find(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  const auto it = j_->find(key);
  return it == j_->end() ? nullptr : &*it;
}

const Json& Object::at(std::string_view key) {
  const Json* v = find(key);
  if (!v) throw FieldError(path_of(key), "missing");
  return *v;
}

bool Object::has(std::string_view key) {
  return find(key) != nullptr;
}

Object Object::object(std::string_view key) {
  return Object(at(key), path_of(key));
}

void Object::read_number(std::string_view key, double& out) {
  if (const Json* v = find(key)) out = fields::number(*v, path_of(key));
}

void Object::read_positive(std::string_view key, double& out) {
  if (const Json* v = find(key)) out = fields::positive(*v, path_of(key));
}

void Object::read_non_negative(std::string_view key, double& out) {
  if (const Json* v = find(key)) out = fields::non_negative(*v, path_of(key));
}

void Object::read_string(std::string_view key, std::string& out) {
  if (const Json* v = find(key)) out = fields::string(*v, path_of(key));
}

void Object::read_boolean(std::string_view key, bool& out) {
  if (const Json* v = find(key)) out = fields::boolean(*v, path_of(key));
}

void Object::finish() const {
  if (allow_unknown_) return;
  for (const auto& [key, value] : j_->items()) {
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    throw FieldError(path_of(key), "unknown field (known: " + list + ")");
  }
}

void check_depth(std::string_view text, const std::string& name, bool comments, int max_depth) {
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;  // the escaped character, a quote included
    } else if (comments && c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (comments && c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const auto end = text.find("*/", i + 2);
      i = end == std::string_view::npos ? text.size() : end + 1;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        throw FieldError(name,
                         "nested deeper than " + std::to_string(max_depth) + " levels (the limit)");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

Json parse(const std::string& text, const std::string& name, bool comments) {
  check_depth(text, name, comments);
  try {
    return Json::parse(text, nullptr, true, comments);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw FieldError(name, std::string("malformed JSON: ") + e.what());
  }
}

}  // namespace ptzcov::fields
