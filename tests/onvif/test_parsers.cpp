// ONVIF response parsers against the recorded fixtures (agsh-onvif mock camera, Bosch 5100i).
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "ptzcov/http/url.hpp"
#include "ptzcov/onvif/parsers.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/wsse.hpp"

using namespace ptzcov;
using namespace ptzcov::onvif;
using namespace ptzcov::http;

namespace {

soap::SoapMessage body_of(const std::string& xml) {
  soap::SoapMessage m = soap::parse_envelope(xml);
  EXPECT_EQ(m.kind, soap::SoapKind::kBody) << m.error;
  return m;
}

constexpr const char* kGeneric =
    "http://www.onvif.org/ver10/tptz/PanTiltSpaces/PositionGenericSpace";

}  // namespace

TEST(Parsers, SystemDateAndTime) {
  auto m = body_of(test::agsh("GetSystemDateAndTime.xml"));
  std::chrono::system_clock::time_point t;
  std::string error;
  ASSERT_TRUE(parse_system_date_and_time(m.body_first, t, error)) << error;
  EXPECT_EQ(soap::format_utc(t), "2014-12-24T19:14:37.000Z");
}

TEST(Parsers, BoschClockIsAboutTwoAndAHalfYearsBehindTheCapture) {
  auto m = body_of(test::bosch_response(2));
  std::chrono::system_clock::time_point camera;
  std::string error;
  ASSERT_TRUE(parse_system_date_and_time(m.body_first, camera, error)) << error;
  EXPECT_EQ(soap::format_utc(camera), "2023-05-24T21:25:05.000Z");
  // capture_002.json: "timestamp": "2025-11-10T12:32:59-05:00"
  const auto captured = *soap::parse_utc("2025-11-10T12:32:59-05:00");
  const double years = std::chrono::duration<double>(camera - captured).count() / (365.25 * 86400);
  EXPECT_NEAR(years, -2.47, 0.02);
}

TEST(Parsers, CapabilitiesAndServicesGiveServiceAddresses) {
  ServiceAddresses a;
  std::string error;
  ASSERT_TRUE(parse_capabilities(body_of(test::agsh("GetCapabilities.xml")).body_first, a, error));
  EXPECT_EQ(a.media, "http://192.168.68.111/onvif/services");
  EXPECT_EQ(a.ptz, "http://192.168.68.111/onvif/services");
  ServiceAddresses s;
  ASSERT_TRUE(parse_services(body_of(test::agsh("GetServices.xml")).body_first, s, error));
  EXPECT_EQ(s.device, "http://192.168.68.111/onvif/services");
  EXPECT_EQ(s.ptz, "http://192.168.68.111/onvif/services");

  // An encoder labelled UTF-16 that sends UTF-8: the parser reads it anyway.
  ServiceAddresses e;
  ASSERT_TRUE(
      parse_capabilities(body_of(test::agsh("GetCapabilitiesEncoder.xml")).body_first, e, error))
      << error;
  EXPECT_EQ(e.ptz, "http://192.168.30.65/onvif/device_service");
  EXPECT_EQ(e.media, "http://192.168.30.65/onvif/device_service");

  for (int n : {3, 4}) {
    ServiceAddresses b;
    ASSERT_TRUE(parse_capabilities(body_of(test::bosch_response(n)).body_first, b, error)) << error;
    EXPECT_EQ(b.device, "http://192.168.1.201/onvif/device_service");
    EXPECT_EQ(b.media, "http://192.168.1.201/onvif/media_service");
    EXPECT_EQ(b.ptz, "");  // fixed dome: no PTZ service
    // Behind NAT we keep our configured host:port and take only the path.
    std::string uerr;
    const Url configured = *parse_url("http://127.0.0.1:18080/onvif/device_service", uerr);
    EXPECT_EQ(rebase(*parse_url(b.media, uerr), configured).to_string(),
              "http://127.0.0.1:18080/onvif/media_service");
  }
}

TEST(Parsers, DeviceInformation) {
  drivers::DeviceInfo d;
  std::string error;
  ASSERT_TRUE(parse_device_information(body_of(test::agsh("GetDeviceInformation.xml")).body_first,
                                       d, error));
  EXPECT_EQ(d.manufacturer, "Mockup Manufacturer");
  EXPECT_EQ(d.model, "Mockup Model");
  EXPECT_EQ(d.firmware, "Mockup_15_14_13");
  EXPECT_EQ(d.serial, "00000000");
  ASSERT_TRUE(parse_device_information(body_of(test::bosch_response(1)).body_first, d, error));
  EXPECT_EQ(d.manufacturer, "Bosch");
  EXPECT_EQ(d.model, "FLEXIDOME indoor 5100i IR");
  EXPECT_EQ(d.firmware, "8.71.0066");
  EXPECT_EQ(d.serial, "404754734001050102");
}

