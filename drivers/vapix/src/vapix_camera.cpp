// VapixCamera: connect (param.cgi, one position read), moves, the moving rule and snapshots.
#include "ptzcov/vapix/vapix_camera.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "ptzcov/drivers/move_check.hpp"
#include "ptzcov/drivers/settle.hpp"
#include "ptzcov/http/jpeg_reply.hpp"

namespace ptzcov::vapix {
using drivers::Status;
using drivers::StatusCode;
using http::LogLevel;

namespace {

constexpr double kRad = std::numbers::pi / 180.0;
constexpr const char* kParamGroups = "root.Brand,root.Properties,root.PTZ";

// An image/* media type, parameters ignored, as the ONVIF driver checks it.
// Fixed notation, no exponent (VAPIX parses plain decimals), trailing zeros dropped.
std::string decimal(double x, int precision) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed, precision);
  std::string s(buf, res.ptr);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

}  // namespace

VapixCamera::VapixCamera(VapixConfig config)
    : config_(std::move(config)),
      client_({config_.username, config_.password, config_.digest, config_.basic}, config_.log,
              config_.limits) {
  if (auto u = http::parse_url(config_.url, url_error_)) {
    base_ = *u;
    base_.target = "/";
  }
}

Status VapixCamera::fail(std::string step, Status s) {
  failed_step_ = std::move(step);
  return s;
}

std::string VapixCamera::ptz_target(const std::string& query) const {
  return "/axis-cgi/com/ptz.cgi?camera=" + std::to_string(config_.camera) + "&" + query;
}

// A GET whose 200 body must not be a VAPIX "Error:" body (kBadResponse with its text).
Status VapixCamera::get_text(std::string_view what, const std::string& target,
                             http::HttpResponse& out, drivers::Deadline deadline) {
  http::Url url = base_;
  url.target = target;
  Status s = client_.get(what, url, out, deadline);
  if (!s.ok()) return s;
  if (auto e = error_body(out.body)) {
    s = Status::Failure(StatusCode::kBadResponse,
                        std::string(what) + ": the camera answered \"Error: " + *e + "\"",
                        out.status);
    client_.log(LogLevel::kWarning, s.message);
  }
  return s;
}

Status VapixCamera::list_params(drivers::Deadline deadline) {
  http::HttpResponse r;
  std::string error;
  Status s =
      get_text("param.cgi", std::string("/axis-cgi/param.cgi?action=list&group=") + kParamGroups, r,
               deadline);
  std::string body;
  if (s.ok()) {
    body = std::move(r.body);
  } else if (s.code == StatusCode::kBadResponse && error_body(r.body)) {
    // Some firmwares refuse the whole list when one group is unknown: ask for each alone, and
    // do without Brand or Properties (identity only) but not without PTZ.
    client_.log(LogLevel::kInfo, s.message + "; listing the groups one by one");
    for (const char* group : {"root.Brand", "root.Properties", "root.PTZ"}) {
      http::HttpResponse g;
      const std::string what = std::string("param.cgi ") + group;
      Status gs = get_text(what, std::string("/axis-cgi/param.cgi?action=list&group=") + group, g,
                           deadline);
      if (!gs.ok()) {
        if (std::string_view(group) == "root.PTZ" || gs.code == StatusCode::kTimeout ||
            gs.code == StatusCode::kUnreachable || gs.code == StatusCode::kAuthFailed)
          return gs;
        continue;
      }
      if (!body.empty() && body.back() != '\n') body += '\n';
      body += g.body;
    }
  } else {
    return s;
  }
  if (!parse_ptz_params(body, config_.camera, params_, error)) {
    s = Status::Failure(StatusCode::kBadResponse, "param.cgi: " + error, 200);
    client_.log(LogLevel::kWarning, s.message);
    return s;
  }
  return Status::Ok();
}

