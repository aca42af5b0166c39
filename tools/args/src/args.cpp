// ArgReader: flags with values, boolean flags and positionals, each misuse a UsageError.
#include "ptzcov/cli/args.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace ptzcov::cli {

ArgReader::ArgReader(Args args, std::vector<std::string_view> value_flags,
                     std::vector<std::string_view> bool_flags) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a.size() > 1 && a[0] == '-' && a != "-") {
      std::string_view name = a;
      std::optional<std::string_view> inline_value;
      if (const auto eq = a.find('='); eq != std::string_view::npos) {
        name = a.substr(0, eq);
        inline_value = a.substr(eq + 1);
      }
      if (std::find(value_flags.begin(), value_flags.end(), name) != value_flags.end()) {
        if (!inline_value) {
          if (i + 1 >= args.size()) throw UsageError(std::string(name) + ": needs a value");
          inline_value = args[++i];
        }
        values_.emplace_back(name, *inline_value);
      } else if (std::find(bool_flags.begin(), bool_flags.end(), name) != bool_flags.end() &&
                 !inline_value) {
        flags_.emplace_back(name);
      } else {
        throw UsageError(std::string(name) + ": unknown option");
      }
    } else {
      positional_.emplace_back(a);
    }
  }
}

bool ArgReader::has(std::string_view flag) const {
  return std::find(flags_.begin(), flags_.end(), flag) != flags_.end();
}

std::optional<std::string> ArgReader::value(std::string_view flag) const {
  std::optional<std::string> out;
  for (const auto& [k, v] : values_) {
    if (k == flag) out = v;  // the last one wins, as in most tools
  }
  return out;
}

std::optional<double> ArgReader::number(std::string_view flag) const {
  const auto v = value(flag);
  if (!v) return std::nullopt;
  double x = 0.0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || end != v->data() + v->size() || !std::isfinite(x)) {
    throw UsageError(std::string(flag) + ": expected a finite number, got '" + *v + "'");
  }
  return x;
}

std::optional<std::int64_t> ArgReader::integer(std::string_view flag, std::int64_t min,
                                               std::int64_t max) const {
  const auto v = value(flag);
  if (!v) return std::nullopt;
  std::int64_t x = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || end != v->data() + v->size()) {
    throw UsageError(std::string(flag) + ": expected an integer, got '" + *v + "'");
  }
  if (x < min || x > max) {
    throw UsageError(std::string(flag) + ": must be in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  }
  return x;
}

}  // namespace ptzcov::cli