TEST(Parsers, ProfilesWithAndWithoutPtz) {
  std::vector<Profile> p;
  std::string error;
  ASSERT_TRUE(parse_profiles(body_of(test::agsh("GetProfiles.xml")).body_first, p, error));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].token, "main");
  EXPECT_EQ(p[0].name, "main");
  ASSERT_TRUE(p[0].ptz);
  EXPECT_EQ(p[0].ptz->token, "default");
  EXPECT_EQ(p[0].ptz->node_token, "default");
  EXPECT_EQ(p[0].ptz->default_pan_tilt_space, kGeneric);
  EXPECT_EQ(pick_profile(p, ""), &p[0]);
  EXPECT_EQ(pick_profile(p, "other"), nullptr);

  std::vector<Profile> b;
  ASSERT_TRUE(parse_profiles(body_of(test::bosch_response(5)).body_first, b, error)) << error;
  ASSERT_GE(b.size(), 3u);
  EXPECT_EQ(b[0].token, "0");
  EXPECT_EQ(b[0].name, "Profile_L1S1");
  EXPECT_EQ(b[1].token, "1");
  EXPECT_EQ(b[2].name, "Profile_L1S3");
  for (const auto& prof : b) EXPECT_FALSE(prof.ptz) << prof.token;
  EXPECT_EQ(pick_profile(b, ""), nullptr);
  EXPECT_EQ(pick_profile(b, "1"), &b[1]);
}

TEST(Parsers, ConfigurationOptionsAdvertiseZeroToOne) {
  drivers::PtzRanges r;
  std::string error;
  PtzConfigRef cfg;
  cfg.default_pan_tilt_space = kGeneric;
  ASSERT_TRUE(parse_configuration_options(
      body_of(test::agsh("GetConfigurationOptions.xml")).body_first, cfg, r, error))
      << error;
  EXPECT_EQ(r.pan_tilt_space, kGeneric);
  EXPECT_EQ(r.zoom_space, "http://www.onvif.org/ver10/tptz/ZoomSpaces/PositionGenericSpace");
  EXPECT_DOUBLE_EQ(r.pan.min, 0.0);
  EXPECT_DOUBLE_EQ(r.pan.max, 1.0);
  EXPECT_DOUBLE_EQ(r.tilt.min, 0.0);
  EXPECT_DOUBLE_EQ(r.tilt.max, 1.0);
  EXPECT_DOUBLE_EQ(r.zoom.min, 0.0);
  EXPECT_DOUBLE_EQ(r.zoom.max, 1.0);
  EXPECT_TRUE(r.pan.present());
}

TEST(Parsers, ConfigurationOptionsInDegreesAndMissingAxes) {
  const std::string xml = soap::build_envelope(
      "<tptz:GetConfigurationOptionsResponse><tptz:PTZConfigurationOptions><tt:Spaces>"
      "<tt:AbsolutePanTiltPositionSpace><tt:URI>urn:other</tt:URI><tt:XRange><tt:Min>-1</tt:Min>"
      "<tt:Max>1</tt:Max></tt:XRange><tt:YRange><tt:Min>-1</tt:Min><tt:Max>1</tt:Max></tt:YRange>"
      "</tt:AbsolutePanTiltPositionSpace>"
      "<tt:AbsolutePanTiltPositionSpace><tt:URI>urn:degrees</tt:URI><tt:XRange><tt:Min>-170</"
      "tt:Min>"
      "<tt:Max>170</tt:Max></tt:XRange><tt:YRange><tt:Min>-90</tt:Min><tt:Max>10.5</tt:Max></"
      "tt:YRange>"
      "</tt:AbsolutePanTiltPositionSpace>"
      "<tt:AbsoluteZoomPositionSpace><tt:URI>urn:z</tt:URI><tt:XRange><tt:Min>0</tt:Min>"
      "<tt:Max>0</tt:Max></tt:XRange></tt:AbsoluteZoomPositionSpace>"
      "</tt:Spaces></tptz:PTZConfigurationOptions></tptz:GetConfigurationOptionsResponse>");
  PtzConfigRef cfg;
  cfg.default_pan_tilt_space = "urn:degrees";
  drivers::PtzRanges r;
  std::string error;
  ASSERT_TRUE(parse_configuration_options(body_of(xml).body_first, cfg, r, error)) << error;
  EXPECT_EQ(r.pan_tilt_space, "urn:degrees");
  EXPECT_DOUBLE_EQ(r.pan.min, -170.0);
  EXPECT_DOUBLE_EQ(r.tilt.max, 10.5);
  EXPECT_FALSE(r.zoom.present());  // Min == Max: no zoom axis
}

// The ranges the agsh camera advertises (its GetConfigurationOptions): every axis present.
drivers::PtzRanges agsh_ranges() {
  drivers::PtzRanges r;
  r.pan = {0, 1};
  r.tilt = {0, 1};
  r.zoom = {0, 1};
  return r;
}

