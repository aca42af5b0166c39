// Annotated snapshots: a camera's picture with the tags it saw outlined in the camera's colour
// (the paper's Fig. 5, right), and the camera palette the dashboard and the coverage picture share.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ptzcov/vision/detector.hpp"
#include "ptzcov/vision/image.hpp"

namespace ptzcov::vision {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

inline constexpr std::size_t kCameraColours = 8;

// Camera `index`'s colour (index modulo kCameraColours): web/view.js's PALETTE, in its order, and
// render's palette, so that a camera is one colour on the map, the picture and its snapshot.
Rgb camera_colour(std::size_t index) noexcept;

struct AnnotateOptions {
  Rgb colour;
  int jpeg_quality = 85;  // 1..100
  DecodeLimits limits;
};

// "field: reason" for the first bad option, empty when valid.
std::string validate(const AnnotateOptions& options);

struct AnnotatedImage {
  std::vector<std::uint8_t> jpeg;  // empty on error
  ImageInfo info;                  // the input's header
  std::string error;               // one line naming the problem, empty on success
  bool ok() const noexcept { return error.empty(); }
};

// Decodes the snapshot (JPEG or PNG, checked against options.limits before decoding, as
// decode_gray), draws each detection's outline through its corners, a dot at its centre and the
// label "<family>:<id>" above it (below when the picture has no room above), and encodes the
// result as JPEG at the input's size. Line width follows the image's width (max(2, width / 320)
// px) so the outline reads the same at any resolution. Detections are in the detector's pixel
// convention (detector.hpp).
// Throws std::invalid_argument naming the field for bad options or a non-finite detection
// coordinate; an image that cannot be decoded or encoded is an error in the result.
AnnotatedImage annotate(std::span<const std::uint8_t> bytes, std::span<const Detection> detections,
                        const AnnotateOptions& options);

}  // namespace ptzcov::vision
