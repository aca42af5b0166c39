// OnvifCamera: the connect sequence, PTZ commands and snapshots on top of SoapClient.
#include "ptzcov/onvif/onvif_camera.hpp"

#include <cmath>

#include "ptzcov/drivers/move_check.hpp"
#include "ptzcov/http/jpeg_reply.hpp"
#include "ptzcov/onvif/requests.hpp"
#include "ptzcov/soap/wsse.hpp"
#include "ptzcov/soap/xml.hpp"

namespace ptzcov::onvif {
using drivers::Status;
using drivers::StatusCode;

namespace {

constexpr std::string_view kDev = "http://www.onvif.org/ver10/device/wsdl/";
constexpr std::string_view kMed = "http://www.onvif.org/ver10/media/wsdl/";
constexpr std::string_view kPtzAct = "http://www.onvif.org/ver20/ptz/wsdl/";

std::string act(std::string_view base, std::string_view op) {
  return std::string(base) + std::string(op);
}

}  // namespace

OnvifCamera::OnvifCamera(OnvifConfig config)
    : config_(std::move(config)),
      soap_(config_.username, config_.password, config_.log, config_.limits, config_.auth,
            config_.digest) {
  if (auto u = parse_url(config_.device_url, url_error_)) device_url_ = *u;
}

Status OnvifCamera::fail(std::string step, Status s) {
  failed_step_ = std::move(step);
  return s;
}

Status OnvifCamera::call(const Url& url, std::string_view action, const std::string& body,
                         bool authenticate, soap::SoapMessage& out, drivers::Deadline deadline) {
  return soap_.call(url, action, body, authenticate, out, deadline);
}

Status OnvifCamera::parsed(bool ok, std::string_view op, const std::string& error) {
  if (ok) return Status::Ok();
  Status s = Status::Failure(StatusCode::kBadResponse, std::string(op) + ": " + error);
  soap_.log(LogLevel::kWarning, s.message);
  return s;
}

Url OnvifCamera::rebased(const std::string& advertised, const Url& fallback) const {
  if (advertised.empty()) return fallback;
  std::string error;
  const auto u = parse_url(advertised, error);
  if (!u) {
    soap_.log(LogLevel::kWarning, "ignoring advertised address: " + error);
    return fallback;
  }
  const Url out = rebase(*u, device_url_);
  if (u->host != device_url_.host || u->port != device_url_.port) {
    soap_.log(LogLevel::kDebug, "camera advertises " + advertised + "; using " + out.to_string());
  }
  return out;
}

Status OnvifCamera::connect(drivers::Deadline deadline) {
  connected_ = false;
  failed_step_.clear();
  if (device_url_.host.empty()) {
    return fail("configuration",
                Status::Failure(StatusCode::kInvalidArgument, "device URL: " + url_error_));
  }
  soap::SoapMessage m;
  std::string error;

  // 1. Clock first and unauthenticated: WS-Security Created must be in the camera's time.
  const auto sent_at = drivers::Clock::now();
  Status s = call(device_url_, act(kDev, "GetSystemDateAndTime"),
                  requests::get_system_date_and_time(), false, m, deadline);
  if (s.ok()) {
    std::chrono::system_clock::time_point camera_utc;
    s = parsed(parse_system_date_and_time(m.body_first, camera_utc, error), "GetSystemDateAndTime",
               error);
    if (s.ok()) {
      // The answer was produced somewhere in the round trip: take its midpoint.
      const auto now = drivers::Clock::now();
      const auto mid = sent_at + (now - sent_at) / 2;
      const auto wall_mid =
          std::chrono::system_clock::now() -
          std::chrono::duration_cast<std::chrono::system_clock::duration>(now - mid);
      soap_.set_camera_clock(camera_utc, mid);
      clock_offset_s_ = std::chrono::duration<double>(camera_utc - wall_mid).count();
      if (std::abs(clock_offset_s_) > 5.0) {
        soap_.log(LogLevel::kInfo, "camera clock is " + std::to_string(clock_offset_s_) +
                                       " s off ours; WS-Security uses the camera's");
      }
    }
  }
  if (!s.ok()) {
    // Only transport failures are fatal: some cameras want auth even for the clock.
    if (s.code == StatusCode::kTimeout || s.code == StatusCode::kUnreachable)
      return fail("GetSystemDateAndTime", s);
    soap_.log(LogLevel::kWarning, "no camera clock (" + s.message + "); using ours");
  }

  // 2. Service addresses.
  ServiceAddresses addr;
  s = call(device_url_, act(kDev, "GetCapabilities"), requests::get_capabilities(), true, m,
           deadline);
  if (!s.ok()) return fail("GetCapabilities", s);
  s = parsed(parse_capabilities(m.body_first, addr, error), "GetCapabilities", error);
  if (!s.ok()) return fail("GetCapabilities", s);
  s = call(device_url_, act(kDev, "GetServices"), requests::get_services(), true, m, deadline);
  if (s.ok()) {
    (void)parse_services(m.body_first, addr, error);
  } else if (s.code == StatusCode::kTimeout || s.code == StatusCode::kUnreachable ||
             s.code == StatusCode::kAuthFailed) {
    return fail("GetServices", s);
  }  // else: optional operation (ONVIF < 2.0); GetCapabilities is enough
  media_url_ = rebased(addr.media, device_url_);
  ptz_url_ = addr.ptz.empty() ? Url{} : rebased(addr.ptz, device_url_);

  // 3. Identity.
  s = call(device_url_, act(kDev, "GetDeviceInformation"), requests::get_device_information(), true,
           m, deadline);
  if (!s.ok()) return fail("GetDeviceInformation", s);
  s = parsed(parse_device_information(m.body_first, device_, error), "GetDeviceInformation", error);
  if (!s.ok()) return fail("GetDeviceInformation", s);

  // 4. Profiles.
  s = call(media_url_, act(kMed, "GetProfiles"), requests::get_profiles(), true, m, deadline);
  if (!s.ok()) return fail("GetProfiles", s);
  s = parsed(parse_profiles(m.body_first, profiles_, error), "GetProfiles", error);
  if (!s.ok()) return fail("GetProfiles", s);
  const Profile* chosen = pick_profile(profiles_, config_.profile_token);
  if (chosen == nullptr && !config_.profile_token.empty()) {
    return fail("GetProfiles",
                Status::Failure(StatusCode::kInvalidArgument,
                                "profile '" + config_.profile_token + "' does not exist"));
  }
  profile_ = chosen ? *chosen : (profiles_.empty() ? Profile{} : profiles_.front());

  // 5. Snapshot URI (any profile will do; no PTZ needed).
  snapshot_uri_.clear();
  if (!profile_.token.empty()) {
    s = call(media_url_, act(kMed, "GetSnapshotUri"), requests::get_snapshot_uri(profile_.token),
             true, m, deadline);
    if (s.ok() && parse_snapshot_uri(m.body_first, snapshot_uri_, error)) {
      std::string uerr;
      if (auto u = parse_url(snapshot_uri_, uerr))
        snapshot_uri_ = rebase(*u, device_url_).to_string();
    } else if (s.code == StatusCode::kTimeout || s.code == StatusCode::kUnreachable) {
      return fail("GetSnapshotUri", s);
    }
  }

  // 6. PTZ ranges, as advertised (0..1 and degrees are both common in the field).
  ranges_ = {};
  if (!profile_.ptz || ptz_url_.host.empty()) {
    return fail("GetProfiles", Status::Failure(StatusCode::kUnsupported,
                                               ptz_url_.host.empty()
                                                   ? "camera advertises no PTZ service"
                                                   : "no media profile has a PTZ configuration"));
  }
  s = call(ptz_url_, act(kPtzAct, "GetConfigurationOptions"),
           requests::get_configuration_options(profile_.ptz->token), true, m, deadline);
  if (!s.ok()) return fail("GetConfigurationOptions", s);
  s = parsed(parse_configuration_options(m.body_first, *profile_.ptz, ranges_, error),
             "GetConfigurationOptions", error);
  if (!s.ok()) return fail("GetConfigurationOptions", s);
  if (!ranges_.pan.present() && !ranges_.tilt.present() && !ranges_.zoom.present()) {
    return fail(
        "GetConfigurationOptions",
        Status::Failure(StatusCode::kUnsupported, "PTZ configuration has no absolute axis"));
  }

  // 7. One status read proves the PTZ service answers for this profile.
  drivers::PtzReading reading;
  s = read(reading, deadline);
  if (!s.ok()) return fail("GetStatus", s);
  connected_ = true;
  soap_.log(LogLevel::kInfo, "connected to " + device_.manufacturer + " " + device_.model +
                                 ", profile " + profile_.token + ", auth " +
                                 to_string(soap_.auth_mode()));
  return Status::Ok();
}

Status OnvifCamera::require_ptz() const {
  if (profile_.ptz && !ptz_url_.host.empty()) return Status::Ok();
  return Status::Failure(StatusCode::kUnsupported, "not connected to a PTZ profile");
}

Status OnvifCamera::read(drivers::PtzReading& out, drivers::Deadline deadline) {
  if (Status s = require_ptz(); !s.ok()) return s;
  soap::SoapMessage m;
  Status s = call(ptz_url_, act(kPtzAct, "GetStatus"), requests::get_status(profile_.token), true,
                  m, deadline);
  if (!s.ok()) return s;
  std::string error;
  drivers::PtzReading r = out;
  s = parsed(parse_ptz_status(m.body_first, ranges_, r, error), "GetStatus", error);
  if (s.ok()) out = r;
  return s;
}

Status OnvifCamera::absolute_move(const drivers::MoveRequest& move, drivers::Deadline deadline) {
  if (Status s = require_ptz(); !s.ok()) return s;
  if (Status s = drivers::check_move(move, ranges_, "absolute_move"); !s.ok()) return s;
  if (!move.pan && !move.tilt && !move.zoom) return Status::Ok();
  drivers::MoveRequest m = move;
  if (m.pan.has_value() != m.tilt.has_value()) {
    // ONVIF's PanTilt vector needs both; hold the other axis where it is now.
    drivers::PtzReading now;
    if (Status s = read(now, deadline); !s.ok()) return s;
    if (!m.pan) m.pan = now.pose.pan;
    if (!m.tilt) m.tilt = now.pose.tilt;
  }
  soap::SoapMessage reply;
  return call(ptz_url_, act(kPtzAct, "AbsoluteMove"),
              requests::absolute_move(profile_.token, m, ranges_), true, reply, deadline);
}

Status OnvifCamera::stop(drivers::Deadline deadline) {
  if (Status s = require_ptz(); !s.ok()) return s;
  soap::SoapMessage reply;
  return call(ptz_url_, act(kPtzAct, "Stop"), requests::stop(profile_.token), true, reply,
              deadline);
}

Status OnvifCamera::snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline deadline) {
  if (snapshot_uri_.empty()) {
    return Status::Failure(StatusCode::kUnsupported, "snapshot: the camera gave no snapshot URI");
  }
  std::string error;
  const auto url = parse_url(snapshot_uri_, error);
  if (!url) return Status::Failure(StatusCode::kBadResponse, "snapshot URI: " + error);
  HttpResponse r;
  Status s = soap_.get(*url, r, deadline);
  if (!s.ok()) return s;
  if (const std::string why = http::jpeg_problem(r); !why.empty()) {
    s = Status::Failure(StatusCode::kBadResponse, "snapshot: " + why);
    soap_.log(LogLevel::kWarning, s.message);
    return s;
  }
  jpeg.assign(r.body.begin(), r.body.end());
  return Status::Ok();
}

}  // namespace ptzcov::onvif
