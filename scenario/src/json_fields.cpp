#include "json_fields.hpp"

#include <cmath>

#include "ptzcov/scenario/scenario.hpp"

namespace ptzcov::scenario::fields {

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

const nlohmann::json& object(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object()) throw ScenarioError(path.empty() ? "(document)" : path, "expected an object");
  return j;
}

const nlohmann::json& required(const nlohmann::json& obj, const std::string& path,
                               std::string_view key) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw ScenarioError(join(path, key), "missing");
  return *it;
}

const nlohmann::json* optional(const nlohmann::json& obj, std::string_view key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

void reject_unknown(const nlohmann::json& obj, const std::string& path,
                    std::initializer_list<std::string_view> known) {
  for (const auto& [key, value] : obj.items()) {
    bool ok = false;
    for (const auto k : known) ok = ok || key == k;
    if (!ok) throw ScenarioError(join(path, key), "unknown field");
  }
}

double number(const nlohmann::json& j, const std::string& path) {
  if (!j.is_number())
    throw ScenarioError(path, "expected a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw ScenarioError(path, "must be finite");
  return v;
}

std::int64_t integer(const nlohmann::json& j, const std::string& path) {
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e15) {
      return static_cast<std::int64_t>(v);
    }
  }
  throw ScenarioError(path, "expected an integer, got " + std::string(j.type_name()));
}

std::string string(const nlohmann::json& j, const std::string& path) {
  if (!j.is_string())
    throw ScenarioError(path, "expected a string, got " + std::string(j.type_name()));
  return j.get<std::string>();
}

const nlohmann::json& array(const nlohmann::json& j, const std::string& path) {
  if (!j.is_array())
    throw ScenarioError(path, "expected an array, got " + std::string(j.type_name()));
  return j;
}

Eigen::VectorXd vector(const nlohmann::json& j, const std::string& path, int dim) {
  array(j, path);
  if (j.size() != static_cast<std::size_t>(dim)) {
    throw ScenarioError(
        path, "expected " + std::to_string(dim) + " numbers, got " + std::to_string(j.size()));
  }
  Eigen::VectorXd v(dim);
  for (int d = 0; d < dim; ++d)
    v[d] = number(j[static_cast<std::size_t>(d)], index(path, static_cast<std::size_t>(d)));
  return v;
}

}  // namespace ptzcov::scenario::fields
