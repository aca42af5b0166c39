// Ray-cast room, homography-warped tag bitmaps, rendered at 2x and box-filtered for smooth edges.
#include "ptzcov/camsim/render.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

void render_room(const Scene& scene, const SimCamera& cam, const Eigen::Matrix3d& rot,
                 const Intrinsics& k, cv::Mat& out) {
  const Eigen::Vector3d c = cam.cal.position;
  for (int row = 0; row < out.rows; ++row) {
    auto* px = out.ptr<cv::Vec3b>(row);
    for (int col = 0; col < out.cols; ++col) {
      const Eigen::Vector3d ray_c((col + 0.5 - k.cx) / k.f, (row + 0.5 - k.cy) / k.f, 1.0);
      const Eigen::Vector3d d = rot * ray_c;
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
      px[col] = surface_colour(c + t_exit * d, face);
    }
  }
}

void render_tag(const Tag& tag, const SimCamera& cam, const Eigen::Matrix3d& rot,
                const Intrinsics& k, cv::Mat& out) {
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
  for (double i : {0.0, 1.0 * bitmap.cols}) {
    for (double j : {0.0, 1.0 * bitmap.rows}) {
      if ((h * Eigen::Vector3d(i, j, 1)).z() <= 1e-6) return;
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
  cv::warpPerspective(texture, out, mcv, out.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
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
  render_room(scene, cam, rot, k, big);
  for (const auto& tag : tags) render_tag(tag, cam, rot, k, big);
  cv::Mat out;
  cv::resize(big, out, cv::Size(cam.width, cam.height), 0, 0, cv::INTER_AREA);
  char label[160];
  std::snprintf(label, sizeof label, "%s  pan %.4f  tilt %.4f  zoom %.4f", cam.id.c_str(), pose.pan,
                pose.tilt, pose.zoom);
  cv::putText(out, label, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  return out;
}

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& image, int quality) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return bytes;
}

}  // namespace ptzcov::camsim
