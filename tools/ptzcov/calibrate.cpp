// ptzcov calibrate: measures a real camera's angle of view at several zooms and its pan/tilt
// maps from AprilTags of known size and place (or reads two-mark measurements), and writes the
// configuration's "calibration" block for that camera.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "calibrate.hpp"
#include "commands.hpp"
#include "guarded.hpp"
#include "ptzcov/cli/args.hpp"
#include "ptzcov/daemon/camera_factory.hpp"
#include "ptzcov/daemon/log.hpp"
#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/vision/families.hpp"
#include "ptzcov/vision/image.hpp"

namespace ptzcov::cli {
namespace {

using nlohmann::json;
using namespace ptzcov::calibrate;
constexpr double kDeg = std::numbers::pi / 180.0;

constexpr const char* kUsage =
    "usage: ptzcov calibrate --config FILE --camera ID [--write] (--tag ID:SIZE_M:X,Y,Z ... |\n"
    "                        --marks FILE)\n"
    "       ptzcov calibrate URL --driver onvif|vapix|isapi [--user U --password P]\n"
    "                        --position X,Y,Z [--mount-deg YAW,PITCH,ROLL] --tag ...\n"
    "       ptzcov calibrate --marks FILE\n"
    "\n"
    "Writes a camera's \"calibration\" block (docs/calibration.md): the pan and tilt maps and the\n"
    "zoom table of half vertical angles of view, with a summary of the fit on stderr.\n"
    "With tags: start with the camera looking at one of them at its widest zoom. It steps pan\n"
    "and tilt to see which way the tag moves (sign and scale), compares where the tags appear\n"
    "with where they are (the offsets), and measures the angle of view from each tag's size and\n"
    "distance at several zooms; then it moves the camera back.\n"
    "  --config FILE      ptzcovd configuration: the camera's driver, url, credentials, position\n"
    "                     and mount come from it\n"
    "  --camera ID        the camera in --config\n"
    "  --write            replace that camera's block in --config (atomically; nothing else in\n"
    "                     the file changes); otherwise the block goes to stdout\n"
    "  --tag ID:SIZE_M:X,Y,Z  a tag: its id, black square's edge (m), centre (site, m); repeat\n"
    "  --family F         the tags' family (default tag36h11)\n"
    "  --zooms N          zoom positions measured, evenly over the advertised range (default 6)\n"
    "  --min-tag-pixels P a tag is measured when its edge is at least P pixels (default 20)\n"
    "  --timeout S        deadline of each camera call in seconds (default 5)\n"
    "  --settle-timeout S longest wait for the camera to come to rest after a move (default 30)\n"
    "  --marks FILE       two-mark measurements instead of tags (JSON, docs/calibration.md)\n"
    "  URL, --driver, --user, --password, --position, --mount-deg: the camera without --config\n"
    "Exit 0 on success, 1 when the camera cannot be reached or the measurement fails, 2 on bad\n"
    "arguments or input.\n";

// Exit 1: the camera, or what it shows, let the measurement down.
class CameraFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Options {
  daemon::CameraConfig camera;
  Eigen::Matrix3d mount = Eigen::Matrix3d::Identity();
  json mount_json = {{"yaw_deg", 0}, {"pitch_deg", 0}, {"roll_deg", 0}};
  std::optional<json> configured;  // the camera's calibration block in --config, if any
  std::string config_path;
  bool write = false;
  std::vector<TagMark> tags;
  std::string family = "tag36h11";
  int zooms = 6;
  double min_tag_px = 20.0;
  double timeout_s = 5.0;
  double settle_s = 30.0;
  std::string marks_path;
};

std::vector<double> numbers_of(const std::string& s, const std::string& flag, std::size_t n) {
  std::vector<double> out;
  std::stringstream in(s);
  std::string part;
  while (std::getline(in, part, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || part.empty() || !std::isfinite(x))
      throw UsageError(flag + ": '" + part + "' is not a number");
    out.push_back(x);
  }
  if (out.size() != n)
    throw UsageError(flag + ": expected " + std::to_string(n) + " comma-separated numbers");
  return out;
}

TagMark parse_tag(const std::string& v) {
  const std::size_t c1 = v.find(':'), c2 = v.find(':', c1 == std::string::npos ? c1 : c1 + 1);
  if (c1 == std::string::npos || c2 == std::string::npos)
    throw UsageError("--tag: expected ID:SIZE_M:X,Y,Z, got '" + v + "'");
  TagMark t;
  const auto id = numbers_of(v.substr(0, c1), "--tag (id)", 1)[0];
  if (id < 0 || id != std::floor(id) || id > 100000)
    throw UsageError("--tag: the id must be a whole number >= 0, got '" + v.substr(0, c1) + "'");
  t.id = static_cast<int>(id);
  t.size_m = numbers_of(v.substr(c1 + 1, c2 - c1 - 1), "--tag (size)", 1)[0];
  if (!(t.size_m > 0.0 && t.size_m < 10.0))
    throw UsageError("--tag: the size must be in (0, 10) metres");
  const auto p = numbers_of(v.substr(c2 + 1), "--tag (position)", 3);
  t.position = {p[0], p[1], p[2]};
  return t;
}

// The camera's connection and place from a ptzcovd configuration, read leniently: the file may
// not pass --check-config yet (its calibration is what is being measured).
void read_camera(Options& o, const std::string& path, const std::string& id) {
  const json doc = fields::parse(read_input_file(path), path, true);
  if (!doc.is_object() || !doc.contains("cameras") || !doc["cameras"].is_array())
    throw fields::FieldError(path + ": cameras", "missing");
  for (std::size_t i = 0; i < doc["cameras"].size(); ++i) {
    const json& c = doc["cameras"][i];
    if (!c.is_object() || c.value("id", json()) != id) continue;
    const std::string where = path + ": " + fields::index("cameras", i);
    fields::Object cam(c, where);
    cam.allow_unknown();
    auto& cc = o.camera;
    cc.id = id;
    cam.read_string("driver", cc.driver);
    if (cc.driver != "onvif" && cc.driver != "vapix" && cc.driver != "isapi")
      throw fields::FieldError(cam.path_of("driver"),
                               "calibrate needs a camera that moves: onvif, vapix or isapi");
    cc.url = cam.string("url");
    cam.read_string("user", cc.user);
    cam.read_string("password", cc.password);
    cam.read_string("profile", cc.profile);
    cam.read_string("digest", cc.digest);
    cam.read_boolean("basic_auth", cc.basic_auth);
    cam.read_integer("channel", cc.channel, 1, 64);
    cc.calibration.position = cam.vec3("position");
    if (const json* cal = cam.find("calibration")) {
      o.configured = *cal;
      fields::Object cobj(*cal, cam.path_of("calibration"));
      cobj.allow_unknown();
      if (const json* m = cobj.find("mount")) {
        o.mount = drivers::rotation_from_json(*m, cobj.path_of("mount"));
        o.mount_json = *m;
      }
    }
    return;
  }
  throw fields::FieldError(path + ": cameras", "no camera with id \"" + id + "\"");
}

Options parse(Args args, bool& help) {
  Options o;
  // --tag may be repeated: take its values out before the reader (which keeps the last).
  std::vector<std::string_view> rest;
  std::vector<std::string> tag_values;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--tag") {
      if (i + 1 >= args.size()) throw UsageError("--tag: needs a value");
      tag_values.emplace_back(args[++i]);
    } else if (args[i].starts_with("--tag=")) {
      tag_values.emplace_back(args[i].substr(6));
    } else {
      rest.push_back(args[i]);
    }
  }
  ArgReader r(rest,
              {"--config", "--camera", "--family", "--zooms", "--min-tag-pixels", "--timeout",
               "--settle-timeout", "--marks", "--driver", "--user", "--password", "--position",
               "--mount-deg"},
              {"--help", "-h", "--write"});
  help = r.has("--help") || r.has("-h");
  if (help) return o;
  for (const auto& v : tag_values) o.tags.push_back(parse_tag(v));
  o.marks_path = r.value("--marks").value_or("");
  o.write = r.has("--write");
  const auto config = r.value("--config");
  const auto camera = r.value("--camera");
  if (config.has_value() != camera.has_value())
    throw UsageError(config ? "--camera: needed with --config" : "--config: needed with --camera");
  if (o.write && !config) throw UsageError("--write: needs --config and --camera");
  if (o.marks_path.empty() && o.tags.empty())
    throw UsageError("--tag: give at least one tag (or --marks FILE)");
  if (!o.marks_path.empty() && !o.tags.empty())
    throw UsageError("--marks: give tags or marks, not both");
  if (config) {
    if (!r.positional().empty()) throw UsageError("URL: not with --config (it names the camera)");
    for (const char* flag : {"--driver", "--user", "--password", "--position", "--mount-deg"})
      if (r.value(flag)) throw UsageError(std::string(flag) + ": not with --config");
    o.config_path = *config;
    read_camera(o, *config, *camera);
  } else if (o.marks_path.empty() || !r.positional().empty()) {
    if (r.positional().size() != 1) throw UsageError("expected one URL (or --config and --camera)");
    o.camera.id = "camera";
    o.camera.url = r.positional()[0];
    o.camera.driver = r.value("--driver").value_or("onvif");
    if (o.camera.driver != "onvif" && o.camera.driver != "vapix" && o.camera.driver != "isapi")
      throw UsageError("--driver: must be onvif, vapix or isapi, got '" + o.camera.driver + "'");
    o.camera.user = r.value("--user").value_or("");
    o.camera.password = r.value("--password").value_or("");
    const auto pos = r.value("--position");
    if (!pos) throw UsageError("--position: needed without --config (the camera's X,Y,Z in m)");
    const auto p = numbers_of(*pos, "--position", 3);
    o.camera.calibration.position = {p[0], p[1], p[2]};
    if (const auto m = r.value("--mount-deg")) {
      const auto ypr = numbers_of(*m, "--mount-deg", 3);
      o.mount = drivers::rotation_ypr(ypr[0] * kDeg, ypr[1] * kDeg, ypr[2] * kDeg);
      o.mount_json = {{"yaw_deg", ypr[0]}, {"pitch_deg", ypr[1]}, {"roll_deg", ypr[2]}};
    }
  }
  if (const auto fam = r.value("--family")) {
    if (!vision::is_family(*fam))
      throw UsageError("--family: unknown AprilTag family '" + *fam + "'");
    o.family = *fam;
  }
  if (const auto z = r.integer("--zooms", 2, 33)) o.zooms = static_cast<int>(*z);
  if (const auto p = r.number("--min-tag-pixels")) {
    if (!(*p >= 8 && *p <= 1000)) throw UsageError("--min-tag-pixels: must be in [8, 1000]");
    o.min_tag_px = *p;
  }
  if (const auto t = r.number("--timeout")) {
    if (!(*t > 0 && *t <= 600)) throw UsageError("--timeout: must be in (0, 600] seconds");
    o.timeout_s = *t;
  }
  if (const auto t = r.number("--settle-timeout")) {
    if (!(*t > 0 && *t <= 3600)) throw UsageError("--settle-timeout: must be in (0, 3600] seconds");
    o.settle_s = *t;
  }
  for (const auto& t : o.tags) {
    if ((t.position - o.camera.calibration.position).norm() < 0.05)
      throw UsageError("--tag: tag " + std::to_string(t.id) + " is at the camera's position");
  }
  return o;
}

