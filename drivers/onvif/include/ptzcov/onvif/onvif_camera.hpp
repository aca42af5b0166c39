// OnvifCamera: a PtzCamera over ONVIF (device, media ver10 and PTZ ver20 services).
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/http/log.hpp"
#include "ptzcov/http/url.hpp"
#include "ptzcov/onvif/parsers.hpp"
#include "ptzcov/onvif/soap_client.hpp"

namespace ptzcov::onvif {

struct OnvifConfig {
  std::string device_url;  // e.g. http://127.0.0.1:8080/onvif/device_service
  std::string username;    // empty = no authentication
  std::string password;
  std::string profile_token;  // empty = first profile with a PTZ configuration
  AuthPreference auth = AuthPreference::kAuto;
  DigestRequirement digest = DigestRequirement::kAny;
  LogSink log;
  HttpLimits limits;
};

class OnvifCamera final : public drivers::PtzCamera {
 public:
  explicit OnvifCamera(OnvifConfig config);

  drivers::Status connect(drivers::Deadline deadline) override;
  drivers::Status read(drivers::PtzReading& out, drivers::Deadline deadline) override;
  drivers::Status absolute_move(const drivers::MoveRequest& move,
                                drivers::Deadline deadline) override;
  drivers::Status stop(drivers::Deadline deadline) override;
  drivers::Status snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline deadline) override;
  const drivers::DeviceInfo& device_info() const override { return device_; }
  const drivers::PtzRanges& ranges() const override { return ranges_; }

  // What connect() learned, for `ptzcov probe` and the daemon's status page.
  double clock_offset_s() const noexcept { return clock_offset_s_; }  // camera minus us
  const std::vector<Profile>& profiles() const noexcept { return profiles_; }
  const std::string& profile_token() const noexcept { return profile_.token; }
  bool has_ptz() const noexcept { return profile_.ptz.has_value() && !ptz_url_.host.empty(); }
  const std::string& snapshot_uri() const noexcept { return snapshot_uri_; }
  const Url& media_url() const noexcept { return media_url_; }
  const Url& ptz_url() const noexcept { return ptz_url_; }
  AuthMode auth_mode() const noexcept { return soap_.auth_mode(); }
  std::string digest_in_use() const { return soap_.digest_in_use(); }  // "" without Digest
  // The connect() step that failed last ("GetProfiles", ...), empty after success.
  const std::string& failed_step() const noexcept { return failed_step_; }

 private:
  drivers::Status call(const Url& url, std::string_view action, const std::string& body,
                       bool authenticate, soap::SoapMessage& out, drivers::Deadline deadline);
  drivers::Status parsed(bool ok, std::string_view op, const std::string& error);
  drivers::Status fail(std::string step, drivers::Status s);
  drivers::Status require_ptz() const;
  Url rebased(const std::string& advertised, const Url& fallback) const;

  OnvifConfig config_;
  SoapClient soap_;
  Url device_url_;
  Url media_url_;
  Url ptz_url_;
  std::string url_error_;
  drivers::DeviceInfo device_;
  drivers::PtzRanges ranges_;
  std::vector<Profile> profiles_;
  Profile profile_;
  std::string snapshot_uri_;
  double clock_offset_s_ = 0.0;
  std::string failed_step_;
  bool connected_ = false;
};

}  // namespace ptzcov::onvif
