// The "tags" section, read with fields::Object so that an unknown member is refused by name.
#include "ptzcov/daemon/tags_config.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "ptzcov/fields/reader.hpp"
#include "ptzcov/vision/families.hpp"

namespace ptzcov::daemon {

namespace {

using fields::FieldError;

void check_family(const std::string& name, const std::string& path) {
  if (!vision::is_family(name)) {
    std::string known;
    for (const auto& n : vision::family_names()) known += (known.empty() ? "" : ", ") + n;
    throw FieldError(path, "unknown AprilTag family \"" + name + "\" (known: " + known + ")");
  }
}

void parse_detector(fields::Object j, vision::DetectorOptions& d) {
  j.read_number("decimate", d.decimate);
  j.read_non_negative("sigma", d.sigma);
  j.read_boolean("refine_edges", d.refine_edges);
  j.read_non_negative("decode_sharpening", d.decode_sharpening);
  j.read_integer("threads", d.threads, 1, 64);
  j.finish();
  if (const std::string e = vision::validate(d); !e.empty()) {
    const auto colon = e.find(':');
    throw FieldError(j.path_of(e.substr(0, colon)), e.substr(colon + 2));
  }
}

}  // namespace

double TagsConfig::size_of(const std::string& family, int id) const {
  double family_size = 0.0;
  for (const auto& s : sizes) {
    if (s.family != family) continue;
    if (s.id && *s.id == id) return s.size_m;
    if (!s.id) family_size = s.size_m;
  }
  return family_size > 0.0 ? family_size : size_m;
}

double TagsConfig::smallest_size() const {
  double size = size_m;
  for (const auto& s : sizes) size = size > 0.0 ? std::min(size, s.size_m) : s.size_m;
  return size;
}

TagsConfig parse_tags(const nlohmann::json& section, const std::string& path) {
  TagsConfig t;
  t.enabled = true;
  fields::Object j(section, path);
  if (const auto* families = j.find("families")) {
    const auto& list = fields::array(*families, j.path_of("families"));
    if (list.empty()) throw FieldError(j.path_of("families"), "must name at least one family");
    t.detector.families.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string p = fields::index(j.path_of("families"), i);
      const std::string name = fields::string(list[i], p);
      check_family(name, p);
      for (const auto& f : t.detector.families) {
        if (f == name) throw FieldError(p, "\"" + name + "\" given twice");
      }
      t.detector.families.push_back(name);
    }
  }
  j.read_positive("size_m", t.size_m);
  if (const auto* sizes = j.find("sizes")) {
    const auto& list = fields::array(*sizes, j.path_of("sizes"));
    for (std::size_t i = 0; i < list.size(); ++i) {
      fields::Object s(list[i], fields::index(j.path_of("sizes"), i));
      TagSize size;
      size.family = s.string("family");
      check_family(size.family, s.path_of("family"));
      bool known = false;
      for (const auto& f : t.detector.families) known = known || f == size.family;
      if (!known) throw FieldError(s.path_of("family"), "not one of tags.families");
      if (s.has("id")) {
        int id = 0;
        s.read_integer("id", id, 0, 1 << 20);
        size.id = id;
      }
      size.size_m = s.positive("size_m");
      s.finish();
      for (const auto& other : t.sizes) {
        if (other.family == size.family && other.id == size.id) {
          throw FieldError(s.path(), "a second size for the same family and id");
        }
      }
      t.sizes.push_back(size);
    }
  }
  if (t.size_m == 0.0) {
    for (const auto& f : t.detector.families) {
      bool sized = false;
      for (const auto& s : t.sizes) sized = sized || (s.family == f && !s.id);
      if (!sized) {
        throw FieldError(j.path_of("size_m"),
                         "missing: the tags' edge in metres (or a tags.sizes "
                         "entry for family \"" +
                             f + "\" without an id)");
      }
    }
  }
  if (j.has("detector")) parse_detector(j.object("detector"), t.detector);
  if (j.has("density")) {
    fields::Object d = j.object("density");
    d.read_non_negative("weight", t.weight);
    d.read_positive("sigma", t.sigma);
    d.finish();
  }
  if (j.has("scan")) {
    fields::Object s = j.object("scan");
    s.read_boolean("on_start", t.scan_on_start);
    s.read_non_negative("overlap", t.scan_overlap);
    if (t.scan_overlap >= 0.9) throw FieldError(s.path_of("overlap"), "must be in [0, 0.9)");
    s.read_positive("min_tag_pixels", t.min_tag_pixels);
    s.finish();
  }
  j.read_non_negative("recheck_period_s", t.recheck_period_s);
  j.read_positive("forget_after_s", t.forget_after_s);
  j.read_integer("max_hamming", t.max_hamming, 0, 3);
  t.detector.max_hamming = std::max(t.detector.max_hamming, t.max_hamming);
  j.read_non_negative("min_decision_margin", t.min_decision_margin);
  j.read_integer("workers", t.workers, 1, 16);
  j.finish();
  return t;
}

}  // namespace ptzcov::daemon
