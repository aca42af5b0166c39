// Ray-cast room and obstacles, homography-warped tag bitmaps kept only where no obstacle is nearer
// along the pixel's ray, rendered at 2x and box-filtered for smooth edges.
#include "ptzcov/camsim/render.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/imgproc.hpp>

#include "ptzcov/codecs/imencode.hpp"

namespace ptzcov::camsim {

namespace {

constexpr int kSupersample = 2;

struct Intrinsics {
  double f, cx, cy;
};

Intrinsics intrinsics(const SimCamera& cam, const drivers::NativePose& pose, double scale) {
  const double alpha = cam.cal.zoom.to_alpha(pose.zoom);
  return {scale * 0.5 * cam.height / std::tan(alpha), scale * 0.5 * cam.width,
          scale * 0.5 * cam.height};
}

// Bitmaps of tag36h11, built once; the family object is only read after creation.
class TagBitmaps {
 public:
  TagBitmaps() : family_(tag36h11_create()) {}
  ~TagBitmaps() { tag36h11_destroy(family_); }
  TagBitmaps(const TagBitmaps&) = delete;
  TagBitmaps& operator=(const TagBitmaps&) = delete;

  // Full bitmap including the white border, one byte per cell; also the black square's width.
  cv::Mat bitmap(int id, int& width_at_border) {
    std::lock_guard lock(mutex_);
    width_at_border = family_->width_at_border;
    image_u8_t* im = apriltag_to_image(family_, id);
    cv::Mat m(im->height, im->width, CV_8UC1, im->buf, static_cast<std::size_t>(im->stride));
    cv::Mat copy = m.clone();
    image_u8_destroy(im);
    return copy;
  }

 private:
  std::mutex mutex_;
  apriltag_family_t* family_;
};

TagBitmaps& tag_bitmaps() {
  static TagBitmaps bitmaps;
  return bitmaps;
}

// Background shade of a point on the room's boundary; face = axis * 2 + (max side ? 1 : 0).
cv::Vec3b surface_colour(const Eigen::Vector3d& p, int face) {
  auto near_line = [](double x, double period, double half_width) {
    const double r = x - period * std::floor(x / period);
    return r < half_width || r > period - half_width;
  };
  if (face == 4) {  // floor: 0.5 m grid, metre lines darker
    const bool metre = near_line(p.x(), 1.0, 0.015) || near_line(p.y(), 1.0, 0.015);
    const bool half = near_line(p.x(), 0.5, 0.008) || near_line(p.y(), 0.5, 0.008);
    if (metre) return {40, 40, 40};
    if (half) return {90, 90, 90};
    return {135, 140, 140};
  }
  if (face == 5) return {225, 225, 225};  // ceiling
  static const std::array<cv::Vec3b, 4> kWalls = {
      cv::Vec3b{200, 180, 170}, cv::Vec3b{170, 190, 200}, cv::Vec3b{180, 200, 175},
      cv::Vec3b{195, 175, 195}};
  const bool line = near_line(p.z(), 1.0, 0.01);
  const cv::Vec3b c = kWalls[static_cast<std::size_t>(face)];
  return line ? cv::Vec3b{static_cast<uchar>(c[0] - 60), static_cast<uchar>(c[1] - 60),
                          static_cast<uchar>(c[2] - 60)}
              : c;
}

// Flat shade of an obstacle face, by orientation only, so that the edges between faces show:
// face = axis * 2 + (max side ? 1 : 0), as for the room. Greys, unlike the room's colours.
cv::Vec3b obstacle_colour(int face) {
  const uchar g = obstacle_grey(face);
  return {g, g, g};
}

// The boxes as fixed-size vectors (the scene's are 3-D, checked by the scene parser).
struct Box {
  Eigen::Vector3d min, max;
};

// Where the ray c + t d (t > 0) first enters a box: the slab test. The camera stands outside
// every box, so an entry is at t > 0; `face` is the face it enters through.
bool ray_enters(const Box& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d, double& t_in,
                int& face) {
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  int entry = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (c[a] < b.min[a] || c[a] > b.max[a]) return false;
      continue;
    }
    double t0 = (b.min[a] - c[a]) / d[a], t1 = (b.max[a] - c[a]) / d[a];
    int f0 = a * 2;  // through the min side when moving up the axis
    if (t0 > t1) {
      std::swap(t0, t1);
      f0 = a * 2 + 1;
    }
    if (t0 > lo) {
      lo = t0;
      entry = f0;
    }
    hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  if (entry < 0) return false;  // the camera is inside (not in a valid scene)
  t_in = lo;
  face = entry;
  return true;
}

// The pixel's ray in the site frame; its parameter t is depth along the optical axis.
Eigen::Vector3d pixel_ray(const Eigen::Matrix3d& rot, const Intrinsics& k, int col, int row) {
  return rot * Eigen::Vector3d((col + 0.5 - k.cx) / k.f, (row + 0.5 - k.cy) / k.f, 1.0);
}

// Draws the room and the boxes, each pixel the nearest surface along its ray, and returns the
// depth of the nearest box per pixel (infinity where the ray meets none), which decides whether
// a tag drawn later is in front.
cv::Mat render_room(const Scene& scene, const SimCamera& cam, const Eigen::Matrix3d& rot,
                    const Intrinsics& k, cv::Mat& out) {
  const Eigen::Vector3d c = cam.cal.position;
  std::vector<Box> boxes;
  for (const auto& o : scene.obstacles) boxes.push_back({o.min.head<3>(), o.max.head<3>()});
  cv::Mat box_depth(out.rows, out.cols, CV_64FC1,
                    cv::Scalar(std::numeric_limits<double>::infinity()));
  for (int row = 0; row < out.rows; ++row) {
    auto* px = out.ptr<cv::Vec3b>(row);
    auto* depth = box_depth.ptr<double>(row);
    for (int col = 0; col < out.cols; ++col) {
      const Eigen::Vector3d d = pixel_ray(rot, k, col, row);
      double t_exit = std::numeric_limits<double>::infinity();
      int face = 4;
      for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) continue;
        const bool to_max = d[a] > 0.0;
        const double t = ((to_max ? scene.room_max[a] : scene.room_min[a]) - c[a]) / d[a];
        if (t < t_exit) {
          t_exit = t;
          face = a * 2 + (to_max ? 1 : 0);
        }
      }
      double t_box = std::numeric_limits<double>::infinity();
      int box_face = 0;
      for (const Box& b : boxes) {
        double t = 0.0;
        int f = 0;
        if (ray_enters(b, c, d, t, f) && t < t_box) {
          t_box = t;
          box_face = f;
        }
      }
      depth[col] = t_box;
      px[col] = t_box < t_exit ? obstacle_colour(box_face) : surface_colour(c + t_exit * d, face);
    }
  }
  return box_depth;
}

