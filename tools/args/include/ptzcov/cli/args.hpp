// Args: a small command-line reader for subcommands: flags with values, one error per misuse.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ptzcov::cli {

// A command's arguments, after its name.
using Args = std::span<const std::string_view>;

// A usage error: the message names the option and the reason; the command exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArgReader {
 public:
  ArgReader(Args args, std::vector<std::string_view> value_flags,
            std::vector<std::string_view> bool_flags);

  bool has(std::string_view flag) const;
  std::optional<std::string> value(std::string_view flag) const;
  std::optional<double> number(std::string_view flag) const;  // finite
  std::optional<std::int64_t> integer(std::string_view flag, std::int64_t min,
                                      std::int64_t max) const;
  const std::vector<std::string>& positional() const noexcept { return positional_; }

 private:
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> flags_;
  std::vector<std::string> positional_;
};

}  // namespace ptzcov::cli