drivers::Deadline after(double s) {
  return drivers::Clock::now() +
         std::chrono::duration_cast<drivers::Clock::duration>(std::chrono::duration<double>(s));
}

std::string fmt(double x, int digits = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << x + 0.0;
  return s.str();
}

// The camera, every call under its deadline, every failure a CameraFailure naming the step.
class Session {
 public:
  explicit Session(const Options& o) : o_(o), cam_(daemon::make_camera(o.camera)) {
    vision::DetectorOptions d;
    d.families = {o.family};
    d.decimate = 1.0;  // the corners' precision is the measurement's
    d.max_hamming = 0;
    detector_ = std::make_unique<vision::Detector>(d);
  }

  void check(const drivers::Status& s, const std::string& step) const {
    if (!s.ok())
      throw CameraFailure(step + " failed (" + drivers::to_string(s.code) + "): " + s.message);
  }
  void connect() {
    check(cam_->connect(after(o_.timeout_s)), "connecting to " + o_.camera.url);
    const auto& r = cam_->ranges();
    for (const auto& [name, range] :
         {std::pair{"pan", r.pan}, std::pair{"tilt", r.tilt}, std::pair{"zoom", r.zoom}}) {
      if (!range.present())
        throw CameraFailure(std::string("the camera advertises no absolute ") + name +
                            " range: calibrate measures cameras that move all three");
    }
  }
  const drivers::PtzRanges& ranges() const { return cam_->ranges(); }
  drivers::NativePose read() {
    drivers::PtzReading r;
    check(cam_->read(r, after(o_.timeout_s)), "reading the position");
    return r.pose;
  }
  // Moves and waits until the camera reports rest; returns the pose it reports.
  drivers::NativePose move(const drivers::NativePose& target) {
    const auto& r = ranges();
    drivers::MoveRequest m{std::clamp(target.pan, r.pan.min, r.pan.max),
                           std::clamp(target.tilt, r.tilt.min, r.tilt.max),
                           std::clamp(target.zoom, r.zoom.min, r.zoom.max)};
    check(cam_->absolute_move(m, after(o_.timeout_s)), "moving");
    const auto settle = after(o_.settle_s);
    std::optional<drivers::NativePose> last;
    while (drivers::Clock::now() < settle) {
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      drivers::PtzReading reading;
      check(cam_->read(reading, after(o_.timeout_s)), "reading the position");
      const auto& p = reading.pose;
      const bool same = last && std::abs(p.pan - last->pan) < 1e-9 &&
                        std::abs(p.tilt - last->tilt) < 1e-9 &&
                        std::abs(p.zoom - last->zoom) < 1e-9;
      if (!reading.moving && same) return p;
      last = p;
    }
    throw CameraFailure("the camera did not come to rest within " + fmt(o_.settle_s, 1) +
                        " s (--settle-timeout)");
  }
  struct Shot {
    int width = 0, height = 0;
    std::map<int, vision::Detection> tags;
  };
  Shot snapshot() {
    std::vector<std::uint8_t> jpeg;
    check(cam_->snapshot(jpeg, after(o_.timeout_s)), "taking a snapshot");
    const vision::DecodedImage image = vision::decode_gray(jpeg);
    if (!image.ok()) throw CameraFailure("the snapshot: " + image.error);
    Shot s;
    s.width = image.gray.cols;
    s.height = image.gray.rows;
    for (auto& d : detector_->detect(image.gray)) s.tags[d.id] = d;
    return s;
  }