void render_tag(const Tag& tag, const SimCamera& cam, const Eigen::Matrix3d& rot,
                const Intrinsics& k, const cv::Mat& box_depth, bool any_box, cv::Mat& out) {
  const Eigen::Vector3d normal = tag.rotation.col(2);
  if ((cam.cal.position - tag.position).dot(normal) <= 0.0) return;  // seen from behind
  int width_at_border = 0;
  const cv::Mat bitmap = tag_bitmaps().bitmap(tag.id, width_at_border);
  const double cell = tag.size / width_at_border;
  const double half = 0.5 * bitmap.cols;
  // Bitmap cell coordinates (i right, j down) -> site point: A * (i, j, 1).
  Eigen::Matrix3d a;
  a.col(0) = tag.rotation.col(0) * cell;
  a.col(1) = -tag.rotation.col(1) * cell;
  a.col(2) = tag.position - cam.cal.position +
             tag.rotation * Eigen::Vector3d(-half * cell, half * cell, 0.0);
  Eigen::Matrix3d kmat;
  kmat << k.f, 0, k.cx, 0, k.f, k.cy, 0, 0, 1;
  const Eigen::Matrix3d h = kmat * rot.transpose() * a;
  // Refuse tags whose corners are not all in front: the warp would fold them.
  double u_lo = out.cols, u_hi = 0.0, v_lo = out.rows, v_hi = 0.0;
  for (double i : {0.0, 1.0 * bitmap.cols}) {
    for (double j : {0.0, 1.0 * bitmap.rows}) {
      const Eigen::Vector3d q = h * Eigen::Vector3d(i, j, 1);
      if (q.z() <= 1e-6) return;
      u_lo = std::min(u_lo, q.x() / q.z());
      u_hi = std::max(u_hi, q.x() / q.z());
      v_lo = std::min(v_lo, q.y() / q.z());
      v_hi = std::max(v_hi, q.y() / q.z());
    }
  }
  // Texture: nearest-neighbour upscale so the warp's bilinear taps keep cells crisp.
  constexpr int kTexel = 16;
  cv::Mat texture;
  cv::resize(bitmap, texture, {}, kTexel, kTexel, cv::INTER_NEAREST);
  cv::cvtColor(texture, texture, cv::COLOR_GRAY2BGR);
  // OpenCV puts pixel centres at integers: shift by half a pixel on both sides.
  Eigen::Matrix3d to_cont = Eigen::Matrix3d::Identity();
  to_cont(0, 2) = to_cont(1, 2) = 0.5;
  Eigen::Matrix3d from_cont = Eigen::Matrix3d::Identity();
  from_cont(0, 2) = from_cont(1, 2) = -0.5;
  const Eigen::Matrix3d texel_to_cell =
      Eigen::Vector3d(1.0 / kTexel, 1.0 / kTexel, 1.0).asDiagonal();
  const Eigen::Matrix3d m = from_cont * h * texel_to_cell * to_cont;
  cv::Matx33d mcv;
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) mcv(r, col) = m(r, col);
  }
  if (!any_box) {  // nothing can be in front of a tag in the convex room
    cv::warpPerspective(texture, out, mcv, out.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
    return;
  }
  // Warped onto a copy, then taken where the tag's plane is nearer along the pixel's ray than
  // every box (a tag lying on a box's face, within 0.1 mm, is in front of it).
  cv::Mat drawn = out.clone();
  cv::warpPerspective(texture, drawn, mcv, drawn.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  const int c0 = std::max(0, static_cast<int>(std::floor(u_lo)) - 1);
  const int c1 = std::min(out.cols, static_cast<int>(std::ceil(u_hi)) + 1);
  const int r0 = std::max(0, static_cast<int>(std::floor(v_lo)) - 1);
  const int r1 = std::min(out.rows, static_cast<int>(std::ceil(v_hi)) + 1);
  const double plane = normal.dot(tag.position - cam.cal.position);
  constexpr double kOnFaceM = 1e-4;
  for (int row = r0; row < r1; ++row) {
    auto* px = out.ptr<cv::Vec3b>(row);
    const auto* src = drawn.ptr<cv::Vec3b>(row);
    const auto* depth = box_depth.ptr<double>(row);
    for (int col = c0; col < c1; ++col) {
      if (std::isinf(depth[col])) {
        px[col] = src[col];
        continue;
      }
      const Eigen::Vector3d d = pixel_ray(rot, k, col, row);
      const double along = normal.dot(d);
      // The ray meets the tag's plane at t = plane / along (> 0 for a tag seen from the front);
      // the box's face, at depth[col] along the same ray, is nearer or not.
      if (along < 0.0 && plane / along <= depth[col] + kOnFaceM / d.norm()) px[col] = src[col];
    }
  }
}

}  // namespace