TEST(Parsers, StatusPositionAndMoveStatus) {
  drivers::PtzReading r;
  std::string error;
  ASSERT_TRUE(
      parse_ptz_status(body_of(test::agsh("GetStatus.xml")).body_first, agsh_ranges(), r, error));
  EXPECT_DOUBLE_EQ(r.pose.pan, -0.864665985);
  EXPECT_DOUBLE_EQ(r.pose.tilt, 0.267444015);
  EXPECT_DOUBLE_EQ(r.pose.zoom, 0.211861998);
  EXPECT_FALSE(r.moving);
  std::string moving = test::agsh("GetStatus.xml");
  moving.replace(moving.find("<tt:Zoom>IDLE"), 13, "<tt:Zoom>moving");  // lower case on purpose
  ASSERT_TRUE(parse_ptz_status(body_of(moving).body_first, agsh_ranges(), r, error));
  EXPECT_TRUE(r.moving);
}

// ONVIF makes Position and its axes optional. Missing for an axis the camera advertises, it is an
// error naming the element (never a pose of zeros); for an axis it lacks, the value is kept.
TEST(Parsers, StatusWithoutThePositionOfAnAdvertisedAxisIsNamed) {
  const std::string fixture = test::agsh("GetStatus.xml");
  const auto without = [&fixture](const std::string& open, const std::string& close) {
    std::string xml = fixture;
    const auto from = xml.find(open);
    xml.erase(from, xml.find(close, from) + close.size() - from);
    return xml;
  };
  const std::string no_position = without("<tt:Position>", "</tt:Position>");
  const std::string no_pan_tilt = without("<tt:PanTilt space=", "</tt:PanTilt>");
  const std::string no_zoom = without("<tt:Zoom space=", "</tt:Zoom>");
  struct Case {
    const std::string* xml;
    const char* error;
  };
  for (const Case& c :
       {Case{&no_position, "PTZStatus has no Position"},
        Case{&no_pan_tilt, "Position has no PanTilt, but the camera advertises pan/tilt"},
        Case{&no_zoom, "Position has no Zoom, but the camera advertises zoom"}}) {
    drivers::PtzReading r;
    r.pose = {0.5, 0.5, 0.5};
    std::string error;
    EXPECT_FALSE(parse_ptz_status(body_of(*c.xml).body_first, agsh_ranges(), r, error)) << c.error;
    EXPECT_EQ(error, c.error);
  }

  drivers::PtzRanges pan_tilt_only = agsh_ranges();
  pan_tilt_only.zoom = {0, 0};  // Min == Max: no zoom axis
  drivers::PtzReading r;
  r.pose.zoom = 0.5;
  std::string error;
  ASSERT_TRUE(parse_ptz_status(body_of(no_zoom).body_first, pan_tilt_only, r, error)) << error;
  EXPECT_DOUBLE_EQ(r.pose.pan, -0.864665985);
  EXPECT_DOUBLE_EQ(r.pose.zoom, 0.5);
}

TEST(Parsers, SnapshotUris) {
  std::string uri, error;
  ASSERT_TRUE(parse_snapshot_uri(body_of(test::agsh("GetSnapshotUri.xml")).body_first, uri, error))
      << error;
  EXPECT_EQ(
      uri,
      "http://192.168.68.111/onvif-cgi/jpg/image.cgi?resolution=800x600&compression=20&camera=1");
  for (int n = 10; n <= 13; ++n) {
    ASSERT_TRUE(parse_snapshot_uri(body_of(test::bosch_response(n)).body_first, uri, error)) << n;
    EXPECT_EQ(uri, "http://192.168.1.201/snap.jpg?JpegCam=1");
    const Url configured = *parse_url("http://127.0.0.1:18080/onvif/device_service", error);
    EXPECT_EQ(rebase(*parse_url(uri, error), configured).to_string(),
              "http://127.0.0.1:18080/snap.jpg?JpegCam=1");
  }
}

TEST(Parsers, WrongResponseElementIsNamed) {
  drivers::DeviceInfo d;
  std::string error;
  EXPECT_FALSE(parse_device_information(body_of(test::agsh("GetStatus.xml")).body_first, d, error));
  EXPECT_EQ(error,
            "expected <GetDeviceInformationResponse> but the Body holds <GetStatusResponse>");
  drivers::PtzReading r;
  drivers::PtzRanges pan_tilt;
  pan_tilt.pan = pan_tilt.tilt = {-1, 1};
  EXPECT_FALSE(parse_ptz_status(
      body_of(soap::build_envelope("<tptz:GetStatusResponse><tptz:PTZStatus><tt:Position>"
                                   "<tt:PanTilt x=\"nan\" y=\"1\"/></tt:Position></tptz:PTZStatus>"
                                   "</tptz:GetStatusResponse>"))
          .body_first,
      pan_tilt, r, error));
  EXPECT_EQ(error, "Position/PanTilt lacks numeric x and y");
}