 private:
  const Options& o_;
  std::unique_ptr<drivers::PtzCamera> cam_;
  std::unique_ptr<vision::Detector> detector_;
};

const TagMark* tag_of(const Options& o, int id) {
  for (const auto& t : o.tags)
    if (t.id == id) return &t;
  return nullptr;
}

// Whether a detection can be measured: whole, clear of the image's edge, large enough.
bool measurable(const vision::Detection& d, int width, int height, double min_px) {
  for (const auto& c : d.corners) {
    if (c.x() < 3 || c.y() < 3 || c.x() > width - 3 || c.y() > height - 3) return false;
  }
  return d.apparent_size() >= min_px;
}

struct Measurement {
  std::vector<Observation> obs;
  std::vector<ZoomSample> zoom;
  int width = 0, height = 0;
};

// Adds what one image shows of the known tags; returns how many were measured.
int record(const Options& o, const Session::Shot& shot, const drivers::NativePose& pose,
           Measurement& m) {
  m.width = shot.width;
  m.height = shot.height;
  int n = 0;
  for (const auto& [id, d] : shot.tags) {
    const TagMark* t = tag_of(o, id);
    if (!t || !measurable(d, shot.width, shot.height, o.min_tag_px)) continue;
    const double dist = (t->position - o.camera.calibration.position).norm();
    const double f = focal_from_tag(d, shot.width, shot.height, t->size_m, dist);
    if (!(f > 0.0) || !std::isfinite(f)) continue;
    m.obs.push_back({pose, f, d.center, t->position, id});
    m.zoom.push_back({pose.zoom, alpha_of_focal(f, shot.height)});
    ++n;
  }
  return n;
}