std::optional<Eigen::Vector2d> project(const SimCamera& cam, const drivers::NativePose& pose,
                                       const Eigen::Vector3d& point) {
  const Eigen::Matrix3d rot = drivers::optical_rotation(cam.cal, pose);
  const Eigen::Vector3d pc = rot.transpose() * (point - cam.cal.position);
  if (pc.z() <= 1e-9) return std::nullopt;
  const Intrinsics k = intrinsics(cam, pose, 1.0);
  return Eigen::Vector2d(k.f * pc.x() / pc.z() + k.cx, k.f * pc.y() / pc.z() + k.cy);
}

cv::Mat render(const Scene& scene, const SimCamera& cam, const drivers::NativePose& pose) {
  return render(scene, scene.tags, cam, pose);
}

cv::Mat render(const Scene& scene, const std::vector<Tag>& tags, const SimCamera& cam,
               const drivers::NativePose& pose) {
  const Eigen::Matrix3d rot = drivers::optical_rotation(cam.cal, pose);
  const Intrinsics k = intrinsics(cam, pose, kSupersample);
  cv::Mat big(cam.height * kSupersample, cam.width * kSupersample, CV_8UC3);
  const cv::Mat box_depth = render_room(scene, cam, rot, k, big);
  for (const auto& tag : tags)
    render_tag(tag, cam, rot, k, box_depth, !scene.obstacles.empty(), big);
  cv::Mat out;
  cv::resize(big, out, cv::Size(cam.width, cam.height), 0, 0, cv::INTER_AREA);
  char label[160];
  std::snprintf(label, sizeof label, "%s  pan %.4f  tilt %.4f  zoom %.4f", cam.id.c_str(), pose.pan,
                pose.tilt, pose.zoom);
  cv::putText(out, label, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  return out;
}

std::uint8_t obstacle_grey(int face) {
  static constexpr std::array<std::uint8_t, 6> kGreys = {120, 100, 85, 70, 50, 170};
  return kGreys.at(static_cast<std::size_t>(face));  // -x +x -y +y -z +z
}

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& image, int quality) {
  std::vector<std::uint8_t> bytes;
  codecs::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return bytes;
}

}  // namespace ptzcov::camsim
