// The ISAPI parsers on the recorded bodies of real units (fixtures/SOURCES.md) and on synthetic
// bad ones: each value asserted, each failure a one-line reason naming the element.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ptzcov/isapi/isapi_camera.hpp"
#include "ptzcov/isapi/parsers.hpp"

namespace {

using namespace ptzcov::isapi;

std::string fixture(const std::string& name) {
  std::ifstream in(PTZCOV_SOURCE_DIR "/tests/isapi/fixtures/" + name, std::ios::binary);
  EXPECT_TRUE(in) << name;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* kNs20 = "xmlns=\"http://www.hikvision.com/ver20/XMLSchema\"";

std::string status_body(const std::string& inner, const std::string& ns = kNs20) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?><PTZStatus version=\"2.0\" " + ns + ">" +
         inner + "</PTZStatus>";
}

TEST(IsapiParsers, RecordedStatusOfDs2df8425ix) {
  PtzStatus st;
  std::string error;
  ASSERT_TRUE(parse_status(fixture("ds-2df8425ix-aelw-status.xml"), st, error)) << error;
  ASSERT_TRUE(st.azimuth && st.elevation && st.zoom);
  EXPECT_DOUBLE_EQ(*st.azimuth, 3202.0);
  EXPECT_DOUBLE_EQ(*st.elevation, 182.0);  // 18.2 degrees below the horizon
  EXPECT_DOUBLE_EQ(*st.zoom, 172.0);       // 17.2x
}

TEST(IsapiParsers, RecordedCapabilitiesTakeTheAbsoluteSpaceNotLfPositionCap) {
  Capabilities caps;
  std::string error;
  ASSERT_TRUE(parse_capabilities(fixture("ds-2df8425ix-aelw-capabilities.xml"), caps, error))
      << error;
  EXPECT_EQ(caps.source, "AbsolutePanTiltPositionSpace");
  ASSERT_TRUE(caps.azimuth && caps.elevation && caps.zoom);
  EXPECT_DOUBLE_EQ(caps.azimuth->min, 0.0);
  EXPECT_DOUBLE_EQ(caps.azimuth->max, 3600.0);
  // LFPositionCap in the same body says -900..2700: not the absolute move's range.
  EXPECT_DOUBLE_EQ(caps.elevation->min, -500.0);
  EXPECT_DOUBLE_EQ(caps.elevation->max, 600.0);
  EXPECT_DOUBLE_EQ(caps.zoom->min, 10.0);
  EXPECT_DOUBLE_EQ(caps.zoom->max, 250.0);
}

TEST(IsapiParsers, RecordedDeviceInfoOfAPtzDomeAndABullet) {
  ptzcov::drivers::DeviceInfo d;
  std::string error;
  ASSERT_TRUE(parse_device_info(fixture("ds-2df8425ix-aelw-deviceinfo.xml"), d, error)) << error;
  EXPECT_EQ(d.model, "DS-2DF8425IX-AELW");
  EXPECT_EQ(d.manufacturer, "hikvision");
  EXPECT_EQ(d.firmware, "V5.8.0 build 230208");
  EXPECT_EQ(d.serial, "DS-2DF8425IX-AELW20240712CCWRFH3535597");
  ASSERT_TRUE(parse_device_info(fixture("ds-2cd2386g2-iu-deviceinfo.xml"), d, error)) << error;
  EXPECT_EQ(d.model, "DS-2CD2386G2-IU");
  EXPECT_EQ(d.firmware, "V5.7.14 build 231028");
  EXPECT_EQ(d.serial, "DS-2CD2386G2-IU00000000AAWRJ00000000");
}

TEST(IsapiParsers, RecordedResponseStatusBodies) {
  struct Case {
    const char* file;
    int code;
    const char* text;
    const char* sub;
    const char* url;
    ptzcov::drivers::StatusCode mapped;
  };
  const Case cases[] = {
      {"methodnotallowed-403.xml", 6, "Invalid Operation", "methodNotAllowed",
       "/ISAPI/System/Video/inputs/channels/1/focus", ptzcov::drivers::StatusCode::kUnsupported},
      {"picture-badxmlcontent.xml", 6, "Invalid XML Content", "badXmlContent",
       "/ISAPI/Streaming/channels/101/picture", ptzcov::drivers::StatusCode::kInvalidArgument},
      {"picture-notsupport.xml", 4, "Invalid Operation", "notSupport",
       "/ISAPI/Streaming/channels/101/picture", ptzcov::drivers::StatusCode::kUnsupported},
      {"picture-deviceerror.xml", 3, "Device Error", "deviceError", "",
       ptzcov::drivers::StatusCode::kHttpError},
  };
  for (const Case& c : cases) {
    ResponseStatus rs;
    std::string error;
    ASSERT_TRUE(parse_response_status(fixture(c.file), rs, error)) << c.file << ": " << error;
    EXPECT_EQ(rs.status_code, c.code) << c.file;
    EXPECT_EQ(rs.status_string, c.text) << c.file;
    EXPECT_EQ(rs.sub_status_code, c.sub) << c.file;
    EXPECT_EQ(rs.request_url, c.url) << c.file;
    EXPECT_FALSE(rs.ok());
    const auto s = status_from(rs, "snapshot", 403);
    EXPECT_EQ(s.code, c.mapped) << c.file;
    EXPECT_EQ(s.fault_subcode, c.sub);
    EXPECT_NE(s.message.find(c.sub), std::string::npos) << s.message;
  }
}

TEST(IsapiParsers, AResponseStatusWhereAStatusWasExpectedSaysWhatTheCameraAnswered) {
  PtzStatus st;
  std::string error;
  EXPECT_FALSE(parse_status(fixture("picture-notsupport.xml"), st, error));
  EXPECT_EQ(error, "the camera answered statusCode 4 (Invalid Operation, notSupport)");
}

TEST(IsapiParsers, NamespacesAndNone) {
  for (const std::string& ns :
       {std::string(kNs20), std::string("xmlns=\"http://www.hikvision.com/ver10/XMLSchema\""),
        std::string("xmlns=\"http://www.isapi.org/ver20/XMLSchema\""), std::string("")}) {
    PtzStatus st;
    std::string error;
    ASSERT_TRUE(parse_status(status_body("<AbsoluteHigh><elevation>-15</elevation><azimuth>2705"
                                         "</azimuth><absoluteZoom>20</absoluteZoom></AbsoluteHigh>",
                                         ns),
                             st, error))
        << ns << ": " << error;
    EXPECT_DOUBLE_EQ(*st.azimuth, 2705.0);
    EXPECT_DOUBLE_EQ(*st.elevation, -15.0);
    EXPECT_DOUBLE_EQ(*st.zoom, 20.0);
  }
}

TEST(IsapiParsers, StatusOddities) {
  PtzStatus st;
  std::string error;
  // Lower-case absoluteHigh (seen in a simulator), 3600 read as 0, decimals accepted.
  ASSERT_TRUE(parse_status(status_body("<absoluteHigh><elevation> 450.5 </elevation><azimuth>3600"
                                       "</azimuth><absoluteZoom>10</absoluteZoom></absoluteHigh>"),
                           st, error))
      << error;
  EXPECT_DOUBLE_EQ(*st.azimuth, 0.0);
  EXPECT_DOUBLE_EQ(*st.elevation, 450.5);
  // No AbsoluteHigh at all: parsed, every axis empty (the camera decides).
  ASSERT_TRUE(parse_status(status_body("<patrolStatus>idle</patrolStatus>"), st, error));
  EXPECT_FALSE(st.azimuth || st.elevation || st.zoom);
  // One axis missing: empty, the others read.
  ASSERT_TRUE(parse_status(
      status_body("<AbsoluteHigh><azimuth>12</azimuth><elevation>3</elevation></AbsoluteHigh>"), st,
      error));
  EXPECT_DOUBLE_EQ(*st.azimuth, 12.0);
  EXPECT_FALSE(st.zoom);
}

TEST(IsapiParsers, BadStatusBodiesNameTheElement) {
  struct Case {
    std::string body;
    std::string error;
  };
  const Case cases[] = {
      {status_body("<AbsoluteHigh><elevation>x</elevation><azimuth>1</azimuth></AbsoluteHigh>"),
       "PTZStatus/AbsoluteHigh/elevation is not a number: 'x'"},
      {status_body("<AbsoluteHigh><azimuth>4000</azimuth></AbsoluteHigh>"),
       "PTZStatus/AbsoluteHigh/azimuth 4000.000000 is outside 0.000000..3600.000000"},
      {status_body("<AbsoluteHigh><azimuth>-1</azimuth></AbsoluteHigh>"),
       "PTZStatus/AbsoluteHigh/azimuth -1.000000 is outside 0.000000..3600.000000"},
      {status_body("<AbsoluteHigh><elevation>901</elevation></AbsoluteHigh>"),
       "PTZStatus/AbsoluteHigh/elevation 901.000000 is outside -900.000000..900.000000"},
      {status_body("<AbsoluteHigh><absoluteZoom>0</absoluteZoom></AbsoluteHigh>"),
       "PTZStatus/AbsoluteHigh/absoluteZoom 0.000000 is outside 1.000000..10000.000000"},
      {"<DeviceInfo><model>x</model></DeviceInfo>",
       "expected <PTZStatus> but the body holds <DeviceInfo>"},
  };
  for (const Case& c : cases) {
    PtzStatus st;
    std::string error;
    EXPECT_FALSE(parse_status(c.body, st, error)) << c.body;
    EXPECT_EQ(error, c.error) << c.body;
  }
}

TEST(IsapiParsers, NotXmlSaysWhatCameInstead) {
  PtzStatus st;
  std::string error;
  EXPECT_FALSE(parse_status("", st, error));
  EXPECT_EQ(error.rfind("not XML (an empty body)", 0), 0u) << error;
  EXPECT_FALSE(parse_status("<!DOCTYPE html><html><body>Login</body></html>", st, error));
  EXPECT_EQ(error.rfind("not XML (an HTML page)", 0), 0u) << error;
  // Well-formed XHTML parses, and is refused by its root.
  EXPECT_FALSE(parse_status("<html><body>Login</body></html>", st, error));
  EXPECT_EQ(error, "expected <PTZStatus> but the body holds <html>");
  const std::string whole = fixture("ds-2df8425ix-aelw-status.xml");
  EXPECT_FALSE(parse_status(whole.substr(0, whole.size() / 2), st, error));
  EXPECT_EQ(error.rfind("not XML (a body of 127 bytes): XML parse error", 0), 0u) << error;
  const std::string huge = status_body(std::string(kMaxBodyBytes, ' '));
  EXPECT_FALSE(parse_status(huge, st, error));
  EXPECT_NE(error.find("exceeds the limit"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
}

TEST(IsapiParsers, CapabilitiesVariants) {
  Capabilities caps;
  std::string error;
  // Lower-case min/max, PTZChannelCap, zoom written as XRange.
  ASSERT_TRUE(parse_capabilities(
      "<PTZChannelCap><AbsolutePanTiltPositionSpace><XRange><min>0</min><max>3599</max></XRange>"
      "<YRange><min>-900</min><max>900</max></YRange></AbsolutePanTiltPositionSpace>"
      "<AbsoluteZoomPositionSpace><XRange><Min>10</Min><Max>40</Max></XRange>"
      "</AbsoluteZoomPositionSpace></PTZChannelCap>",
      caps, error))
      << error;
  EXPECT_DOUBLE_EQ(caps.azimuth->max, 3599.0);
  EXPECT_DOUBLE_EQ(caps.elevation->min, -900.0);
  EXPECT_DOUBLE_EQ(caps.zoom->max, 40.0);
  // Only a zoom space: a zoom-only channel.
  ASSERT_TRUE(parse_capabilities(
      "<PTZChanelCap><AbsoluteZoomPositionSpace><ZRange><Min>10</Min><Max>300</Max></ZRange>"
      "</AbsoluteZoomPositionSpace></PTZChanelCap>",
      caps, error));
  EXPECT_FALSE(caps.azimuth || caps.elevation);
  EXPECT_DOUBLE_EQ(caps.zoom->max, 300.0);
  // Synthetic: ranges as AbsoluteHigh attributes (min/max, or an opt list).
  ASSERT_TRUE(parse_capabilities(
      "<PTZChanelCap><AbsoluteHigh><elevation min=\"-50\" max=\"900\"/><azimuth opt=\"0,3600\"/>"
      "<absoluteZoom min=\"10\" max=\"320\"/></AbsoluteHigh></PTZChanelCap>",
      caps, error))
      << error;
  EXPECT_EQ(caps.source, "AbsoluteHigh");
  EXPECT_DOUBLE_EQ(caps.elevation->min, -50.0);
  EXPECT_DOUBLE_EQ(caps.azimuth->max, 3600.0);
  EXPECT_DOUBLE_EQ(caps.zoom->max, 320.0);
  // No absolute space at all (a continuous-only head): parsed, nothing present.
  ASSERT_TRUE(parse_capabilities(
      "<PTZChanelCap><ContinuousPanTiltSpace><XRange><Min>-100</Min><Max>100</Max></XRange>"
      "</ContinuousPanTiltSpace></PTZChanelCap>",
      caps, error));
  EXPECT_FALSE(caps.azimuth || caps.elevation || caps.zoom);
}

TEST(IsapiParsers, BadCapabilitiesNameTheElement) {
  const std::pair<std::string, std::string> cases[] = {
      {"<PTZChanelCap><AbsolutePanTiltPositionSpace><XRange><Min>0</Min><Max>3600</Max></XRange>"
       "</AbsolutePanTiltPositionSpace></PTZChanelCap>",
       "AbsolutePanTiltPositionSpace has no <YRange>"},
      {"<PTZChanelCap><AbsolutePanTiltPositionSpace><XRange><Min>0</Min></XRange><YRange/>"
       "</AbsolutePanTiltPositionSpace></PTZChanelCap>",
       "AbsolutePanTiltPositionSpace/XRange has no <Max>"},
      {"<PTZChanelCap><AbsolutePanTiltPositionSpace><XRange><Min>a</Min><Max>1</Max></XRange>"
       "<YRange/></AbsolutePanTiltPositionSpace></PTZChanelCap>",
       "AbsolutePanTiltPositionSpace/XRange/Min is not a number: 'a'"},
      {"<PTZChanelCap><AbsoluteZoomPositionSpace><ZRange><Min>40</Min><Max>10</Max></ZRange>"
       "</AbsoluteZoomPositionSpace></PTZChanelCap>",
       "AbsoluteZoomPositionSpace/ZRange has Min 40.000000 above Max 10.000000"},
      {"<PTZChanelCap><AbsolutePanTiltPositionSpace><XRange><Min>0</Min><Max>3600</Max></XRange>"
       "<YRange><Min>-900</Min><Max>2700</Max></YRange></AbsolutePanTiltPositionSpace>"
       "</PTZChanelCap>",
       "elevation range -900.000000..2700.000000 is outside -900.000000..900.000000"},
      {"<PTZChanelCap><AbsoluteHigh><azimuth min=\"0\"/></AbsoluteHigh></PTZChanelCap>",
       "AbsoluteHigh/azimuth has neither min/max nor opt attributes"},
      {"<PTZStatus/>", "expected <PTZChanelCap> but the body holds <PTZStatus>"},
  };
  for (const auto& [body, want] : cases) {
    Capabilities caps;
    std::string error;
    EXPECT_FALSE(parse_capabilities(body, caps, error)) << body;
    EXPECT_EQ(error, want) << body;
  }
}

TEST(IsapiParsers, DeviceInfoAndResponseStatusFailures) {
  ptzcov::drivers::DeviceInfo d;
  std::string error;
  EXPECT_FALSE(parse_device_info("<DeviceInfo><deviceName>x</deviceName></DeviceInfo>", d, error));
  EXPECT_EQ(error, "DeviceInfo has no <model>");
  // An un-namespaced body without manufacturer: the rest read, manufacturer empty.
  ASSERT_TRUE(parse_device_info("<DeviceInfo><model>M</model></DeviceInfo>", d, error));
  EXPECT_EQ(d.model, "M");
  EXPECT_EQ(d.manufacturer, "");
  ResponseStatus rs;
  EXPECT_FALSE(
      parse_response_status("<ResponseStatus><statusString>OK</statusString>"
                            "</ResponseStatus>",
                            rs, error));
  EXPECT_EQ(error, "ResponseStatus has no <statusCode>");
  EXPECT_FALSE(parse_response_status(
      "<ResponseStatus><statusCode>1.5</statusCode></ResponseStatus>", rs, error));
  EXPECT_EQ(error, "ResponseStatus/statusCode 1.500000 is not a status code");
  ASSERT_TRUE(parse_response_status(
      "<ResponseStatus><statusCode>1</statusCode><statusString>OK</statusString>"
      "<subStatusCode>ok</subStatusCode></ResponseStatus>",
      rs, error));
  EXPECT_TRUE(rs.ok());
  EXPECT_EQ(rs.describe(), "statusCode 1 (OK, ok)");
}

}  // namespace
