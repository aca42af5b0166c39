// JSON form of a Calibration (the `calibration` object of ptzcovd and camsim configs).
//
//   {"mount": {"yaw_deg": 90, "pitch_deg": 0, "roll_deg": 0}      (or {"matrix": [[3x3]]}),
//    "pan":   {"native": [-1, 1], "angle_deg": [-180, 180]},
//    "tilt":  {"native": [-1, 1], "angle_deg": [-90, 0]},
//    "zoom":  {"table": [[native_zoom, alpha_deg], ...]}}
//
// Angles are degrees in JSON, radians in memory. Errors throw fields::FieldError naming the
// field, its path prefixed by the caller's `where`; unknown members are refused.
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/drivers/calibration_spec.hpp"
#include "ptzcov/fields/reader.hpp"

namespace ptzcov::drivers {

using CalibrationJsonError = fields::FieldError;

// Building blocks, shared with the scene parser. axis_from_json reads "native" and "angle_deg"
// and leaves the object open for the caller's own members (a scene's speed).
Eigen::Matrix3d rotation_from_json(const nlohmann::json& value, const std::string& where);
AxisMap axis_from_json(fields::Object& axis);
ZoomTable zoom_table_from_json(const nlohmann::json& value, const std::string& where);

// Parses and validates (validate() errors come back under `where`).
Calibration calibration_from_json(const nlohmann::json& value, const Eigen::Vector3d& position,
                                  const std::string& where);
// A calibration that may leave parts to the camera (the vendor drivers): "mount" defaults to
// level (identity), "pan", "tilt" and "zoom" may be missing, and "zoom" may be a lens instead of
// a table: {"lens": {"wide_vfov_deg": 28, "tele_vfov_deg": 2.5, "zoom_ratio": 12}}. What is
// given is validated as calibration_from_json does.
CalibrationSpec calibration_spec_from_json(const nlohmann::json& value,
                                           const Eigen::Vector3d& position,
                                           const std::string& where);
// Mount as a matrix, so a round trip is exact.
nlohmann::json calibration_to_json(const Calibration& cal);

}  // namespace ptzcov::drivers
