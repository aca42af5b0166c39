// Scan planning in the mount's pan/tilt angles: rows of cells (a pan step x a tilt band), each
// cell checked exactly against its view's image, laid out over the part of each row that sees
// the site, then served in serpentine order.
#include "ptzcov/vision/scan_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "scan_cells.hpp"
#include "scan_site.hpp"

namespace ptzcov::vision {

namespace {

using scan::Frustum;
using scan::Reach;
using scan::Site;

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kHalfPi = 0.5 * kPi;
constexpr int kBandCandidates = 16;
constexpr int kFine = 8;  // a row's cells are placed to 1/kFine of a step

struct Row {
  double t1 = 0.0, t2 = 0.0;  // band
  double tilt = 0.0;          // of its views
  double step = 0.0;          // pan width of its cells
  bool pole = false;          // one view along the pan axis: the cap is the cell
  std::vector<double> pans;   // view pans (mount angles), rising
};

// Pans of the views whose cells (width `step`) hold every direction of band [t1, t2] that sees
// the site: laid greedily from the start of each stretch that does, to 1/kFine of a step, each
// view's pan within the range.
std::vector<double> lay_out(const Reach& r, const Site& site, double t1, double t2, double step) {
  const double span = r.span;
  if (step >= span) {
    if (!scan::sees(r, site, r.pan_lo, r.pan_lo + span, t1, t2)) return {};
    return {r.pan_lo + 0.5 * span};
  }
  const int coarse = static_cast<int>(std::ceil(span / step - 1e-9));
  const double width = span / coarse;
  const double fine = width / kFine;
  const int n = coarse * kFine;
  std::vector<bool> need(static_cast<std::size_t>(n), false);
  bool any = false, all = true;
  for (int k = 0; k < coarse; ++k) {
    const double p = r.pan_lo + k * width;
    const bool coarse_sees = scan::sees(r, site, p, p + width, t1, t2);
    for (int i = 0; i < kFine; ++i) {
      const double q = p + i * fine;
      const bool s = coarse_sees && scan::sees(r, site, q, q + fine, t1, t2);
      need[static_cast<std::size_t>(k * kFine + i)] = s;
      any = any || s;
      all = all && s;
    }
  }
  std::vector<double> pans;
  if (!any) return pans;
  // Cells cover [start, start + step]: whole fine cells from the one they start at.
  const int per_cell = std::max(1, static_cast<int>(std::floor(step / fine + 1e-9)));
  auto place = [&](double start) {
    double centre = start + 0.5 * step;
    if (centre > r.pan_hi) centre -= kTwoPi;  // the same direction, within a wrapping range
    pans.push_back(centre);
  };
  if (!r.wraps) {
    for (int i = 0; i < n;) {
      if (!need[static_cast<std::size_t>(i)]) {
        ++i;
        continue;
      }
      const double start = std::min(r.pan_lo + i * fine, r.pan_hi - step);
      place(start);
      while (i < n && r.pan_lo + (i + 1) * fine <= start + step + 1e-12 * span) ++i;
    }
  } else if (all) {
    for (int k = 0; k < coarse; ++k) place(r.pan_lo + k * width);
  } else {
    // Round the circle from just after a stretch that does not see the site.
    int first = 0;
    while (need[static_cast<std::size_t>(first)] ||
           !need[static_cast<std::size_t>((first + 1) % n)]) {
      ++first;
    }
    for (int j = first + 1; j <= first + n;) {
      if (!need[static_cast<std::size_t>(j % n)]) {
        ++j;
        continue;
      }
      place(r.pan_lo + (j % n) * fine);
      j += per_cell;
    }
  }
  std::sort(pans.begin(), pans.end());
  return pans;
}

// Bands from the lowest tilt up. A band that sees none of the site is taken as wide as it comes;
// otherwise each is the candidate (pole caps among them) that covers the most solid angle per
// view it needs. Empty when some band that sees the site fits no view.
std::vector<Row> tile_rows(const Reach& reach, const Site& site, const Frustum& f, double alpha) {
  std::vector<Row> rows;
  auto blind = [&](double t1, double t2) {
    return !scan::sees(reach, site, reach.pan_lo, reach.pan_lo + reach.span, t1, t2);
  };
  auto band = [&](double a, double b) {
    const double step = scan::widest_step(f, a, b, reach.span);
    Row row{a, b, 0.5 * (a + b), step, false, {}};
    if (step > 0.0) row.pans = lay_out(reach, site, a, b, step);
    return row;
  };
  double a = reach.tilt_lo;
  while (a < reach.tilt_hi - 1e-12) {
    if (blind(a, reach.tilt_hi)) {
      rows.push_back({a, reach.tilt_hi, a, 0.0, false, {}});
      break;
    }
    if (blind(a, a + 1e-9)) {
      double lo = a, hi = reach.tilt_hi;  // [a, lo] is blind, [a, hi] is not
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (blind(a, mid) ? lo : hi) = mid;
      }
      rows.push_back({a, lo, a, 0.0, false, {}});
      a = lo;
      continue;
    }
    Row best;
    double best_value = -1.0;
    auto consider = [&](Row row) {
      const double views = static_cast<double>(row.pans.size());
      const double value = views == 0.0 ? std::numeric_limits<double>::infinity()
                                        : (std::sin(row.t2) - std::sin(row.t1)) / views;
      if (value >= best_value * (1.0 - 1e-9)) {
        best = std::move(row);
        best_value = value;
      }
    };
    auto cap = [&](double t1, double t2, double tilt) {
      Row row{t1, t2, tilt, reach.span, true, {}};
      if (!blind(t1, t2)) row.pans = {reach.pan_lo + 0.5 * reach.span};
      return row;
    };
    if (rows.empty() && a <= -kHalfPi + 1e-9) {
      const double top = scan::cap_edge(f, true, reach.tilt_hi);
      if (!std::isnan(top)) consider(cap(a, top, -kHalfPi));
    }
    for (int k = 1; k <= kBandCandidates; ++k) {
      const double b = std::min(a + 2.0 * alpha * k / kBandCandidates, reach.tilt_hi);
      Row row = band(a, b);
      if (row.step > 0.0) consider(std::move(row));
      if (b >= reach.tilt_hi) break;
    }
    if (reach.tilt_hi >= kHalfPi - 1e-9) {
      const double bottom = scan::cap_edge(f, false, a);
      if (!std::isnan(bottom) && bottom <= a) consider(cap(a, kHalfPi, kHalfPi));
    }
    if (best_value < 0.0) {
      // Only a thinner band fits (a tag's ball is large against the view): the widest of those.
      double lo = a, hi = std::min(a + 2.0 * alpha / kBandCandidates, reach.tilt_hi);
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (scan::widest_step(f, a, mid, reach.span) > 0.0 ? lo : hi) = mid;
      }
      if (lo - a < 1e-7) return {};
      consider(band(a, lo));
    }
    a = best.t2;
    rows.push_back(std::move(best));
  }
  return rows;
}

