// Drawing with OpenCV on the decoded colour image; coordinates go to fixed point (4 fractional
// bits) so that the outline lands on the detector's sub-pixel corners.
#include "ptzcov/vision/annotate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "ptzcov/codecs/imencode.hpp"

namespace ptzcov::vision {

namespace {

// web/view.js PALETTE, in order (#dc2828, #1e64c8, ...).
constexpr Rgb kPalette[kCameraColours] = {{220, 40, 40}, {30, 100, 200}, {40, 160, 40},
                                          {255, 140, 0}, {160, 60, 170}, {0, 160, 160},
                                          {140, 80, 40}, {230, 40, 200}};

constexpr int kShift = 4;  // fractional bits of the drawing coordinates
constexpr double kScale = 1 << kShift;
// A tag's corner can lie outside the picture; beyond this it is clamped so that the fixed-point
// coordinate fits an int (OpenCV clips the line to the image anyway).
constexpr double kMaxCoordinate = 1e6;

const cv::Scalar kDark(20, 20, 20);

cv::Scalar bgr(Rgb c) {
  return {double(c.b), double(c.g), double(c.r)};
}

// The detector's pixel (i, j) covers [i, i+1) x [j, j+1); OpenCV's point (i, j) is that pixel's
// centre.
cv::Point fixed_point(const Eigen::Vector2d& p, const std::string& field) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
    throw std::invalid_argument(field + ": not finite");
  const auto to_fixed = [](double v) {
    return static_cast<int>(
        std::lround(std::clamp(v - 0.5, -kMaxCoordinate, kMaxCoordinate) * kScale));
  };
  return {to_fixed(p.x()), to_fixed(p.y())};
}

// Where the label goes: centred above the tag's outline so that the tag stays visible, or below
// it when the picture has no room above; kept inside the picture.
cv::Point label_origin(const cv::Mat& image, const std::vector<cv::Point>& outline, int gap,
                       cv::Size text, int baseline) {
  int left = outline[0].x, right = left, top = outline[0].y, bottom = top;
  for (const cv::Point& p : outline) {
    left = std::min(left, p.x), right = std::max(right, p.x);
    top = std::min(top, p.y), bottom = std::max(bottom, p.y);
  }
  left >>= kShift, right >>= kShift, top >>= kShift, bottom >>= kShift;
  const int x =
      std::clamp((left + right - text.width) / 2, 0, std::max(0, image.cols - text.width));
  int y = top - gap - baseline;  // the text's baseline; it spans [y - height, y + baseline]
  if (y - text.height < 0) y = bottom + gap + text.height;
  return {x, std::clamp(y, text.height, std::max(text.height, image.rows - 1 - baseline))};
}

}  // namespace

Rgb camera_colour(std::size_t index) noexcept {
  return kPalette[index % kCameraColours];
}

std::string validate(const AnnotateOptions& o) {
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100) return "jpeg_quality: must be in 1..100";
  if (o.limits.max_bytes == 0) return "limits.max_bytes: must be > 0";
  if (o.limits.max_width <= 0) return "limits.max_width: must be > 0";
  if (o.limits.max_height <= 0) return "limits.max_height: must be > 0";
  if (o.limits.max_pixels <= 0) return "limits.max_pixels: must be > 0";
  return {};
}

AnnotatedImage annotate(std::span<const std::uint8_t> bytes, std::span<const Detection> detections,
                        const AnnotateOptions& options) {
  if (const std::string e = validate(options); !e.empty()) throw std::invalid_argument(e);
  // Every coordinate is checked before any decoding: bad arguments throw whatever the image.
  std::vector<std::vector<cv::Point>> outlines;
  std::vector<cv::Point> centres;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const std::string at = "detections[" + std::to_string(i) + "]";
    auto& outline = outlines.emplace_back();
    for (std::size_t k = 0; k < 4; ++k) {
      outline.push_back(
          fixed_point(detections[i].corners[k], at + ".corners[" + std::to_string(k) + "]"));
    }
    centres.push_back(fixed_point(detections[i].center, at + ".center"));
  }

  AnnotatedImage out;
  cv::Mat image = decode_checked(bytes, options.limits, cv::IMREAD_COLOR, out.info, out.error);
  if (image.empty()) return out;

  const int line = std::max(2, image.cols / 320);
  const int radius = line + line / 2 + 1;
  const double font_scale = 0.25 * line;
  const int text_thickness = std::max(1, line / 2);
  const int outline_thickness = text_thickness + 2 * std::max(1, line / 2);
  const cv::Scalar colour = bgr(options.colour);
  constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

  cv::polylines(image, outlines, /*isClosed=*/true, colour, line, cv::LINE_AA, kShift);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    cv::circle(image, centres[i], radius << kShift, colour, cv::FILLED, cv::LINE_AA, kShift);
    const std::string label = detections[i].family + ":" + std::to_string(detections[i].id);
    int baseline = 0;
    const cv::Size text = cv::getTextSize(label, kFont, font_scale, outline_thickness, &baseline);
    const cv::Point at =
        label_origin(image, outlines[i], 2 * line + outline_thickness, text, baseline);
    // A dark rim under the coloured text keeps it legible on bright and dark backgrounds.
    cv::putText(image, label, at, kFont, font_scale, kDark, outline_thickness, cv::LINE_AA);
    cv::putText(image, label, at, kFont, font_scale, colour, text_thickness, cv::LINE_AA);
  }

  try {
    if (!codecs::imencode(".jpg", image, out.jpeg,
                          {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality}))
      out.error = "the annotated image could not be encoded as JPEG";
  } catch (const cv::Exception& e) {
    out.error = "the annotated image could not be encoded as JPEG: " + e.err;
  }
  if (!out.ok()) out.jpeg.clear();
  return out;
}

}  // namespace ptzcov::vision
