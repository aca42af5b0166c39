// ptzcov calibrate's measurements and fits: angle of view from a tag of known size (or from two
// marks of known separation), the lens law through the zoom samples, the pan/tilt maps fitted to
// where tags of known position appear, and the splice of one camera's "calibration" block into a
// configuration file that keeps every other byte (comments too).
//
// Conventions (calibration.hpp's): alpha is HALF the vertical angle of view; pan and tilt are
// linear maps native -> angle in the mount frame (pan right-handed about the mount's z, tilt the
// elevation); pixels: top-left corner (0, 0), principal point at the image's centre, square
// pixels, f = (height / 2) / tan(alpha). The pan offset is written into the pan map (its angle at
// native 0), so the mount stays as configured.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/vision/detector.hpp"

namespace ptzcov::calibrate {

// A tag of known size at a known place (site frame, its centre).
struct TagMark {
  int id = 0;
  double size_m = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// The focal length (pixels) at which the tag's pose, estimated from its corners, lies
// `distance_m` from the camera. Principal point at the image's centre, square pixels.
double focal_from_tag(const vision::Detection& d, int width, int height, double size_m,
                      double distance_m);

// The focal length (pixels) at which the rays to two pixels make the angle a pair of marks
// `separation_m` apart subtends at `distance_m` (measured to their midpoint, the pair square to
// the line of sight); nullopt when no focal length does (the pixels too close for that angle).
std::optional<double> focal_from_marks(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                       int width, int height, double distance_m,
                                       double separation_m);

inline double alpha_of_focal(double f_px, int height) {
  return std::atan(0.5 * height / f_px);
}

// One image: the pose the camera reported, its focal length from the tag, and where the tag's
// centre (site `target`) appeared.
struct Observation {
  drivers::NativePose pose;
  double f_px = 0.0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  int tag_id = 0;
};

// angle = scale * native + offset (radians).
struct LinearAxis {
  double scale = 0.0;
  double offset = 0.0;
  double at(double native) const { return scale * native + offset; }
};

struct PanTiltFit {
  LinearAxis pan, tilt;
  std::vector<double> residual_px;  // per observation, the reprojection error's norm
  double rms_px = 0.0;
};

// Where a site point appears for a pose, with the pan/tilt maps `pan`, `tilt` on `mount`; nullopt
// behind the camera.
std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& position,
                                       const Eigen::Matrix3d& mount, const LinearAxis& pan,
                                       const LinearAxis& tilt, const drivers::NativePose& pose,
                                       double f_px, int width, int height,
                                       const Eigen::Vector3d& point);

// Levenberg-Marquardt over (pan scale, pan offset, tilt scale, tilt offset) from `start`.
PanTiltFit fit_pan_tilt(const std::vector<Observation>& obs, const Eigen::Vector3d& position,
                        const Eigen::Matrix3d& mount, int width, int height,
                        const PanTiltFit& start);

// The first guesses fit_pan_tilt starts from (each sign of both axes), from the base image and
// the pixel rates per native unit measured by stepping each axis: the best fit among them wins.
std::vector<PanTiltFit> initial_guesses(const Observation& base, double du_dpan, double dv_dtilt,
                                        const Eigen::Vector3d& position,
                                        const Eigen::Matrix3d& mount, int width, int height);

// A span within this of a full turn is one: a pan that turns all the way round wraps.
inline constexpr double kFullTurnSlackDeg = 2.0;

// The axis over the native range [lo, hi] as the config's {"native", "angle_deg"}: a pan span
// near a full turn made exactly one (its angle at native `pivot`, where it was measured, kept),
// a tilt range whose map reaches just beyond +-90 degrees cut where it reaches 90; `notes` tells
// what was adjusted.
nlohmann::json axis_block(const LinearAxis& a, double lo, double hi, bool pan, double pivot,
                          std::vector<std::string>& notes);

struct ZoomSample {
  double zoom = 0.0;
  double alpha = 0.0;  // radians
};

// 1 / tan(alpha) = c0 + c1 * zoom: focal length linear in native zoom (default_zoom_table's
// lens law), least squares in 1/tan(alpha).
struct LensLaw {
  double c0 = 0.0, c1 = 0.0;
  double alpha(double zoom) const { return std::atan(1.0 / (c0 + c1 * zoom)); }
};
std::optional<LensLaw> fit_lens(const std::vector<ZoomSample>& samples);

// The zoom table: the samples (averaged per zoom) where they fall strictly monotone, else the
// lens law at those zooms; the ends of [native_min, native_max] that were not measured from the
// lens law when it gives an angle in (0, 90) degrees that keeps the table monotone. `notes` tells
// what was extrapolated or replaced.
drivers::ZoomTable zoom_table(std::vector<ZoomSample> samples, const std::optional<LensLaw>& law,
                              double native_min, double native_max,
                              std::vector<std::string>& notes);

// The manual method's measurements file (docs/calibration.md): zoom samples from the pixel
// positions of two marks at each zoom, and optionally the pan map from centring each mark in
// turn. Throws fields::FieldError naming the field.
struct MarksResult {
  std::vector<ZoomSample> zoom;
  std::optional<LinearAxis> pan;
  double pan_native_min = 0.0, pan_native_max = 0.0;
  std::vector<std::string> notes;
};
MarksResult read_marks(const nlohmann::json& doc, const std::string& name);

// `text` (a ptzcovd configuration, comments allowed) with the camera `camera_id`'s
// "calibration" value replaced by `block` (or added as its last member), every other byte as it
// was. Throws fields::FieldError (under `name`) when the text is not a configuration with that
// camera; the result is checked to parse to the same document but for that block.
std::string splice_calibration(const std::string& text, const std::string& camera_id,
                               const nlohmann::json& block, const std::string& name);

// A calibration block as the splice writes it: one line per member ("mount", "pan", "tilt",
// "zoom"), the closing brace at `indent` columns.
std::string block_text(const nlohmann::json& block, std::size_t indent);

// Writes `text` to `path` through a temporary file in the same directory, fsync and rename,
// keeping the file's mode (and owner, where allowed). std::runtime_error naming the path.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace ptzcov::calibrate