double axis_distance(const drivers::Calibration& cal, const drivers::NativePose& a,
                     const drivers::NativePose& b) {
  return std::max(std::abs(cal.pan.to_angle(a.pan) - cal.pan.to_angle(b.pan)),
                  std::abs(cal.tilt.to_angle(a.tilt) - cal.tilt.to_angle(b.tilt)));
}

void check_arguments(const drivers::Calibration& cal, const Eigen::Vector3d& site_min,
                     const Eigen::Vector3d& site_max, int width, int height, const ScanOptions& o) {
  if (auto e = drivers::validate(cal)) throw std::invalid_argument("cal: " + *e);
  if (!site_min.allFinite()) throw std::invalid_argument("site_min: must be finite");
  if (!site_max.allFinite()) throw std::invalid_argument("site_max: must be finite");
  if (!(site_min.x() < site_max.x()) || !(site_min.y() < site_max.y()) ||
      !(site_min.z() <= site_max.z())) {
    throw std::invalid_argument(
        "site_max: must exceed site_min in x and y (and not be below in z)");
  }
  if (width <= 0) throw std::invalid_argument("width: must be > 0");
  if (height <= 0) throw std::invalid_argument("height: must be > 0");
  if (!(std::isfinite(o.tag_size_m) && o.tag_size_m > 0.0)) {
    throw std::invalid_argument("tag_size_m: must be > 0");
  }
  if (!(std::isfinite(o.min_tag_pixels) && o.min_tag_pixels > 0.0)) {
    throw std::invalid_argument("min_tag_pixels: must be > 0");
  }
  if (!(o.overlap >= 0.0 && o.overlap < 0.9)) {
    throw std::invalid_argument("overlap: must be in [0, 0.9)");
  }
  if (o.max_views < 1) throw std::invalid_argument("max_views: must be >= 1");
  for (std::size_t i = 0; i < o.heights.size(); ++i) {
    if (!(o.heights[i] >= site_min.z() && o.heights[i] <= site_max.z())) {
      throw std::invalid_argument("heights[" + std::to_string(i) +
                                  "]: must lie within the site box's z range");
    }
  }
}

void append_note(std::string& note, const std::string& more) {
  note += note.empty() ? more : "; " + more;
}

}  // namespace

