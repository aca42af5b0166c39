// The AprilTag families the library ships, by the names its tools and papers use.
#pragma once

#include <string>
#include <string_view>
#include <vector>

struct apriltag_family;

namespace ptzcov::vision {

// Names accepted in options and configuration ("tag36h11", "tagStandard41h12", ...).
const std::vector<std::string>& family_names();
bool is_family(std::string_view name);

// Owns one apriltag family object (they hold large decode tables: create once per detector).
class Family {
 public:
  explicit Family(std::string_view name);  // std::invalid_argument for an unknown name
  ~Family();
  Family(const Family&) = delete;
  Family& operator=(const Family&) = delete;

  apriltag_family* get() const noexcept { return family_; }
  const std::string& name() const noexcept { return name_; }

 private:
  std::string name_;
  apriltag_family* family_ = nullptr;
  void (*destroy_)(apriltag_family*) = nullptr;
};

}  // namespace ptzcov::vision
