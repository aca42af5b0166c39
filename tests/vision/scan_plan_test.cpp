// Scan plans on the demo room's cameras and on seeded random calibrations, checked from outside:
// reachability through drivers::to_native, views through drivers::optical_rotation and the
// pinhole, tags as pixels of their corners, the ball as distances to the image's side planes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/vision/scan_plan.hpp"

namespace {

using ptzcov::drivers::Calibration;
using ptzcov::drivers::NativePose;
using ptzcov::vision::ScanOptions;
using ptzcov::vision::ScanPlan;
using ptzcov::vision::ScanView;
constexpr double kDeg = std::numbers::pi / 180.0;

// Not wasteful: the mean number of full images a reachable floor point falls in (the views'
// footprints on the reachable floor over its area) is at most kWaste times what the cells'
// share of the image alone forces, 1 / (u_x u_y), where u is the fraction of the image's width
// or height a cell may span at the centre: 1 - overlap, or less when the ball of a tag at the
// nearest reachable point needs a wider margin. The rest is rows' and pan steps' rounding and
// the floor's perspective (an oblique view's image reaches far past its cell). The random sweep
// below peaks at 1.94 (a six-view plan, where whole cells round most), the demo at 1.5.
constexpr double kWaste = 2.25;

struct Case {
  Calibration cal;
  Eigen::Vector3d site_min, site_max;
  int width = 640, height = 360;
  ScanOptions options;
};

double inherent_multiplicity(const Case& c, const ScanPlan& plan) {
  const double ball =
      std::tan(std::asin(c.options.tag_size_m * std::sqrt(0.5) / plan.near_distance_m));
  const double tan_y = std::tan(plan.half_angle);
  const double tan_x = tan_y * c.width / c.height;
  const double uy = std::min(1.0 - c.options.overlap, 1.0 - ball / tan_y);
  const double ux = std::min(1.0 - c.options.overlap, 1.0 - ball / tan_x);
  return 1.0 / (ux * uy);
}

struct Frame {
  Eigen::Matrix3d r;  // optical axes, site frame
  double f;
};

Frame frame_of(const Case& c, const ScanView& v) {
  return {ptzcov::drivers::optical_rotation(c.cal, v.pose),
          0.5 * c.height / std::tan(v.half_angle)};
}

std::optional<Eigen::Vector2d> pixel(const Case& c, const Frame& fr, const Eigen::Vector3d& p) {
  const Eigen::Vector3d pc = fr.r.transpose() * (p - c.cal.position);
  if (pc.z() <= 0.0) return std::nullopt;
  return Eigen::Vector2d(fr.f * pc.x() / pc.z() + 0.5 * c.width,
                         fr.f * pc.y() / pc.z() + 0.5 * c.height);
}

// Smallest distance from p to the planes through the image's four edges (negative outside).
double side_clearance(const Case& c, const Frame& fr, const Eigen::Vector3d& p) {
  const Eigen::Vector3d pc = fr.r.transpose() * (p - c.cal.position);
  const double ax = 0.5 * c.width / fr.f, ay = 0.5 * c.height / fr.f;
  const double nx = std::sqrt(1.0 + ax * ax), ny = std::sqrt(1.0 + ay * ay);
  return std::min({(ax * pc.z() - pc.x()) / nx, (ax * pc.z() + pc.x()) / nx,
                   (ay * pc.z() - pc.y()) / ny, (ay * pc.z() + pc.y()) / ny});
}

bool reachable(const Calibration& cal, const Eigen::Vector3d& q) {
  const Eigen::Vector3d v = (q - cal.position).normalized();
  const NativePose pose = ptzcov::drivers::to_native(cal, v, cal.zoom.alpha_hi());
  return ptzcov::drivers::direction(cal, pose.pan, pose.tilt).dot(v) >= 1.0 - 1e-12;
}

std::vector<double> scanned_planes(const Case& c) {
  std::vector<double> z = c.options.heights;
  z.push_back(c.site_min.z());
  std::erase_if(z, [&](double h) { return h >= c.cal.position.z(); });
  return z;
}

// Area of the site rectangle at height z inside the view's full image (clipped by its four
// edge half-planes, each linear in the point: f X + (w/2) Z >= 0 and so on).
double footprint_area(const Case& c, const Frame& fr, double z) {
  std::vector<Eigen::Vector2d> poly = {{c.site_min.x(), c.site_min.y()},
                                       {c.site_max.x(), c.site_min.y()},
                                       {c.site_max.x(), c.site_max.y()},
                                       {c.site_min.x(), c.site_max.y()}};
  const double hw = 0.5 * c.width, hh = 0.5 * c.height;
  const std::vector<Eigen::Vector3d> rows_c = {
      {fr.f, 0, hw}, {-fr.f, 0, hw}, {0, fr.f, hh}, {0, -fr.f, hh}};
  for (const auto& k : rows_c) {
    const Eigen::Vector3d n = fr.r * k;  // value(q) = n . (q - c)
    auto value = [&](const Eigen::Vector2d& q) {
      return n.dot(Eigen::Vector3d(q.x(), q.y(), z) - c.cal.position);
    };
    std::vector<Eigen::Vector2d> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const auto& a = poly[i];
      const auto& b = poly[(i + 1) % poly.size()];
      const double va = value(a), vb = value(b);
      if (va >= 0) out.push_back(a);
      if ((va >= 0) != (vb >= 0)) out.push_back(a + va / (va - vb) * (b - a));
    }
    poly = out;
  }
  double area = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    area += 0.5 * (a.x() * b.y() - a.y() * b.x());
  }
  return std::abs(area);
}