ScanPlan plan_scan(const drivers::Calibration& cal, const Eigen::Vector3d& site_min,
                   const Eigen::Vector3d& site_max, int width, int height,
                   const ScanOptions& options) {
  check_arguments(cal, site_min, site_max, width, height, options);
  const Reach reach = scan::make_reach(cal);
  Site site{site_min.x(), site_min.y(), site_max.x(), site_max.y(), {}};
  const double radius = options.tag_size_m * std::sqrt(0.5);
  const double h = static_cast<double>(height);

  ScanPlan plan;
  std::vector<double> heights = options.heights;
  heights.push_back(site_min.z());
  std::sort(heights.begin(), heights.end());
  heights.erase(std::unique(heights.begin(), heights.end()), heights.end());
  for (double z : heights) {
    if (z < cal.position.z()) {
      site.planes.push_back(z);
    } else {
      append_note(plan.note, "plane z = " + std::to_string(z) + " is not below the camera");
    }
  }
  const scan::Extent extent = scan::extent(reach, site);
  plan.far_distance_m = extent.far;
  plan.near_distance_m = extent.near;

  const double alpha_lo = cal.zoom.alpha_lo();
  const double alpha_hi = cal.zoom.alpha_hi();
  if (plan.far_distance_m <= 0.0) {
    plan.zoom = cal.zoom.to_native(alpha_hi);
    plan.half_angle = cal.zoom.to_alpha(plan.zoom);
    append_note(plan.note, "no reachable point on the scanned planes");
    return plan;
  }
  const double nearest = extent.near;
  const double wanted =
      std::atan(h * options.tag_size_m / (2.0 * options.min_tag_pixels * plan.far_distance_m));
  double alpha = std::clamp(wanted, alpha_lo, alpha_hi);
  if (wanted < alpha_lo) append_note(plan.note, "even the narrowest zoom leaves far tags small");
  const double fit = std::atan(2.0 * radius / nearest);
  if (alpha < fit) {
    alpha = std::min(fit, alpha_hi);
    append_note(plan.note, "zoom widened so that tags near the camera fit whole");
  }
  plan.zoom = cal.zoom.to_native(alpha);
  plan.half_angle = cal.zoom.to_alpha(plan.zoom);
  const double f = 0.5 * h / std::tan(plan.half_angle);
  plan.far_tag_pixels = f * options.tag_size_m / plan.far_distance_m;
  plan.resolution_met = plan.far_tag_pixels >= options.min_tag_pixels * (1.0 - 1e-9);

  if (radius >= nearest) {
    plan.complete = false;
    append_note(plan.note, "the nearest reachable point is within a tag's radius of the camera");
    return plan;
  }
  const Frustum frustum =
      scan::make_frustum(plan.half_angle, width, height, options.overlap, radius / nearest);
  std::vector<Row> rows = tile_rows(reach, site, frustum, plan.half_angle);
  if (rows.empty()) {
    plan.complete = false;
    append_note(plan.note, "no view holds a tag whole at this zoom");
    return plan;
  }
  std::erase_if(rows, [](const Row& row) { return row.pans.empty(); });
  plan.rows = static_cast<int>(rows.size());

  auto make_view = [&](double pan, std::size_t j) {
    const double tilt = rows[j].tilt;
    const drivers::NativePose hint{cal.pan.to_native(pan), cal.tilt.to_native(tilt), plan.zoom};
    ScanView view;
    view.pose =
        drivers::to_native(cal, cal.mount * scan::mount_dir(pan, tilt), plan.half_angle, hint);
    view.direction = drivers::direction(cal, view.pose.pan, view.pose.tilt);
    view.half_angle = cal.zoom.to_alpha(view.pose.zoom);
    view.row = static_cast<int>(j);
    return view;
  };
  // Serpentine: each row from the end nearer the last view so far.
  for (std::size_t j = 0; j < rows.size(); ++j) {
    std::vector<ScanView> row_views;
    for (double pan : rows[j].pans) row_views.push_back(make_view(pan, j));
    if (!plan.views.empty()) {
      const auto& last = plan.views.back().pose;
      if (axis_distance(cal, last, row_views.back().pose) <
          axis_distance(cal, last, row_views.front().pose)) {
        std::reverse(row_views.begin(), row_views.end());
      }
    }
    plan.views.insert(plan.views.end(), row_views.begin(), row_views.end());
  }
  // A cap's view sees the same whatever its pan: take its neighbour's, saving that move.
  if (plan.views.size() >= 2) {
    for (std::size_t i : {std::size_t{0}, plan.views.size() - 1}) {
      const auto j = static_cast<std::size_t>(plan.views[i].row);
      const auto& next = plan.views[i == 0 ? 1 : i - 1];
      if (rows[j].pole) plan.views[i] = make_view(cal.pan.to_angle(next.pose.pan), j);
    }
  }
  if (plan.views.size() > static_cast<std::size_t>(options.max_views)) {
    append_note(plan.note, "max_views cut the plan at " + std::to_string(options.max_views) +
                               " of " + std::to_string(plan.views.size()) + " views");
    plan.views.resize(static_cast<std::size_t>(options.max_views));
    plan.complete = false;
  }
  return plan;
}

}  // namespace ptzcov::vision
