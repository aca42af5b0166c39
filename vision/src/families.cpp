// One table from name to the library's create/destroy pair, so adding a family is one line.
#include "ptzcov/vision/families.hpp"

#include <algorithm>
#include <stdexcept>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

namespace ptzcov::vision {

namespace {

struct Entry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr Entry kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

const Entry* find(std::string_view name) {
  for (const auto& e : kFamilies) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

}  // namespace

const std::vector<std::string>& family_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& e : kFamilies) n.emplace_back(e.name);
    return n;
  }();
  return names;
}

bool is_family(std::string_view name) {
  return find(name) != nullptr;
}

Family::Family(std::string_view name) : name_(name) {
  const Entry* e = find(name);
  if (e == nullptr) {
    std::string known;
    for (const auto& n : family_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("family: unknown AprilTag family '" + name_ + "' (known: " + known +
                                ")");
  }
  family_ = e->create();
  destroy_ = e->destroy;
}

Family::~Family() {
  if (family_ != nullptr) destroy_(family_);
}

}  // namespace ptzcov::vision