Status VapixCamera::connect(drivers::Deadline deadline) {
  connected_ = false;
  failed_step_.clear();
  last_pose_.reset();
  target_.reset();
  if (base_.host.empty()) {
    return fail("configuration",
                Status::Failure(StatusCode::kInvalidArgument, "VAPIX URL: " + url_error_));
  }
  if (config_.camera < 1) {
    return fail("configuration",
                Status::Failure(StatusCode::kInvalidArgument, "VAPIX camera index must be >= 1"));
  }
  params_ = {};
  ranges_ = {};
  if (Status s = list_params(deadline); !s.ok()) return fail("param.cgi", s);
  ranges_.pan = params_.pan;
  ranges_.tilt = params_.tilt;
  ranges_.zoom = params_.zoom;
  ranges_.zoom.step = 1.0;  // zoom is an integer 1..9999; pan and tilt take 4 decimals
  ranges_.pan_tilt_space = "vapix:degrees";
  ranges_.zoom_space = "vapix:zoom-1-9999";
  if (!ranges_.pan.present() && !ranges_.tilt.present() && !ranges_.zoom.present()) {
    return fail("param.cgi",
                Status::Failure(StatusCode::kUnsupported,
                                "param.cgi: camera " + std::to_string(config_.camera) +
                                    " moves no axis absolutely (no root.PTZ.Support.S" +
                                    std::to_string(config_.camera) + ".Absolute*=true)"));
  }
  http::Url snap = base_;
  snap.target = "/axis-cgi/jpg/image.cgi?camera=" + std::to_string(config_.camera);
  snapshot_uri_ = snap.to_string();
  connected_ = true;
  drivers::NativePose pose;
  if (Status s = query_position(pose, deadline); !s.ok()) {
    connected_ = false;
    return fail("query=position", s);
  }
  last_pose_ = pose;
  last_change_ = drivers::Clock::now();
  return Status::Ok();
}

Status VapixCamera::query_position(drivers::NativePose& pose, drivers::Deadline deadline) {
  http::HttpResponse r;
  Status s = get_text("query=position", ptz_target("query=position"), r, deadline);
  if (!s.ok()) return s;
  Position p;
  std::string error;
  if (!parse_position(r.body, p, error) || !position_in_ranges(p, ranges_, pose, error)) {
    s = Status::Failure(StatusCode::kBadResponse, "query=position: " + error, r.status);
    client_.log(LogLevel::kWarning, s.message);
  }
  return s;
}

Status VapixCamera::read(drivers::PtzReading& out, drivers::Deadline deadline) {
  if (!connected_) return Status::Failure(StatusCode::kUnsupported, "read: not connected");
  drivers::NativePose pose;
  if (Status s = query_position(pose, deadline); !s.ok()) return s;
  const auto now = drivers::Clock::now();
  const bool changed = last_pose_ && drivers::pose_change(*last_pose_, pose) > kChangeEpsilon;
  if (changed) last_change_ = now;
  last_pose_ = pose;
  bool pending = false;
  if (target_) {
    auto away = [](const std::optional<double>& t, double at, double tol) {
      return t && std::abs(*t - at) > tol;
    };
    const bool far = away(target_->pan, pose.pan, kArrivalToleranceDeg) ||
                     away(target_->tilt, pose.tilt, kArrivalToleranceDeg) ||
                     away(target_->zoom, pose.zoom, kArrivalToleranceZoom);
    const auto since = now - std::max(move_time_, last_change_);
    pending = far && since < config_.stall_grace;
    if (!far || !pending) {
      if (far) {
        client_.log(LogLevel::kInfo,
                    "read: position unchanged for stall_grace while away from "
                    "the target; taking the camera as at rest");
      }
      if (!changed) target_.reset();
    }
  }
  out.pose = pose;
  out.moving = changed || pending;
  return Status::Ok();
}

