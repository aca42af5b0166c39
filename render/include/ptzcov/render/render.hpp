// Render: a picture of a camera configuration as the paper's Fig. 4 draws it: density level sets,
// conic Voronoi cells, fields of view, camera positions and H (3-D: seen from above).
#pragma once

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
