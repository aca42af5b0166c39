#include "ptzcov/render/render.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ptzcov/codecs/imencode.hpp"
#include "ptzcov/coverage/quality.hpp"
#include "ptzcov/coverage/sight.hpp"

namespace ptzcov::render {
namespace {

using coverage::Camera;
using coverage::Site;

// BGR, chosen to stay apart from each other and from the grey density shading.
const cv::Vec3b kPalette[] = {{40, 40, 220},  {200, 100, 30}, {40, 160, 40}, {0, 140, 255},
                              {170, 60, 160}, {160, 160, 0},  {40, 80, 140}, {200, 40, 230}};
constexpr int kMargin = 24;
constexpr int kDensityLevels = 8;

cv::Vec3b colour(std::size_t camera) {
  return kPalette[camera % std::size(kPalette)];
}
cv::Scalar scalar(cv::Vec3b c) {
  return {double(c[0]), double(c[1]), double(c[2])};
}

// World (x, y) to pixel, y up.
struct View {
  double x0, y0, scale;
  int width, height;
  cv::Point2d px(double x, double y) const {
    return {kMargin + (x - x0) * scale, kMargin + height - (y - y0) * scale};
  }
  cv::Point ipx(double x, double y) const {
    const cv::Point2d p = px(x, y);
    return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
  }
};

// Per (x, y) grid column: density (integrated over z in 3-D) and owner (in 3-D the camera that
// owns most of the column's weight).
struct Columns {
  std::int64_t nx, ny;
  std::vector<double> density;
  std::vector<std::int32_t> owner;
};

Columns columns(const Site& site, const coverage::Raster& raster, std::size_t cameras) {
  const auto& res = site.grid().resolution();
  Columns c{res[0], res[1], {}, {}};
  const auto n = static_cast<std::size_t>(c.nx * c.ny);
  c.density.assign(n, 0.0);
  c.owner.assign(n, -1);
  const std::int64_t nz = site.grid().dim() == 3 ? res[2] : 1;
  std::vector<double> share((cameras + 1) * n, 0.0);
  const auto& w = site.weights();
  for (std::int64_t k = 0; k < nz; ++k) {
    for (std::size_t col = 0; col < n; ++col) {
      const std::size_t idx = static_cast<std::size_t>(k) * n + col;
      c.density[col] += w[idx];
      share[col * (cameras + 1) + static_cast<std::size_t>(raster.owner[idx] + 1)] +=
          w[idx] + 1e-300;
    }
  }
  for (std::size_t col = 0; col < n; ++col) {
    const double* s = &share[col * (cameras + 1)];
    const auto best = std::max_element(s, s + cameras + 1) - s;
    c.owner[col] = static_cast<std::int32_t>(best) - 1;
  }
  return c;
}

void shade(cv::Mat& img, const View& view, const Site& site, const Columns& cols) {
  const auto [lo, hi] = std::minmax_element(cols.density.begin(), cols.density.end());
  const double span = *hi - *lo;
  const double dx = site.grid().spacing(0), dy = site.grid().spacing(1);
  // The grid column under pixel (qx, qy) of the environment's area.
  const auto column_at = [&](int qx, int qy) {
    const double x = (qx + 0.5) / view.scale;
    const double y = (view.height - qy - 0.5) / view.scale;
    const auto ix = std::clamp<std::int64_t>(static_cast<std::int64_t>(x / dx), 0, cols.nx - 1);
    const auto iy = std::clamp<std::int64_t>(static_cast<std::int64_t>(y / dy), 0, cols.ny - 1);
    return static_cast<std::size_t>(iy * cols.nx + ix);
  };
  for (int py = 0; py < view.height; ++py) {
    for (int pxl = 0; pxl < view.width; ++pxl) {
      const auto col = column_at(pxl, py);
      // Level sets: darker with concentration, in a few discrete bands as in the paper.
      double t = span > 0.0 ? (cols.density[col] - *lo) / span : 0.0;
      t = std::floor(std::min(t, 0.999) * kDensityLevels) / kDensityLevels;
      const auto grey = static_cast<unsigned char>(250.0 - 130.0 * t);
      cv::Vec3b pixel(grey, grey, grey);
      if (const std::int32_t o = cols.owner[col]; o >= 0) {
        const cv::Vec3b c = colour(static_cast<std::size_t>(o));
        for (int ch = 0; ch < 3; ++ch) {
          pixel[ch] = static_cast<unsigned char>(0.62 * pixel[ch] + 0.38 * c[ch]);
        }
      }
      img.at<cv::Vec3b>(kMargin + py, kMargin + pxl) = pixel;
    }
  }
  // Cell boundaries in the owner's colour.
  for (int py = 0; py + 1 < view.height; ++py) {
    for (int pxl = 0; pxl + 1 < view.width; ++pxl) {
      const auto owner_at = [&](int qx, int qy) { return cols.owner[column_at(qx, qy)]; };
      const std::int32_t o = owner_at(pxl, py);
      if (o >= 0 && (o != owner_at(pxl + 1, py) || o != owner_at(pxl, py + 1))) {
        img.at<cv::Vec3b>(kMargin + py, kMargin + pxl) = colour(static_cast<std::size_t>(o));
      }
    }
  }
}

// Obstacles' fill: darker the taller (in 3-D), so that a pillar stands apart from a low shelf.
cv::Vec3b obstacle_fill(const Site& site, const coverage::Obstacle& box) {
  const auto& g = site.grid();
  double t = 1.0;
  if (g.dim() == 3) t = std::clamp((box.max[2] - g.min()[2]) / (g.max()[2] - g.min()[2]), 0.0, 1.0);
  const auto grey = static_cast<unsigned char>(150.0 - 80.0 * t);
  return {grey, grey, grey};
}

// The shadows the boxes cast on each camera's cell: per (x, y) column, bit i when camera i would
// own the column on the same site without obstacles while boxes hide most of what its field of
// view reaches in the column (weighted by the density; in 2-D the column is one cell).
std::vector<std::uint32_t> shadows(coverage::Engine& engine, const Site& site,
                                   const coverage::Model& model, std::span<const Camera> cameras) {
  const auto& g = site.grid();
  const auto& res = g.resolution();
  const auto n = static_cast<std::size_t>(std::int64_t{res[0]} * res[1]);
  std::vector<std::uint32_t> mask(n, 0);
  if (site.obstacles().empty()) return mask;
  const Site open(g, site.density());
  const coverage::Diagram free = engine.diagram(open, model, cameras, {.raster = true});
  const Columns open_cols = columns(open, *free.raster, cameras.size());
  std::vector<Eigen::VectorXd> positions;
  for (const Camera& c : cameras) positions.push_back(c.position);
  const std::vector<coverage::SightSet> sight = engine.sight_sets(site, positions);
  const std::int64_t nz = g.dim() == 3 ? res[2] : 1;
  for (std::size_t col = 0; col < n; ++col) {
    const std::int32_t owner = open_cols.owner[col];
    if (owner < 0 || owner >= 32) continue;
    const Camera& cam = cameras[static_cast<std::size_t>(owner)];
    double hidden = 0.0, seen = 0.0;
    for (std::int64_t k = 0; k < nz; ++k) {
      const std::int64_t flat = k * static_cast<std::int64_t>(n) + static_cast<std::int64_t>(col);
      const double w = open.weights()[static_cast<std::size_t>(flat)] + 1e-300;
      if (site.weights()[static_cast<std::size_t>(flat)] == 0.0 &&
          open.weights()[static_cast<std::size_t>(flat)] > 0.0) {
        continue;  // inside a box: drawn as the box
      }
      if (!coverage::sees(cam, model.sensing, g.centre(flat))) continue;
      (sight[static_cast<std::size_t>(owner)].sees(flat) ? seen : hidden) += w;
    }
    if (hidden > seen) mask[col] |= 1u << owner;
  }
  return mask;
}

// Hatching in each occluded camera's colour over the columns it would see but for a box, then
// the boxes themselves, outlined.
void draw_obstacles(cv::Mat& img, const View& view, const Site& site, const Columns& cols,
                    const std::vector<std::uint32_t>& shadow) {
  const double dx = site.grid().spacing(0), dy = site.grid().spacing(1);
  for (int py = 0; py < view.height; ++py) {
    for (int pxl = 0; pxl < view.width; ++pxl) {
      const double x = (pxl + 0.5) / view.scale;
      const double y = (view.height - py - 0.5) / view.scale;
      const auto ix = std::clamp<std::int64_t>(static_cast<std::int64_t>(x / dx), 0, cols.nx - 1);
      const auto iy = std::clamp<std::int64_t>(static_cast<std::int64_t>(y / dy), 0, cols.ny - 1);
      const std::uint32_t m = shadow[static_cast<std::size_t>(iy * cols.nx + ix)];
      if (m == 0) continue;
      // One hatch direction phase per camera, so overlapping shadows stay apart.
      for (std::size_t i = 0; i < 32; ++i) {
        if ((m >> i & 1u) && (pxl + py + 3 * static_cast<int>(i)) % 9 < 2) {
          img.at<cv::Vec3b>(kMargin + py, kMargin + pxl) = colour(i);
        }
      }
    }
  }
  for (const coverage::Obstacle& box : site.obstacles()) {
    const cv::Point a = view.ipx(box.min[0], box.max[1]);
    const cv::Point b = view.ipx(box.max[0], box.min[1]);
    cv::rectangle(img, a, b, scalar(obstacle_fill(site, box)), cv::FILLED);
    cv::rectangle(img, a, b, cv::Scalar(25, 25, 25), a.x == b.x || a.y == b.y ? 2 : 1);
  }
}

// The field of view's outline: a circular sector in 2-D; in 3-D the projection, seen from above,
// of the cone cut by the floor (z = min) or by the effective range.
std::vector<cv::Point> field_of_view(const View& view, const Site& site, const Camera& cam,
                                     coverage::Sensing sensing) {
  const auto& g = site.grid();
  const double diag = (g.max() - g.min()).norm();
  const double rmax = coverage::range_limit(cam, sensing);
  std::vector<cv::Point> pts;
  if (g.dim() == 2) {
    const double reach = std::isfinite(rmax) ? rmax : 2.0 * diag;
    const double theta = std::atan2(cam.direction[1], cam.direction[0]);
    pts.push_back(view.ipx(cam.position[0], cam.position[1]));
    constexpr int kArc = 64;
    for (int i = 0; i <= kArc; ++i) {
      const double a = theta - cam.half_angle + 2.0 * cam.half_angle * i / kArc;
      pts.push_back(
          view.ipx(cam.position[0] + reach * std::cos(a), cam.position[1] + reach * std::sin(a)));
    }
    return pts;
  }
  const Eigen::Vector3d v = cam.direction;
  Eigen::Vector3d e1 = v.unitOrthogonal();
  const Eigen::Vector3d e2 = v.cross(e1);
  std::vector<cv::Point> cloud{view.ipx(cam.position[0], cam.position[1])};
  constexpr int kRays = 96;
  for (int i = 0; i < kRays; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / kRays;
    const Eigen::Vector3d d = std::cos(cam.half_angle) * v +
                              std::sin(cam.half_angle) * (std::cos(phi) * e1 + std::sin(phi) * e2);
    double t = std::isfinite(rmax) ? rmax : 2.0 * diag;
    if (d[2] < 0.0) t = std::min(t, (g.min()[2] - cam.position[2]) / d[2]);
    const Eigen::Vector3d end = Eigen::Vector3d(cam.position) + t * d;
    cloud.push_back(view.ipx(end[0], end[1]));
  }
  cv::convexHull(cloud, pts);
  return pts;
}

cv::Mat draw(coverage::Engine& engine, const Site& site, const coverage::Model& model,
             std::span<const Camera> cameras, const RenderOptions& options) {
  const auto& g = site.grid();
  if (options.width_px < 64 || options.width_px > 8192) {
    throw RenderError("width_px: must be in [64, 8192]");
  }
  const double extent_x = g.max()[0] - g.min()[0];
  const double extent_y = g.max()[1] - g.min()[1];
  const double scale = options.width_px / extent_x;
  const int height = static_cast<int>(std::lround(extent_y * scale));
  if (height < 16 || height > 8192)
    throw RenderError("environment: aspect ratio too extreme to draw");
  const View view{g.min()[0], g.min()[1], scale, options.width_px, height};
  cv::Mat img(height + 2 * kMargin + 40, options.width_px + 2 * kMargin, CV_8UC3,
              cv::Scalar(255, 255, 255));

  const coverage::Diagram diagram = engine.diagram(site, model, cameras, {.raster = true});
  const Columns cols = columns(site, *diagram.raster, cameras.size());
  shade(img, view, site, cols);
  draw_obstacles(img, view, site, cols, shadows(engine, site, model, cameras));
  // Draw everything else clipped to the environment.
  cv::Mat inner = img(cv::Rect(kMargin, kMargin, view.width, view.height));
  const View local{view.x0, view.y0, view.scale, view.width, view.height};
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    auto pts = field_of_view(local, site, cameras[i], model.sensing);
    for (auto& p : pts) p -= cv::Point(kMargin, kMargin);
    cv::polylines(inner, pts, true, scalar(colour(i)), 2, cv::LINE_AA);
  }
  cv::rectangle(img, cv::Point(kMargin, kMargin),
                cv::Point(kMargin + view.width, kMargin + view.height), cv::Scalar(60, 60, 60), 1);
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const cv::Point p = view.ipx(cameras[i].position[0], cameras[i].position[1]);
    cv::circle(img, p, 7, scalar(colour(i)), cv::FILLED, cv::LINE_AA);
    cv::circle(img, p, 7, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  }
  char text[64];
  std::snprintf(text, sizeof text, "H = %.4f", diagram.H);
  const int base_y = kMargin + height + 28;
  int baseline = 0;
  const cv::Size h_size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.7, 2, &baseline);
  cv::putText(img, text, cv::Point(kMargin, base_y), cv::FONT_HERSHEY_SIMPLEX, 0.7,
              cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  if (!options.title.empty()) {
    // The title takes what room is left beside H, shrunk to fit.
    const int room = view.width - h_size.width - 16;
    double font = 0.5;
    const cv::Size t_size =
        cv::getTextSize(options.title, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
    if (t_size.width > room && room > 0) font *= static_cast<double>(room) / t_size.width;
    if (room > 0) {
      cv::putText(img, options.title, cv::Point(kMargin + h_size.width + 16, base_y),
                  cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(70, 70, 70), 1, cv::LINE_AA);
    }
  }
  return img;
}

}  // namespace

std::array<std::uint8_t, 3> camera_colour(std::size_t camera) noexcept {
  const cv::Vec3b c = colour(camera);
  return {c[0], c[1], c[2]};
}

std::vector<std::uint8_t> render_png_bytes(coverage::Engine& engine, const coverage::Site& site,
                                           const coverage::Model& model,
                                           std::span<const coverage::Camera> cameras,
                                           const RenderOptions& options) {
  const cv::Mat img = draw(engine, site, model, cameras, options);
  std::vector<std::uint8_t> png;
  if (!codecs::imencode(".png", img, png)) throw RenderError("PNG encoding failed");
  return png;
}

void render_png(const std::string& path, coverage::Engine& engine, const coverage::Site& site,
                const coverage::Model& model, std::span<const coverage::Camera> cameras,
                const RenderOptions& options) {
  const std::vector<std::uint8_t> png = render_png_bytes(engine, site, model, cameras, options);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw RenderError(path + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw RenderError(path + ": cannot write: " + ec.message());
  }
}

}  // namespace ptzcov::render
