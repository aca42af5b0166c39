// TagsConfig: the configuration's "tags" section: which AprilTags the cameras look for, how they
// are detected and localised, how the room is scanned for them, and what a found tag adds to the
// density (the paper's (33): weight * exp(-|x - a|^2 / (2 sigma^2)) at each tag a).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ptzcov/vision/detector.hpp"

namespace ptzcov::daemon {

// A tag size for one family, or for one id of it (the id wins over the family, the family over
// the section's size_m).
struct TagSize {
  std::string family;
  std::optional<int> id;
  double size_m = 0.0;

  bool operator==(const TagSize&) const = default;
};

struct TagsConfig {
  bool enabled = false;  // a "tags" section is present
  vision::DetectorOptions detector;
  double size_m = 0.0;  // every tag's edge (the black square), unless `sizes` says otherwise
  std::vector<TagSize> sizes;
  double weight = 10.0;  // the paper's density component
  double sigma = 0.8;
  bool scan_on_start = true;
  double scan_overlap = 0.2;  // of the image, between neighbouring scan views
  double min_tag_pixels =
      24.0;  // a tag's edge in pixels the scan's zoom guarantees at the far side
  double recheck_period_s = 10.0;  // cameras at rest re-check their views; 0: never
  double forget_after_s = 60.0;    // missed by every look that should see it for this long
  // Detections used for localisation: exact codes with a clear margin (a wrong id would put a
  // tag's density where there is none).
  int max_hamming = 0;
  double min_decision_margin = 30.0;
  int workers = 1;  // detection threads, beside the loop and the API

  // The size of a tag; 0 when none is configured for it (it is then ignored).
  double size_of(const std::string& family, int id) const;
  // The smallest size configured: the one a scan's zoom must decode at the far side.
  double smallest_size() const;

  bool operator==(const TagsConfig&) const = default;
};

// Throws fields::FieldError naming the member ("tags.density.sigma", ...) and the reason.
TagsConfig parse_tags(const nlohmann::json& section, const std::string& path = "tags");

}  // namespace ptzcov::daemon
