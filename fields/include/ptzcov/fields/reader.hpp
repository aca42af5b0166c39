// The JSON reader: typed access to a document's values that names the field (its JSON path) in
// every FieldError, and Object, which reads one object's members by name and refuses the ones
// nobody read, so that a parser's reads are its list of fields.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ptzcov/fields/field_error.hpp"

namespace ptzcov::fields {

using Json = nlohmann::json;

// "path.key" ("key" when path is empty) and "path[i]".
std::string join(const std::string& path, std::string_view key);
std::string index(const std::string& path, std::size_t i);

// Values, each checked and named by `path`.
double number(const Json& v, const std::string& path);        // a finite number
double positive(const Json& v, const std::string& path);      // finite, > 0
double non_negative(const Json& v, const std::string& path);  // finite, >= 0
// An integer in [lo, hi] (a float with an integral value counts).
std::int64_t integer(const Json& v, const std::string& path,
                     std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                     std::int64_t hi = std::numeric_limits<std::int64_t>::max());
std::string string(const Json& v, const std::string& path);
bool boolean(const Json& v, const std::string& path);
const Json& array(const Json& v, const std::string& path);
Eigen::VectorXd vector(const Json& v, const std::string& path, int dim);  // dim finite numbers
Eigen::Vector3d vec3(const Json& v, const std::string& path);

// One JSON object at `path`. Every member asked for is marked as known; finish() throws for the
// first member that was not, as an unknown field listing the known ones. The object must outlive
// the reader.
class Object {
 public:
  Object(const Json& j, std::string path);  // throws unless `j` is an object

  const std::string& path() const noexcept { return path_; }
  std::string path_of(std::string_view key) const { return join(path_, key); }
  const Json& json() const noexcept { return *j_; }

  const Json* find(std::string_view key);  // null when absent
  const Json& at(std::string_view key);    // "missing" when absent
  bool has(std::string_view key);          // marks it known too
  Object object(std::string_view key);     // a required nested object

  // Required members.
  double number(std::string_view key) { return fields::number(at(key), path_of(key)); }
  double positive(std::string_view key) { return fields::positive(at(key), path_of(key)); }
  double non_negative(std::string_view key) { return fields::non_negative(at(key), path_of(key)); }
  std::string string(std::string_view key) { return fields::string(at(key), path_of(key)); }
  Eigen::VectorXd vector(std::string_view key, int dim) {
    return fields::vector(at(key), path_of(key), dim);
  }
  Eigen::Vector3d vec3(std::string_view key) { return fields::vec3(at(key), path_of(key)); }

  // Optional members: `out` keeps its value when the member is absent.
  void read_number(std::string_view key, double& out);
  void read_positive(std::string_view key, double& out);
  void read_non_negative(std::string_view key, double& out);
  void read_string(std::string_view key, std::string& out);
  void read_boolean(std::string_view key, bool& out);
  template <class Int>
  void read_integer(std::string_view key, Int& out, std::int64_t lo, std::int64_t hi) {
    if (const Json* v = find(key))
      out = static_cast<Int>(fields::integer(*v, path_of(key), lo, hi));
  }

  // Members this reader does not know are someone else's (a scene camera's lens, read by camsim).
  void allow_unknown() noexcept { allow_unknown_ = true; }
  void finish() const;

 private:
  const Json* j_;
  std::string path_;
  std::vector<std::string> known_;
  bool allow_unknown_ = false;
};

// How deep documents may nest: far beyond any real configuration, state file or request (they
// nest under ten levels), and far below what a recursive copy of the parsed value needs of a
// thread's stack (a 200 KB body can nest 100 000 deep).
inline constexpr int kMaxDepth = 64;

// Throws FieldError(name, "nested deeper than ... levels (the limit)") when `text` opens more than
// `max_depth` arrays or objects inside one another; strings, and comments when `comments`, are
// skipped. One pass, no allocation: run it before parsing whatever comes from outside.
void check_depth(std::string_view text, const std::string& name, bool comments = false,
                 int max_depth = kMaxDepth);

// A document from text: JSON with // and /* */ comments allowed when `comments`; malformed
// text, nesting beyond kMaxDepth, and numbers beyond the double range (such as 1e999) are a
// FieldError naming `name`.
Json parse(const std::string& text, const std::string& name, bool comments = false);

}  // namespace ptzcov::fields
