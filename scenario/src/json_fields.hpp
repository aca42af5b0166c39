// Typed access to JSON fields that names the field (a JSON path) in every error.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace ptzcov::scenario::fields {

std::string join(const std::string& path, std::string_view key);
std::string index(const std::string& path, std::size_t i);

const nlohmann::json& object(const nlohmann::json& j, const std::string& path);
const nlohmann::json& required(const nlohmann::json& obj, const std::string& path,
                               std::string_view key);
const nlohmann::json* optional(const nlohmann::json& obj, std::string_view key);
void reject_unknown(const nlohmann::json& obj, const std::string& path,
                    std::initializer_list<std::string_view> known);

double number(const nlohmann::json& j, const std::string& path);
std::int64_t integer(const nlohmann::json& j, const std::string& path);
std::string string(const nlohmann::json& j, const std::string& path);
const nlohmann::json& array(const nlohmann::json& j, const std::string& path);
Eigen::VectorXd vector(const nlohmann::json& j, const std::string& path, int dim);

}  // namespace ptzcov::scenario::fields
