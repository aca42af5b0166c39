// Scene: the simulated room (a 3-D scenario of the spec) plus what each simulated camera is.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/fields/field_error.hpp"

namespace ptzcov::camsim {

// "<field path>: <reason>", e.g. "cameras[1].zoom.speed_native_s: must be > 0".
using SceneError = fields::FieldError;

inline constexpr const char* kGenericPanTiltSpace =
    "http://www.onvif.org/ver10/tptz/PanTiltSpaces/PositionGenericSpace";
inline constexpr const char* kDegreesPanTiltSpace =
    "http://www.onvif.org/ver10/tptz/PanTiltSpaces/SphericalPositionSpaceDegrees";
inline constexpr const char* kGenericZoomSpace =
    "http://www.onvif.org/ver10/tptz/ZoomSpaces/PositionGenericSpace";

// Which HTTP interface a simulated camera serves (the scene's "protocol"); the motion model and
// the renderer are the same for all three.
enum class Protocol { kOnvif, kVapix, kIsapi };
const char* to_string(Protocol protocol) noexcept;

struct SimCamera {
  std::string id;
  Protocol protocol = Protocol::kOnvif;
  // The scene's "protocol_options": the personality's own knobs (its check function validates
  // them; device_vapix.cpp and device_isapi.cpp say which).
  nlohmann::json protocol_options = nlohmann::json::object();
  // Axes the camera moves absolutely (the scene's "absolute", vapix and isapi only): a zoom-only
  // unit has pan and tilt false.
  bool absolute_pan = true;
  bool absolute_tilt = true;
  bool absolute_zoom = true;
  drivers::Calibration cal;     // position, mount, native maps, zoom table
  Eigen::Vector3d direction;    // initial view (scenario fields), unit
  double half_angle = 0.0;      // initial alpha, radians
  drivers::NativePose initial;  // the nearest reachable native pose to the above
  std::string pan_tilt_space;   // URI advertised for AbsolutePanTiltPositionSpace
  std::string zoom_space;       // URI advertised for AbsoluteZoomPositionSpace
  double pan_speed = 0.0;       // native units per second (from degrees per second)
  double tilt_speed = 0.0;
  double zoom_speed = 0.0;
  int width = 640;
  int height = 360;
  std::string user;
  std::string password;
  double clock_offset_s = 0.0;  // camera clock minus true UTC
  drivers::DeviceInfo device;
};

struct Tag {
  std::string family = "tag36h11";  // the only family camsim renders
  int id = 0;
  double size = 0.0;         // edge of the black square, metres (apriltag's tagsize)
  Eigen::Vector3d position;  // centre
  Eigen::Matrix3d rotation;  // tag frame -> site: x right, y up on the face, z out of it
};

struct Scene {
  nlohmann::json environment, model, density;  // passed through to ptzcovd as given
  Eigen::Vector3d room_min, room_max;
  // environment.obstacles (closed boxes, the scenario's format): drawn by the renderer, and they
  // hide what is behind them. No camera stands in one.
  std::vector<coverage::Obstacle> obstacles;
  std::vector<SimCamera> cameras;
  std::vector<Tag> tags;
};

Scene parse_scene(const nlohmann::json& j);
// One entry of the scene's `tags`, errors under `where` (also PUT /camsim/tags/{id}'s body).
Tag parse_tag(const nlohmann::json& j, const std::string& where);
Scene load_scene(const std::string& path);  // file errors and JSON syntax errors too

}  // namespace ptzcov::camsim
