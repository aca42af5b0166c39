// Render: a picture of a camera configuration as the paper's Fig. 4 draws it: density level sets,
// conic Voronoi cells, fields of view, camera positions and H (3-D: seen from above).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ptzcov/coverage/engine.hpp"

namespace ptzcov::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Camera `camera`'s colour in the picture, as OpenCV's blue, green, red (the index wraps around
// the palette); the dashboard (web/view.js) and annotated snapshots (vision::camera_colour) use
// the same colours.
std::array<std::uint8_t, 3> camera_colour(std::size_t camera) noexcept;

struct RenderOptions {
  int width_px = 800;  // of the environment's x extent; height follows the aspect ratio
  std::string title;   // drawn under H, e.g. the scenario's name
};

// PNG bytes. Throws RenderError when the picture cannot be made.
std::vector<std::uint8_t> render_png_bytes(coverage::Engine& engine, const coverage::Site& site,
                                           const coverage::Model& model,
                                           std::span<const coverage::Camera> cameras,
                                           const RenderOptions& options = {});

// Writes the PNG atomically (temporary file, then rename). Throws RenderError naming the path.
void render_png(const std::string& path, coverage::Engine& engine, const coverage::Site& site,
                const coverage::Model& model, std::span<const coverage::Camera> cameras,
                const RenderOptions& options = {});

}  // namespace ptzcov::render