struct Checked {
  int reachable = 0;
  int uncovered = 0;
  double far_sampled = 0.0;
  double multiplicity = 0.0;  // mean number of full images a reachable sample falls in
  std::string first_miss;
};

// Samples the scanned planes; each reachable point must have one view holding it inside the
// shrunk image, a flat tag centred there (random yaw) by its corners, and the ball of radius
// r by its clearance from the image's side planes.
Checked check_plan(const Case& c, const ScanPlan& plan, int samples, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = c.options.tag_size_m * std::sqrt(0.5);
  const double o = c.options.overlap;
  std::vector<Frame> frames;
  for (const auto& v : plan.views) frames.push_back(frame_of(c, v));
  const auto planes = scanned_planes(c);
  Checked out;
  long seen = 0;
  for (int n = 0; n < samples; ++n) {
    const double z = planes[static_cast<std::size_t>(n) % planes.size()];
    const Eigen::Vector3d q(c.site_min.x() + (c.site_max.x() - c.site_min.x()) * u(rng),
                            c.site_min.y() + (c.site_max.y() - c.site_min.y()) * u(rng), z);
    if (!reachable(c.cal, q)) continue;
    ++out.reachable;
    out.far_sampled = std::max(out.far_sampled, (q - c.cal.position).norm());
    const double yaw = 2.0 * std::numbers::pi * u(rng);
    bool covered = false;
    for (const auto& fr : frames) {
      const auto centre = pixel(c, fr, q);
      if (!centre) continue;
      const bool inside =
          centre->x() >= 0 && centre->x() <= c.width && centre->y() >= 0 && centre->y() <= c.height;
      seen += inside ? 1 : 0;
      if (covered) continue;
      if (std::abs(centre->x() - 0.5 * c.width) > (1.0 - o) * 0.5 * c.width + 1e-6 ||
          std::abs(centre->y() - 0.5 * c.height) > (1.0 - o) * 0.5 * c.height + 1e-6) {
        continue;
      }
      if (side_clearance(c, fr, q) < r - 1e-9) continue;
      bool corners = true;
      for (int k = 0; k < 4 && corners; ++k) {
        const double a = yaw + k * 0.5 * std::numbers::pi;
        const auto px = pixel(c, fr, q + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
        corners = px && px->x() >= 0 && px->x() <= c.width && px->y() >= 0 && px->y() <= c.height;
      }
      covered = corners;
    }
    if (!covered) {
      if (out.uncovered++ == 0) {
        out.first_miss = "(" + std::to_string(q.x()) + ", " + std::to_string(q.y()) + ", " +
                         std::to_string(q.z()) + ")";
      }
    }
  }
  out.multiplicity = out.reachable ? static_cast<double>(seen) / out.reachable : 0.0;
  return out;
}

// The properties every plan has, whatever the case: poses reachable and at the plan's zoom,
// every view's image meeting a scanned plane of the site, the zoom the widest that resolves the
// far side (or a flag), far_distance_m the farthest reachable point, rows served serpentine.
void check_invariants(const Case& c, const ScanPlan& plan, const Checked& k) {
  const auto& cal = c.cal;
  EXPECT_LE(plan.views.size(), static_cast<std::size_t>(c.options.max_views));
  EXPECT_LE(k.far_sampled, plan.far_distance_m + 1e-9);
  const double f = 0.5 * c.height / std::tan(plan.half_angle);
  EXPECT_NEAR(plan.far_tag_pixels, f * c.options.tag_size_m / std::max(plan.far_distance_m, 1e-300),
              1e-9 * plan.far_tag_pixels);
  if (plan.far_distance_m > 0) {
    if (plan.resolution_met) {
      EXPECT_GE(plan.far_tag_pixels, c.options.min_tag_pixels * (1 - 1e-9));
      // Widest: no wider zoom is left, or a wider one would resolve less than asked.
      EXPECT_TRUE(plan.half_angle >= cal.zoom.alpha_hi() - 1e-12 ||
                  plan.far_tag_pixels <= c.options.min_tag_pixels * (1 + 1e-6))
          << plan.far_tag_pixels;
    } else {
      EXPECT_LT(plan.far_tag_pixels, c.options.min_tag_pixels);
      EXPECT_TRUE(plan.half_angle <= cal.zoom.alpha_lo() + 1e-12 ||
                  plan.note.find("widened") != std::string::npos)
          << plan.note;
    }
  }
  const auto planes = scanned_planes(c);
  int previous_row = -1;
  for (std::size_t i = 0; i < plan.views.size(); ++i) {
    const auto& v = plan.views[i];
    EXPECT_GE(v.pose.pan, cal.pan.native_min);
    EXPECT_LE(v.pose.pan, cal.pan.native_max);
    EXPECT_GE(v.pose.tilt, cal.tilt.native_min);
    EXPECT_LE(v.pose.tilt, cal.tilt.native_max);
    EXPECT_NEAR(v.half_angle, plan.half_angle, 1e-12);
    EXPECT_LT((v.direction - ptzcov::drivers::direction(cal, v.pose.pan, v.pose.tilt)).norm(),
              1e-12);
    double area = 0.0;
    for (double z : planes) area += footprint_area(c, frame_of(c, v), z);
    EXPECT_GT(area, 0.0) << "view " << i << " sees none of the site";
    EXPECT_GE(v.row, previous_row) << "rows out of order at view " << i;
    previous_row = v.row;
  }
  // Serpentine: pan monotone along each row, each row entered at its end nearer the last view.
  auto pan_of = [&](const ScanView& v) { return cal.pan.to_angle(v.pose.pan); };
  auto tilt_of = [&](const ScanView& v) { return cal.tilt.to_angle(v.pose.tilt); };
  auto cost = [&](const ScanView& a, const ScanView& b) {
    return std::max(std::abs(pan_of(a) - pan_of(b)), std::abs(tilt_of(a) - tilt_of(b)));
  };
  std::size_t start = 0;
  while (start < plan.views.size()) {
    std::size_t end = start;
    while (end + 1 < plan.views.size() && plan.views[end + 1].row == plan.views[start].row) ++end;
    if (end > start + 1) {
      const double dir = pan_of(plan.views[start + 1]) - pan_of(plan.views[start]);
      for (std::size_t i = start + 1; i < end; ++i) {
        EXPECT_GT((pan_of(plan.views[i + 1]) - pan_of(plan.views[i])) * dir, 0.0);
      }
    }
    const bool pole_view = start == end;  // a single view: its pan is free, nothing to choose
    if (start > 0 && !pole_view && end + 1 < plan.views.size()) {
      EXPECT_LE(cost(plan.views[start - 1], plan.views[start]),
                cost(plan.views[start - 1], plan.views[end]) + 1e-12);
    }
    start = end + 1;
  }
}

Case demo_case(const ptzcov::camsim::Scene& scene, std::size_t i) {
  Case c;
  c.cal = scene.cameras[i].cal;
  c.site_min = scene.room_min;
  c.site_max = scene.room_max;
  c.width = scene.cameras[i].width;
  c.height = scene.cameras[i].height;
  c.options.tag_size_m = scene.tags.front().size;
  return c;
}

ptzcov::camsim::Scene demo() {
  return ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
}

TEST(ScanPlan, DemoRoomFloorIsCoveredAtTheWidestZoom) {
  const auto scene = demo();
  std::mt19937 rng(9001);
  for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
    const Case c = demo_case(scene, i);
    const ScanPlan plan =
        ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
    const Checked k = check_plan(c, plan, 20000, rng);
    // Every floor point is reachable from a ceiling camera that pans all round and tilts to
    // the nadir; the room's far corner is 8.2 m or so away, where the widest zoom still gives a
    // 0.35 m tag well over 24 pixels, so the plan is at the widest zoom.
    EXPECT_EQ(k.reachable, 20000);
    EXPECT_EQ(k.uncovered, 0) << scene.cameras[i].id << " misses " << k.first_miss;
    EXPECT_TRUE(plan.complete) << plan.note;
    EXPECT_TRUE(plan.resolution_met) << plan.note;
    EXPECT_NEAR(plan.half_angle, c.cal.zoom.alpha_hi(), 1e-12);
    EXPECT_LE(k.multiplicity, kWaste * inherent_multiplicity(c, plan));
    EXPECT_GE(plan.far_distance_m, k.far_sampled);
    EXPECT_LT(plan.far_distance_m, k.far_sampled + 0.05);
    check_invariants(c, plan, k);
    std::printf(
        "ScanPlan demo %s: %zu views in %d rows, half-angle %.2f deg (zoom %.3f), far corner "
        "%.2f m -> tag %.1f px, each floor point in %.2f images on average (%.2f forced)\n",
        scene.cameras[i].id.c_str(), plan.views.size(), plan.rows, plan.half_angle / kDeg,
        plan.zoom, plan.far_distance_m, plan.far_tag_pixels, k.multiplicity,
        inherent_multiplicity(c, plan));
  }
}

