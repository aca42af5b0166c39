// The drivers the daemon knows, and the wiring of their log lines into the daemon's log.
#include "ptzcov/daemon/camera_factory.hpp"

#include <stdexcept>
#include <string>

#include "ptzcov/daemon/log.hpp"
#include "ptzcov/drivers/fixed_camera.hpp"
#include "ptzcov/fake/fake_camera.hpp"
#include "ptzcov/isapi/isapi_camera.hpp"
#include "ptzcov/onvif/onvif_camera.hpp"
#include "ptzcov/vapix/vapix_camera.hpp"

namespace ptzcov::daemon {
namespace {

LogLevel daemon_level(http::LogLevel level) {
  switch (level) {
    case http::LogLevel::kDebug:
      return LogLevel::kDebug;
    case http::LogLevel::kInfo:
      return LogLevel::kInfo;
    case http::LogLevel::kWarning:
      return LogLevel::kWarning;
    case http::LogLevel::kError:
      return LogLevel::kError;
  }
  return LogLevel::kInfo;
}

// The sink is called on the thread calling the driver; daemon::log is safe from any thread.
http::LogSink sink_for(const CameraConfig& config) {
  return [prefix = config.id + ": "](http::LogLevel level, std::string_view message) {
    log(daemon_level(level), prefix + std::string(message));
  };
}

http::DigestRequirement digest_of(const CameraConfig& config) {
  return config.digest == "sha256" ? http::DigestRequirement::kSha256
                                   : http::DigestRequirement::kAny;
}

// What the vendor drivers' configurations share (VapixConfig, IsapiConfig).
template <class Config>
Config vendor_config(const CameraConfig& config) {
  Config c;
  c.url = config.url;
  c.username = config.user;
  c.password = config.password;
  c.digest = digest_of(config);
  c.basic = config.basic_auth ? http::BasicPolicy::kAllow : http::BasicPolicy::kRefuse;
  c.log = sink_for(config);
  return c;
}

}  // namespace

std::unique_ptr<drivers::PtzCamera> make_camera(const CameraConfig& config) {
  if (config.driver == "onvif") return make_onvif_camera(config);
  if (config.driver == "vapix") {
    auto c = vendor_config<vapix::VapixConfig>(config);
    c.camera = config.channel;
    return std::make_unique<vapix::VapixCamera>(std::move(c));
  }
  if (config.driver == "isapi") {
    auto c = vendor_config<isapi::IsapiConfig>(config);
    c.channel = config.channel;
    return std::make_unique<isapi::IsapiCamera>(std::move(c));
  }
  if (config.driver == "fixed") return std::make_unique<drivers::FixedCamera>(config.id);
  if (config.driver == "fake") return make_fake_camera(config);
  throw std::invalid_argument("camera " + config.id + ": unknown driver \"" + config.driver + "\"");
}

std::unique_ptr<drivers::PtzCamera> make_onvif_camera(const CameraConfig& config) {
  onvif::OnvifConfig c;
  c.device_url = config.url;
  c.username = config.user;
  c.password = config.password;
  c.profile_token = config.profile;
  c.digest = digest_of(config);
  c.log = sink_for(config);
  return std::make_unique<onvif::OnvifCamera>(std::move(c));
}

std::unique_ptr<drivers::PtzCamera> make_fake_camera(const CameraConfig& config,
                                                     drivers::SimClock clock) {
  // parse_config resolved the same options already, so this does not throw for a valid config.
  return std::make_unique<fake::FakeCamera>(
      fake::resolve(config.fake, config.calibration, config.id, "fake"), std::move(clock));
}

}  // namespace ptzcov::daemon