PanTiltFit best_fit(const Options& o, const Measurement& m, const std::vector<PanTiltFit>& starts) {
  PanTiltFit best;
  best.rms_px = std::numeric_limits<double>::infinity();
  for (const auto& s : starts) {
    const PanTiltFit fit =
        fit_pan_tilt(m.obs, o.camera.calibration.position, o.mount, m.width, m.height, s);
    if (fit.rms_px < best.rms_px) best = fit;
  }
  return best;
}

// The native pan/tilt that looks at `point` by the current estimate, nearest `hint`.
drivers::NativePose aim(const Options& o, const drivers::PtzRanges& r, const PanTiltFit& fit,
                        const Eigen::Vector3d& point, const drivers::NativePose& hint) {
  drivers::Calibration c;
  c.position = o.camera.calibration.position;
  c.mount = o.mount;
  c.pan = {r.pan.min, r.pan.max, fit.pan.at(r.pan.min), fit.pan.at(r.pan.max)};
  c.tilt = {r.tilt.min, r.tilt.max, fit.tilt.at(r.tilt.min), fit.tilt.at(r.tilt.max)};
  // to_native clamps the tilt into [-90, 90] degrees: keep the ends there for validate's sake.
  c.zoom.points = {{0.0, 0.5}, {1.0, 0.1}};
  return drivers::to_native(c, (point - c.position).normalized(), 0.3, hint);
}