TEST(ScanPlan, DemoRoomWithATableTopAndSmallTags) {
  const auto scene = demo();
  std::mt19937 rng(9002);
  for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
    Case c = demo_case(scene, i);
    c.options.tag_size_m = 0.08;  // 0.08 m at 8 m needs a narrower zoom than the widest
    c.options.heights = {0.75};
    const ScanPlan plan =
        ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
    const Checked k = check_plan(c, plan, 20000, rng);
    EXPECT_EQ(k.uncovered, 0) << scene.cameras[i].id << " misses " << k.first_miss;
    EXPECT_TRUE(plan.complete) << plan.note;
    EXPECT_TRUE(plan.resolution_met) << plan.note;
    EXPECT_LT(plan.half_angle, c.cal.zoom.alpha_hi());
    EXPECT_NEAR(plan.far_tag_pixels, 24.0, 1e-6);
    EXPECT_LE(k.multiplicity, kWaste * inherent_multiplicity(c, plan));
    check_invariants(c, plan, k);
    std::printf(
        "ScanPlan demo %s, 0.08 m tags, floor and a 0.75 m table top: %zu views in %d "
        "rows, half-angle %.2f deg\n",
        scene.cameras[i].id.c_str(), plan.views.size(), plan.rows, plan.half_angle / kDeg);
  }
}

