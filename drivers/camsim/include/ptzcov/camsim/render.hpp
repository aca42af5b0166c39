// Renders what a simulated camera sees: the room's floor grid and walls, the scene's obstacles
// and its AprilTags, through the calibration's pinhole model at the current native pose.
//
// Pixel coordinates are continuous with pixel (i, j) covering [i, i+1) x [j, j+1), as the
// apriltag detector reports them: the principal point is (width/2, height/2), square pixels,
// fy = (height/2) / tan(alpha).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "ptzcov/camsim/scene.hpp"

namespace ptzcov::camsim {

// Image coordinates of a site point; nullopt when it is behind the camera.
std::optional<Eigen::Vector2d> project(const SimCamera& cam, const drivers::NativePose& pose,
                                       const Eigen::Vector3d& point);

// 8-bit BGR image of cam.width x cam.height. Each pixel shows the nearest surface along its ray:
// the room, an obstacle (flat grey, one shade per face orientation: obstacle_grey) or a tag, so a
// tag behind an obstacle is hidden, wholly or in part. Tags seen edge-on or from behind, or
// crossing the camera's plane, are not drawn.
cv::Mat render(const Scene& scene, const SimCamera& cam, const drivers::NativePose& pose);
// The same with `tags` in place of scene.tags (camsim's run-time set, tag_set.hpp).
cv::Mat render(const Scene& scene, const std::vector<Tag>& tags, const SimCamera& cam,
               const drivers::NativePose& pose);

// The shade of an obstacle's face: face = axis * 2 + (1 on the max side), e.g. 5 is the top
// (+z). Every channel of the pixel is this value.
std::uint8_t obstacle_grey(int face);

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& image, int quality = 90);

}  // namespace ptzcov::camsim