// The step of one axis, shrunk while the tag leaves the image and grown while it hardly moves;
// returns the pixel rate per native unit along that axis' image direction.
double step_axis(const Options& o, Session& cam, Measurement& m, const drivers::NativePose& base,
                 const Eigen::Vector2d& base_px, int tag, bool pan) {
  const auto& r = cam.ranges();
  const drivers::Range& range = pan ? r.pan : r.tilt;
  double delta = 0.02 * (range.max - range.min);
  for (int attempt = 0; attempt < 8; ++attempt) {
    drivers::NativePose target = base;
    double& axis = pan ? target.pan : target.tilt;
    axis = (pan ? base.pan : base.tilt) + delta;
    if (axis > range.max) axis = (pan ? base.pan : base.tilt) - delta;
    const drivers::NativePose got = cam.move(target);
    const auto shot = cam.snapshot();
    record(o, shot, got, m);
    const double moved = pan ? got.pan - base.pan : got.tilt - base.tilt;
    const auto it = shot.tags.find(tag);
    if (it == shot.tags.end() || !measurable(it->second, shot.width, shot.height, o.min_tag_px)) {
      delta *= 0.5;
      continue;
    }
    const Eigen::Vector2d shift = it->second.center - base_px;
    if (shift.norm() < 4.0 && attempt < 7) {
      delta *= 2.0;
      continue;
    }
    if (std::abs(moved) < 1e-12)
      throw CameraFailure(std::string(pan ? "pan" : "tilt") + " did not move");
    return (pan ? shift.x() : shift.y()) / moved;
  }
  throw CameraFailure(std::string("stepping ") + (pan ? "pan" : "tilt") +
                      " lost the tag or never moved it: point the camera at it, at a zoom that "
                      "shows it whole");
}

struct Result {
  json block;
  std::vector<std::string> summary;
};