Case random_case(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * u(rng); };
  auto pick = [&](int n) { return static_cast<int>(u(rng) * n) % n; };
  Case c;
  c.site_min = {uni(-5, 5), uni(-5, 5), uni(-1, 1)};
  c.site_max = c.site_min + Eigen::Vector3d(uni(3, 12), uni(3, 12), uni(2.5, 6));
  const Eigen::Vector3d size = c.site_max - c.site_min;
  c.cal.position =
      c.site_min + Eigen::Vector3d(size.x() * u(rng), size.y() * u(rng), size.z() * uni(0.5, 0.98));
  const double yaw = uni(-180, 180) * kDeg;
  const int mount = pick(4);
  switch (mount) {
    case 0:  // level ceiling or pole mount
      c.cal.mount = ptzcov::drivers::rotation_ypr(yaw, 0, 0);
      break;
    case 1:  // slightly crooked
      c.cal.mount = ptzcov::drivers::rotation_ypr(yaw, uni(-25, 25) * kDeg, uni(-25, 25) * kDeg);
      break;
    case 2:  // on a wall or a bracket: the pan axis far from vertical
      c.cal.mount = ptzcov::drivers::rotation_ypr(yaw, uni(50, 90) * kDeg, uni(-10, 10) * kDeg);
      break;
    default:  // upside down: looks down with positive tilt
      c.cal.mount = ptzcov::drivers::rotation_ypr(yaw, 0, std::numbers::pi);
      break;
  }
  const double natives[][2] = {{-1, 1}, {0, 1}, {-1000, 1000}};
  const auto& np = natives[pick(3)];
  c.cal.pan.native_min = np[0];
  c.cal.pan.native_max = np[1];
  switch (pick(3)) {
    case 0:
      c.cal.pan.angle_at_min = -std::numbers::pi;
      c.cal.pan.angle_at_max = std::numbers::pi;
      break;
    case 1:
      c.cal.pan.angle_at_min = -200 * kDeg;
      c.cal.pan.angle_at_max = 200 * kDeg;
      break;
    default: {
      const double lo = uni(-180, 0) * kDeg;
      c.cal.pan.angle_at_min = lo;
      c.cal.pan.angle_at_max = lo + uni(40, 340) * kDeg;
      break;
    }
  }
  if (u(rng) < 0.3) std::swap(c.cal.pan.angle_at_min, c.cal.pan.angle_at_max);
  const auto& nt = natives[pick(3)];
  c.cal.tilt.native_min = nt[0];
  c.cal.tilt.native_max = nt[1];
  const double tilts[][2] = {{-90, 0}, {-90, 30}, {-75, -5}, {-90, 90}, {0, 90}, {-60, 10}};
  const auto& tr = tilts[pick(6)];
  // Upside down, down is positive tilt.
  const double flip = mount == 3 ? -1.0 : 1.0;
  c.cal.tilt.angle_at_min = flip * tr[0] * kDeg;
  c.cal.tilt.angle_at_max = flip * tr[1] * kDeg;
  if (u(rng) < 0.3) std::swap(c.cal.tilt.angle_at_min, c.cal.tilt.angle_at_max);
  ptzcov::drivers::Lens lens;
  lens.wide_vfov = uni(30, 70) * kDeg;
  lens.tele_vfov = uni(2, 10) * kDeg;
  lens.zoom_ratio = uni(4, 30);
  c.cal.zoom = ptzcov::drivers::default_zoom_table(lens, 0.0, 1.0, 2 + pick(40));
  const int images[][2] = {{640, 360}, {1280, 720}, {800, 600}, {1920, 1080}, {352, 288}};
  const auto& im = images[pick(5)];
  c.width = im[0];
  c.height = im[1];
  c.options.tag_size_m = uni(0.1, 0.4);
  c.options.min_tag_pixels = uni(16, 40);
  c.options.overlap = uni(0.0, 0.5);
  c.options.max_views = 4000;
  // A table top at least a metre below the lens.
  if (u(rng) < 0.3 && c.cal.position.z() - 1.0 > c.site_min.z()) {
    c.options.heights = {uni(c.site_min.z(), c.cal.position.z() - 1.0)};
  }
  return c;
}