Status VapixCamera::absolute_move(const drivers::MoveRequest& move, drivers::Deadline deadline) {
  if (!connected_) return Status::Failure(StatusCode::kUnsupported, "absolute_move: not connected");
  if (Status s = drivers::check_move(move, ranges_, "absolute_move"); !s.ok()) return s;
  std::string query;
  drivers::MoveRequest sent;
  auto add = [&](const char* key, double v) {
    if (!query.empty()) query += '&';
    query += key;
    query += '=';
    query += decimal(v, 4);
  };
  if (move.pan) add("pan", *(sent.pan = *move.pan));
  if (move.tilt) add("tilt", *(sent.tilt = *move.tilt));
  if (move.zoom) {
    // VAPIX zoom is an integer; check_move kept it inside the range, so rounding does too.
    sent.zoom = std::clamp(std::round(*move.zoom), std::ceil(ranges_.zoom.min),
                           std::floor(ranges_.zoom.max));
    add("zoom", *sent.zoom);
  }
  if (query.empty()) return Status::Ok();
  http::Url url = base_;
  url.target = ptz_target(query);
  http::HttpResponse r;
  Status s = client_.get("absolute_move", url, r, deadline);
  if (!s.ok()) return s;
  if (auto e = error_body(r.body)) {
    s = Status::Failure(StatusCode::kInvalidArgument,
                        "absolute_move: the camera answered \"Error: " + *e + "\"", r.status);
    client_.log(LogLevel::kWarning, s.message);
    return s;
  }
  if (r.status == 200 && !r.body.empty() && http::describe_body(r.body) == "an HTML page") {
    s = Status::Failure(StatusCode::kBadResponse, "absolute_move: HTTP 200 with an HTML page",
                        r.status);
    client_.log(LogLevel::kWarning, s.message);
    return s;
  }
  target_ = sent;
  move_time_ = drivers::Clock::now();
  return Status::Ok();
}

Status VapixCamera::stop(drivers::Deadline deadline) {
  if (!connected_) return Status::Failure(StatusCode::kUnsupported, "stop: not connected");
  http::HttpResponse r;
  http::Url url = base_;
  url.target = ptz_target("move=stop");
  Status s = client_.get("stop", url, r, deadline);
  if (!s.ok()) return s;
  if (auto e = error_body(r.body)) {
    s = Status::Failure(StatusCode::kBadResponse, "stop: the camera answered \"Error: " + *e + "\"",
                        r.status);
    client_.log(LogLevel::kWarning, s.message);
    return s;
  }
  target_.reset();
  return Status::Ok();
}

Status VapixCamera::snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline deadline) {
  if (snapshot_uri_.empty())
    return Status::Failure(StatusCode::kUnsupported, "snapshot: not connected");
  http::Url url = base_;
  url.target = "/axis-cgi/jpg/image.cgi?camera=" + std::to_string(config_.camera);
  http::HttpResponse r;
  Status s = client_.get("snapshot", url, r, deadline);
  if (!s.ok()) return s;
  if (const std::string why = http::jpeg_problem(r); !why.empty()) {
    s = Status::Failure(StatusCode::kBadResponse, "snapshot: " + why, r.status);
    client_.log(LogLevel::kWarning, s.message);
    return s;
  }
  jpeg.assign(r.body.begin(), r.body.end());
  return Status::Ok();
}

drivers::DeviceAxes VapixCamera::device_axes() const {
  drivers::DeviceAxes axes;
  if (ranges_.pan.present()) {
    // Clockwise from above: our right-handed pan is the negated degrees.
    axes.pan = drivers::AxisMap{ranges_.pan.min, ranges_.pan.max, -ranges_.pan.min * kRad,
                                -ranges_.pan.max * kRad};
  }
  if (ranges_.tilt.present()) {
    axes.tilt = drivers::AxisMap{ranges_.tilt.min, ranges_.tilt.max, ranges_.tilt.min * kRad,
                                 ranges_.tilt.max * kRad};
  }
  if (ranges_.zoom.present() && params_.field_angle_wide_deg && params_.field_angle_tele_deg) {
    axes.hfov_deg_at_zoom_min = params_.field_angle_wide_deg;
    axes.hfov_deg_at_zoom_max = params_.field_angle_tele_deg;
  }
  return axes;
}

}  // namespace ptzcov::vapix