Result measure_with_tags(const Options& o) {
  Session cam(o);
  cam.connect();
  const auto& r = cam.ranges();
  const drivers::NativePose start = cam.read();
  Measurement m;
  // 1. The widest zoom (native min), as the operator left pan and tilt.
  drivers::NativePose base = cam.move({start.pan, start.tilt, r.zoom.min});
  auto shot = cam.snapshot();
  record(o, shot, base, m);
  if (m.obs.empty()) {
    std::string ids;
    for (const auto& t : o.tags) ids += (ids.empty() ? "" : ", ") + std::to_string(t.id);
    throw CameraFailure("none of the tags (" + o.family + " " + ids +
                        ") is seen whole at the widest zoom: point the camera at one");
  }
  // The tag nearest the image's centre leads the steps.
  const Observation lead = *std::min_element(m.obs.begin(), m.obs.end(), [&](auto& a, auto& b) {
    const Eigen::Vector2d c(0.5 * m.width, 0.5 * m.height);
    return (a.pixel - c).norm() < (b.pixel - c).norm();
  });
  // 2. The signs and scales: step pan, then tilt.
  const double du = step_axis(o, cam, m, base, lead.pixel, lead.tag_id, true);
  base = cam.move(base);
  const double dv = step_axis(o, cam, m, base, lead.pixel, lead.tag_id, false);
  PanTiltFit fit = best_fit(
      o, m,
      initial_guesses(lead, du, dv, o.camera.calibration.position, o.mount, m.width, m.height));
  // 3. Each zoom, looking at each tag in turn (a tag too large or too small for that zoom, by
  // the lens law so far, is skipped).
  drivers::NativePose at = base;
  for (int i = 0; i < o.zooms; ++i) {
    const double z = r.zoom.min + (r.zoom.max - r.zoom.min) * i / (o.zooms - 1);
    const auto law = fit_lens(m.zoom);
    for (const auto& t : o.tags) {
      const double dist = (t.position - o.camera.calibration.position).norm();
      if (law && law->c0 + law->c1 * z > 0.0) {
        const double f = 0.5 * m.height * (law->c0 + law->c1 * z);
        const double px = f * t.size_m / dist;
        if (px < o.min_tag_px * 0.8 || px > 0.9 * std::min(m.width, m.height)) continue;
      }
      drivers::NativePose target = aim(o, r, fit, t.position, at);
      target.zoom = z;
      at = cam.move(target);
      shot = cam.snapshot();
      record(o, shot, at, m);
    }
    fit = best_fit(o, m, {fit});
  }
  // Back where the operator left it.
  cam.move(start);

  Result res;
  std::vector<std::string> notes;
  const auto law = fit_lens(m.zoom);
  const drivers::ZoomTable table = zoom_table(m.zoom, law, r.zoom.min, r.zoom.max, notes);
  if (table.points.size() < 2)
    throw CameraFailure(
        "the tags were measured at fewer than two zooms: use larger or nearer "
        "tags, or a lower --min-tag-pixels");
  json t = json::array();
  for (const auto& [z, a] : table.points) t.push_back({z, std::round(a / kDeg * 1e4) / 1e4});
  res.block = {{"mount", o.mount_json},
               {"pan", axis_block(fit.pan, r.pan.min, r.pan.max, true, base.pan, notes)},
               {"tilt", axis_block(fit.tilt, r.tilt.min, r.tilt.max, false, base.tilt, notes)},
               {"zoom", {{"table", t}}}};
  auto& s = res.summary;
  s.push_back("images: " + std::to_string(m.obs.size()) + " tag sightings, " +
              std::to_string(m.width) + "x" + std::to_string(m.height));
  s.push_back("pan: " + fmt(fit.pan.scale / kDeg, 4) + " deg per native unit (" +
              (fit.pan.scale > 0 ? "rising native pan turns left, counter-clockwise from above"
                                 : "rising native pan turns right, clockwise from above") +
              "), " + fmt(fit.pan.offset / kDeg) + " deg at native 0");
  s.push_back(
      "tilt: " + fmt(fit.tilt.scale / kDeg, 4) + " deg per native unit (" +
      (fit.tilt.scale > 0 ? "rising native tilt looks up" : "rising native tilt looks down") +
      "), " + fmt(fit.tilt.offset / kDeg) + " deg at native 0");
  double worst = 0.0;
  for (double e : fit.residual_px) worst = std::max(worst, e);
  s.push_back("pan/tilt residuals: rms " + fmt(fit.rms_px, 2) + " px, max " + fmt(worst, 2) +
              " px over " + std::to_string(fit.residual_px.size()) + " sightings");
  // Per zoom: the sightings' mean, their spread, and the lens law's value there.
  std::map<double, std::vector<double>> by_zoom;
  for (const auto& zs : m.zoom) by_zoom[zs.zoom].push_back(zs.alpha);
  for (const auto& [z, alphas] : by_zoom) {
    double sum = 0.0, lo = alphas.front(), hi = alphas.front();
    for (double a : alphas) sum += a, lo = std::min(lo, a), hi = std::max(hi, a);
    const double mean = sum / static_cast<double>(alphas.size());
    s.push_back("zoom " + fmt(z, 4) + ": alpha " + fmt(mean / kDeg, 4) + " deg from " +
                std::to_string(alphas.size()) + " sighting(s), spread " + fmt((hi - lo) / kDeg, 4) +
                " deg" +
                (law ? "; lens law " + fmt(law->alpha(z) / kDeg, 4) + " deg (residual " +
                           fmt((mean - law->alpha(z)) / kDeg, 4) + ")"
                     : ""));
  }
  // Against what the configuration says now: where would it have pointed?
  if (o.configured) {
    try {
      // A vendor camera's block may leave pan or tilt to the camera: compare what it gives.
      const drivers::CalibrationSpec now = drivers::calibration_spec_from_json(
          *o.configured, o.camera.calibration.position, "configured");
      const auto compare = [&](const std::optional<drivers::AxisMap>& a, const LinearAxis& fitted,
                               double native, const char* name) {
        if (!a) return;
        LinearAxis c{(a->angle_at_max - a->angle_at_min) / (a->native_max - a->native_min), 0.0};
        c.offset = a->angle_at_min - c.scale * a->native_min;
        if ((c.scale > 0) != (fitted.scale > 0))
          s.push_back(std::string("configured ") + name +
                      ": its sign is WRONG (the camera turns the other way)");
        s.push_back(std::string("configured ") + name + ": off by " +
                    fmt((c.at(native) - fitted.at(native)) / kDeg) + " deg at the start pose");
      };
      compare(now.pan, fit.pan, base.pan, "pan");
      compare(now.tilt, fit.tilt, base.tilt, "tilt");
    } catch (const std::exception& e) {
      s.push_back(std::string("configured calibration not compared: ") + e.what());
    }
  }
  for (auto& n : notes) s.push_back(n);
  return res;
}