TEST(ScanPlan, RandomCalibrationsCoverWhatTheyReach) {
  std::mt19937 rng(20240909);
  int planned = 0, empty = 0, far_flagged = 0, widened = 0;
  std::size_t most = 0;
  double worst_multiplicity = 0.0, worst_waste = 0.0;
  for (int n = 0; n < 80; ++n) {
    const Case c = random_case(rng);
    ASSERT_FALSE(ptzcov::drivers::validate(c.cal)) << *ptzcov::drivers::validate(c.cal);
    const ScanPlan plan =
        ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
    const Checked k = check_plan(c, plan, 4000, rng);
    SCOPED_TRACE("case " + std::to_string(n) + ": " + plan.note);
    EXPECT_TRUE(plan.complete);
    EXPECT_EQ(k.uncovered, 0) << "first miss " << k.first_miss;
    if (plan.far_distance_m == 0.0) {
      ++empty;
      EXPECT_TRUE(plan.views.empty());
      EXPECT_EQ(k.reachable, 0);
      continue;
    }
    ++planned;
    const double forced = inherent_multiplicity(c, plan);
    if (k.reachable >= 100) {
      EXPECT_LE(k.multiplicity, kWaste * forced);
      worst_waste = std::max(worst_waste, k.multiplicity / forced);
    }
    check_invariants(c, plan, k);
    far_flagged += plan.note.find("narrowest") != std::string::npos;
    widened += plan.note.find("widened") != std::string::npos;
    most = std::max(most, plan.views.size());
    worst_multiplicity = std::max(worst_multiplicity, k.multiplicity);
  }
  std::printf(
      "ScanPlan random: %d plans (%d cameras reach none of the site), %d with far tags "
      "small at the narrowest zoom, %d widened for near tags, up to %zu views, worst "
      "multiplicity %.2f, at most %.2f times the forced one\n",
      planned, empty, far_flagged, widened, most, worst_multiplicity, worst_waste);
  EXPECT_GE(planned, 60);  // the sweep must mostly plan something
}

