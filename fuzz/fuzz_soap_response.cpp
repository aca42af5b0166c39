// Fuzzes what a camera's reply goes through: XML parse, envelope/fault classification, every
// ONVIF response parser, and the server-side WS-Security extraction.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ptzcov/http/url.hpp"
#include "ptzcov/onvif/parsers.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/wsse.hpp"

using namespace ptzcov;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  soap::SoapMessage m = soap::parse_envelope(bytes);
  if (m.kind == soap::SoapKind::kNotSoap) return 0;
  const soap::Element r = m.body_first;
  std::string error;
  std::chrono::system_clock::time_point t;
  (void)onvif::parse_system_date_and_time(r, t, error);
  onvif::ServiceAddresses addr;
  (void)onvif::parse_capabilities(r, addr, error);
  (void)onvif::parse_services(r, addr, error);
  for (const auto* a : {&addr.device, &addr.media, &addr.ptz}) (void)http::parse_url(*a, error);
  drivers::DeviceInfo info;
  (void)onvif::parse_device_information(r, info, error);
  std::vector<onvif::Profile> profiles;
  (void)onvif::parse_profiles(r, profiles, error);
  onvif::PtzConfigRef cfg;
  if (const auto* p = onvif::pick_profile(profiles, "")) cfg = *p->ptz;
  drivers::PtzRanges ranges;
  (void)onvif::parse_configuration_options(r, cfg, ranges, error);
  drivers::PtzReading reading;
  (void)onvif::parse_ptz_status(r, ranges, reading, error);
  std::string uri;
  (void)onvif::parse_snapshot_uri(r, uri, error);
  if (const auto token = soap::extract_username_token(m.envelope, error)) {
    (void)soap::verify_username_token(*token, "admin");
  }
  return 0;
}