Result from_marks(const Options& o) {
  const json doc = fields::parse(read_input_file(o.marks_path), o.marks_path, false);
  MarksResult marks = read_marks(doc, o.marks_path);
  Result res;
  std::vector<std::string> notes = marks.notes;
  const auto law = fit_lens(marks.zoom);
  double zmin = marks.zoom.front().zoom, zmax = zmin;
  for (const auto& z : marks.zoom) zmin = std::min(zmin, z.zoom), zmax = std::max(zmax, z.zoom);
  const drivers::ZoomTable table = zoom_table(marks.zoom, law, zmin, zmax, notes);
  if (table.points.size() < 2)
    throw fields::FieldError(o.marks_path + ": zoom", "needs two different zoom values");
  json t = json::array();
  for (const auto& [z, a] : table.points) t.push_back({z, std::round(a / kDeg * 1e4) / 1e4});
  res.block = {{"zoom", {{"table", t}}}};
  if (marks.pan)
    res.block["pan"] =
        axis_block(*marks.pan, marks.pan_native_min, marks.pan_native_max, true, 0.0, notes);
  for (const auto& z : marks.zoom)
    res.summary.push_back("zoom " + fmt(z.zoom, 4) + ": alpha " + fmt(z.alpha / kDeg, 4) + " deg" +
                          (law ? " (lens law " + fmt(law->alpha(z.zoom) / kDeg, 4) + ")" : ""));
  if (marks.pan)
    res.summary.push_back("pan: " + fmt(marks.pan->scale / kDeg, 4) + " deg per native unit");
  for (auto& n : notes) res.summary.push_back(n);
  return res;
}

}  // namespace

int run_calibrate(Args args) {
  Options o;
  try {
    bool help = false;
    o = parse(args, help);
    if (help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  } catch (const UsageError& e) {
    return command_error("calibrate", std::string(e.what()) + " (see ptzcov calibrate --help)");
  } catch (const fields::FieldError& e) {
    return command_error("calibrate", e.what());
  }
  daemon::set_log_threshold(daemon::LogLevel::kWarning);
  Result res;
  try {
    res = o.marks_path.empty() ? measure_with_tags(o) : from_marks(o);
  } catch (const CameraFailure& e) {
    std::fprintf(stderr, "ptzcov calibrate: %s: %s\n", o.camera.id.c_str(), e.what());
    return 1;
  } catch (const fields::FieldError& e) {
    return command_error("calibrate", e.what());
  } catch (const std::exception& e) {
    return command_error("calibrate", e.what());
  }
  // A merged block (marks give a part: the configured rest stays) must be one the daemon takes.
  json block = res.block;
  if (o.configured && o.configured->is_object()) {
    json merged = *o.configured;
    for (const auto& [k, v] : block.items()) merged[k] = v;
    block = merged;
  }
  try {
    if (block.contains("mount") && block.contains("pan") && block.contains("tilt"))
      (void)drivers::calibration_from_json(block, o.camera.calibration.position, "calibration");
    else
      (void)drivers::calibration_spec_from_json(block, o.camera.calibration.position,
                                                "calibration");
  } catch (const fields::FieldError& e) {
    std::fprintf(stderr, "ptzcov calibrate: the fitted block is not valid: %s\n", e.what());
    return 1;
  }
  for (const auto& line : res.summary) std::fprintf(stderr, "ptzcov calibrate: %s\n", line.c_str());
  if (o.write) {
    try {
      const std::string text = read_input_file(o.config_path);
      write_file_atomically(o.config_path,
                            splice_calibration(text, o.camera.id, block, o.config_path));
    } catch (const std::exception& e) {
      return command_error("calibrate", e.what());
    }
    std::fprintf(stderr, "ptzcov calibrate: wrote cameras[id=%s].calibration in %s\n",
                 o.camera.id.c_str(), o.config_path.c_str());
    return 0;
  }
  std::cout << block_text(block, 0) << "\n";
  return 0;
}

}  // namespace ptzcov::cli