TEST(ScanPlan, FarDistanceIsTheFarthestReachablePoint) {
  // A dense grid over the floor finds nothing farther than far_distance_m, and something
  // almost as far: the candidates are exact, not a sample.
  std::mt19937 rng(77);
  for (int n = 0; n < 40; ++n) {
    const Case c = random_case(rng);
    const ScanPlan plan =
        ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
    const int grid = 300;
    double far = 0.0;
    for (double z : scanned_planes(c)) {
      for (int i = 0; i <= grid; ++i) {
        for (int j = 0; j <= grid; ++j) {
          const Eigen::Vector3d q(c.site_min.x() + (c.site_max.x() - c.site_min.x()) * i / grid,
                                  c.site_min.y() + (c.site_max.y() - c.site_min.y()) * j / grid, z);
          if (reachable(c.cal, q)) far = std::max(far, (q - c.cal.position).norm());
        }
      }
    }
    const double spacing = (c.site_max - c.site_min).head<2>().norm() / grid;
    SCOPED_TRACE("case " + std::to_string(n));
    EXPECT_LE(far, plan.far_distance_m + 1e-9);
    if (far > 0) {
      EXPECT_GE(far, plan.far_distance_m - 3 * spacing);
    }
  }
}

TEST(ScanPlan, NarrowestZoomIsFlaggedWhenTheFarSideIsTooFar) {
  const auto scene = demo();
  Case c = demo_case(scene, 1);
  c.site_max = {60.0, 40.0, 4.0};  // a hall: the far corner ~70 m away
  c.options.tag_size_m = 0.05;
  c.options.max_views = 100000;
  const ScanPlan plan =
      ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
  EXPECT_FALSE(plan.resolution_met);
  EXPECT_NEAR(plan.half_angle, c.cal.zoom.alpha_lo(), 1e-12);
  EXPECT_NE(plan.note.find("narrowest"), std::string::npos) << plan.note;
  EXPECT_LT(plan.far_tag_pixels, 24.0);
  EXPECT_GT(plan.far_distance_m, 69.0);
}

TEST(ScanPlan, MaxViewsCutsThePlanAndSaysSo) {
  const auto scene = demo();
  Case c = demo_case(scene, 0);
  const ScanPlan full =
      ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
  ASSERT_GT(full.views.size(), 5u);
  c.options.max_views = 5;
  const ScanPlan cut =
      ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
  EXPECT_FALSE(cut.complete);
  ASSERT_EQ(cut.views.size(), 5u);
  EXPECT_NE(cut.note.find("max_views"), std::string::npos) << cut.note;
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(cut.views[i].pose.pan, full.views[i].pose.pan);
    EXPECT_EQ(cut.views[i].pose.tilt, full.views[i].pose.tilt);
  }
}

