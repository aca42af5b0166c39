// CalibrationSpec: a configured calibration that may leave axes to the camera, completed at
// connect from what the camera reports (DeviceAxes, its advertised ranges).
//
// - pan, tilt: the configured map, else the device's (a vendor driver reporting degrees), else,
//   for an axis the camera cannot move (it advertises none: a zoom-only unit), kFixedAxis: the
//   drivers read such an axis as 0, so the camera looks where its mount's pan 0 / tilt 0 does.
// - zoom: a configured table as it is; a configured lens by the lens law over the zoom range
//   the camera advertises; else the horizontal field angles the camera reports at its zoom ends
//   (VAPIX), turned vertical with the image's aspect, the lens law between them (the pinhole
//   law, its zoom ratio the ratio of the ends' tangents).
#pragma once

#include <optional>
#include <string>

#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

struct CalibrationSpec {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d mount = Eigen::Matrix3d::Identity();
  std::optional<AxisMap> pan;
  std::optional<AxisMap> tilt;
  std::optional<ZoomTable> zoom;  // a table, native -> alpha
  std::optional<Lens> lens;       // or a lens over the camera's advertised zoom range

  bool complete() const noexcept { return pan && tilt && zoom; }
};

// Assumed when the camera reports field angles but not its image size: the 16:9 of every
// current PTZ stream.
inline constexpr double kDefaultImageAspect = 16.0 / 9.0;

// The spec made whole from the camera's report; nullopt with "field: reason" naming the
// calibration member that is missing (or what the camera reported wrong). The result passes
// validate().
std::optional<Calibration> resolve_calibration(const CalibrationSpec& spec,
                                               const DeviceAxes& device,
                                               const PtzRanges& advertised, std::string& error);

// A complete calibration as a spec (ONVIF and fake cameras, whose config gives everything).
CalibrationSpec spec_of(const Calibration& calibration);

}  // namespace ptzcov::drivers