TEST(ScanPlan, WiderOverlapNeedsMoreViews) {
  // Below about 0.26 the ball of a 0.35 m tag under the camera sets the margin, not the overlap.
  const auto scene = demo();
  Case c = demo_case(scene, 2);
  std::vector<std::size_t> views;
  for (double overlap : {0.0, 0.2, 0.4, 0.6}) {
    c.options.overlap = overlap;
    views.push_back(
        ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options)
            .views.size());
  }
  EXPECT_EQ(views[0], views[1]);
  EXPECT_LT(views[1], views[2]);
  EXPECT_LT(views[2], views[3]);
}

TEST(ScanPlan, APlaneJustUnderTheLensIsReportedNotPlanned) {
  const auto scene = demo();
  Case c = demo_case(scene, 0);  // lens at 3.85 m, 0.35 m tags: r = 0.247 m
  c.options.heights = {3.6};     // 0.25 m below: the ball fits no view of 28 degrees
  ScanPlan plan =
      ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
  EXPECT_FALSE(plan.complete);
  EXPECT_TRUE(plan.views.empty());
  EXPECT_NEAR(plan.near_distance_m, 0.25, 1e-9);
  EXPECT_NE(plan.note.find("no view holds a tag whole"), std::string::npos) << plan.note;
  c.options.heights = {3.7};  // 0.15 m below: inside the tag's radius
  plan = ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
  EXPECT_FALSE(plan.complete);
  EXPECT_NE(plan.note.find("within a tag's radius"), std::string::npos) << plan.note;
  c.options.heights = {3.85, 4.0};  // at and above the lens: skipped, the floor still planned
  plan = ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
  EXPECT_TRUE(plan.complete);
  EXPECT_FALSE(plan.views.empty());
  EXPECT_NE(plan.note.find("not below the camera"), std::string::npos) << plan.note;
}

TEST(ScanPlan, BadArgumentsNameTheField) {
  const auto scene = demo();
  const Case good = demo_case(scene, 0);
  auto expect_field = [&](const Case& c, const std::string& field) {
    try {
      ptzcov::vision::plan_scan(c.cal, c.site_min, c.site_max, c.width, c.height, c.options);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field + ":", 0), 0u) << e.what();
    }
  };
  auto with = [&](auto change) {
    Case c = good;
    change(c);
    return c;
  };
  expect_field(with([](Case& c) { c.options.tag_size_m = 0; }), "tag_size_m");
  expect_field(with([](Case& c) { c.options.tag_size_m = -0.1; }), "tag_size_m");
  expect_field(with([](Case& c) { c.options.tag_size_m = NAN; }), "tag_size_m");
  expect_field(with([](Case& c) { c.options.min_tag_pixels = 0; }), "min_tag_pixels");
  expect_field(with([](Case& c) { c.options.overlap = -0.01; }), "overlap");
  expect_field(with([](Case& c) { c.options.overlap = 0.9; }), "overlap");
  expect_field(with([](Case& c) { c.options.max_views = 0; }), "max_views");
  expect_field(with([](Case& c) { c.options.heights = {0.5, 9.0}; }), "heights[1]");
  expect_field(with([](Case& c) { c.width = 0; }), "width");
  expect_field(with([](Case& c) { c.height = -360; }), "height");
  expect_field(with([](Case& c) { c.site_min.x() = INFINITY; }), "site_min");
  expect_field(with([](Case& c) { c.site_max.y() = NAN; }), "site_max");
  expect_field(with([](Case& c) { c.site_max.x() = c.site_min.x(); }), "site_max");
  expect_field(with([](Case& c) { c.site_max.z() = c.site_min.z() - 1; }), "site_max");
  expect_field(with([](Case& c) { c.cal.zoom.points.resize(1); }), "cal");
  expect_field(with([](Case& c) { c.cal.mount(0, 0) = 2; }), "cal");
}

}  // namespace
