// The VAPIX parsers on every recorded body in fixtures/ (SOURCES.md) and on broken ones.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ptzcov/vapix/parsers.hpp"

namespace {

using namespace ptzcov::vapix;

std::string fixture(const std::string& name) {
  std::ifstream in(PTZCOV_SOURCE_DIR "/tests/vapix/fixtures/" + name, std::ios::binary);
  EXPECT_TRUE(in) << name;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A param.cgi answer for group=root.Brand,root.Properties,root.PTZ: the groups' bodies joined.
std::string listing(const std::string& ptz) {
  return fixture("brand_m1065.txt") + "\n" + fixture("properties_m1065.txt") + "\n" + fixture(ptz);
}

TEST(VapixParams, DomeWithFieldAngles) {
  PtzParams p;
  std::string error;
  ASSERT_TRUE(parse_ptz_params(listing("ptz_dome_fieldangles.txt"), 1, p, error)) << error;
  EXPECT_EQ(p.device.manufacturer, "AXIS");
  EXPECT_EQ(p.device.model, "M1065-LW");
  EXPECT_EQ(p.full_name, "AXIS M1065-LW Network Camera");
  EXPECT_EQ(p.device.firmware, "9.10.1");
  EXPECT_EQ(p.device.serial, "ACCC12345678");
  EXPECT_TRUE(p.absolute_pan && p.absolute_tilt && p.absolute_zoom);
  EXPECT_EQ(p.pan.min, -170);
  EXPECT_EQ(p.pan.max, 170);
  EXPECT_EQ(p.tilt.min, -20);
  EXPECT_EQ(p.tilt.max, 90);
  EXPECT_EQ(p.zoom.min, 1);
  EXPECT_EQ(p.zoom.max, 9999);
  ASSERT_TRUE(p.field_angle_wide_deg && p.field_angle_tele_deg);
  EXPECT_DOUBLE_EQ(*p.field_angle_wide_deg, 62.3);
  EXPECT_DOUBLE_EQ(*p.field_angle_tele_deg, 2.2);
}

TEST(VapixParams, M1054FullTurnTiltNoFieldAngles) {
  PtzParams p;
  std::string error;
  ASSERT_TRUE(parse_ptz_params(fixture("ptz_m1054_fw5.51.txt"), 1, p, error)) << error;
  EXPECT_EQ(p.pan.min, -180);
  EXPECT_EQ(p.pan.max, 180);
  EXPECT_EQ(p.tilt.min, -180);
  EXPECT_EQ(p.tilt.max, 180);
  EXPECT_EQ(p.zoom.max, 9999);
  EXPECT_FALSE(p.field_angle_wide_deg);
  // Only root.PTZ was listed: no identity, which is not an error.
  EXPECT_EQ(p.device.model, "");
  EXPECT_EQ(p.device.firmware, "");
}

TEST(VapixParams, Q1798ZoomOnly) {
  PtzParams p;
  std::string error;
  ASSERT_TRUE(parse_ptz_params(fixture("ptz_q1798_fw11.9.txt"), 1, p, error)) << error;
  EXPECT_FALSE(p.absolute_pan);
  EXPECT_FALSE(p.absolute_tilt);
  EXPECT_TRUE(p.absolute_zoom);
  EXPECT_FALSE(p.pan.present());
  EXPECT_FALSE(p.tilt.present());
  EXPECT_EQ(p.zoom.min, 1);
  EXPECT_EQ(p.zoom.max, 9999);
  EXPECT_DOUBLE_EQ(*p.field_angle_wide_deg, 73.1);
  EXPECT_DOUBLE_EQ(*p.field_angle_tele_deg, 21.0);
}

TEST(VapixParams, Q1921ThermalHasNoPtz) {
  PtzParams p;
  std::string error;
  ASSERT_TRUE(parse_ptz_params(fixture("ptz_q1921_fw5.51.txt"), 1, p, error)) << error;
  EXPECT_FALSE(p.pan.present() || p.tilt.present() || p.zoom.present());
}

TEST(VapixParams, OtherCameraIndexHasNoSupport) {
  PtzParams p;
  std::string error;
  ASSERT_TRUE(parse_ptz_params(fixture("ptz_m1054_fw5.51.txt"), 2, p, error)) << error;
  EXPECT_FALSE(p.pan.present() || p.tilt.present() || p.zoom.present());
}

TEST(VapixParams, CrlfAndTrailingBlanks) {
  std::string body = fixture("ptz_m1054_fw5.51.txt");
  std::string crlf;
  for (char c : body) crlf += c == '\n' ? std::string(" \t\r\n") : std::string(1, c);
  PtzParams p;
  std::string error;
  ASSERT_TRUE(parse_ptz_params(crlf, 1, p, error)) << error;
  EXPECT_EQ(p.pan.max, 180);
  EXPECT_EQ(p.zoom.min, 1);
}

// Replaces the line starting with `key=` (which must exist) by `line` (dropped when empty).
std::string edit(std::string body, const std::string& key, const std::string& line) {
  const auto at = body.find(key + "=");
  EXPECT_NE(at, std::string::npos) << key;
  const auto end = body.find('\n', at);
  body.replace(at, end - at + (line.empty() ? 1 : 0), line);
  return body;
}

struct BadParam {
  const char* key;
  const char* line;
  const char* expected;  // substring of the error
};

TEST(VapixParams, BadValuesNameTheKey) {
  const std::string base = fixture("ptz_m1054_fw5.51.txt");
  const BadParam cases[] = {
      {"root.PTZ.Limit.L1.MinPan", "", "root.PTZ.Limit.L1.MinPan: missing"},
      {"root.PTZ.Limit.L1.MaxZoom", "", "root.PTZ.Limit.L1.MaxZoom: missing"},
      {"root.PTZ.Limit.L1.MaxPan", "root.PTZ.Limit.L1.MaxPan=abc",
       "root.PTZ.Limit.L1.MaxPan: \"abc\" is not a finite number"},
      {"root.PTZ.Limit.L1.MaxPan", "root.PTZ.Limit.L1.MaxPan=nan",
       "root.PTZ.Limit.L1.MaxPan: \"nan\" is not a finite number"},
      {"root.PTZ.Limit.L1.MinTilt", "root.PTZ.Limit.L1.MinTilt=-inf",
       "root.PTZ.Limit.L1.MinTilt: \"-inf\" is not a finite number"},
      {"root.PTZ.Limit.L1.MaxPan", "root.PTZ.Limit.L1.MaxPan=-180",
       "root.PTZ.Limit.L1.MinPan: -180 is not below root.PTZ.Limit.L1.MaxPan"},
      {"root.PTZ.Limit.L1.MaxZoom", "root.PTZ.Limit.L1.MaxZoom=20000",
       "root.PTZ.Limit.L1.MaxZoom: outside"},
      {"root.PTZ.Limit.L1.MaxPan", "root.PTZ.Limit.L1.MaxPan=1e9",
       "root.PTZ.Limit.L1.MaxPan: outside"},
      {"root.PTZ.Support.S1.AbsoluteTilt", "root.PTZ.Support.S1.AbsoluteTilt=maybe",
       "root.PTZ.Support.S1.AbsoluteTilt: \"maybe\" is not true or false"},
      {"root.PTZ.Limit.L1.MinPan", "root.PTZ.Limit.L1.MinPan",
       "line 7: \"root.PTZ.Limit.L1.MinPan\" is not key=value"},
      {"root.PTZ.Limit.L1.MinPan", "PTZ.Limit.L1.MinPan=-180", "does not start with root."},
      {"root.PTZ.Limit.L1.MinPan", "root.PTZ.Limit.L1.MaxPan=180",
       "root.PTZ.Limit.L1.MaxPan: given twice"},
      {"root.PTZ.Limit.L1.MinPan", "root.PTZ.Limit L1.MinPan=-180", "contains blanks"},
  };
  for (const auto& c : cases) {
    PtzParams p;
    std::string error;
    EXPECT_FALSE(parse_ptz_params(edit(base, c.key, c.line), 1, p, error)) << c.line;
    EXPECT_NE(error.find(c.expected), std::string::npos) << "got: " << error;
  }
}

TEST(VapixParams, BadFieldAngles) {
  const std::string base = fixture("ptz_q1798_fw11.9.txt");
  PtzParams p;
  std::string error;
  EXPECT_FALSE(parse_ptz_params(
      edit(base, "root.PTZ.Limit.L1.MinFieldAngle", "root.PTZ.Limit.L1.MinFieldAngle=900"), 1, p,
      error));
  EXPECT_NE(error.find("MinFieldAngle: 900"), std::string::npos) << error;
  EXPECT_FALSE(parse_ptz_params(
      edit(base, "root.PTZ.Limit.L1.MaxFieldAngle", "root.PTZ.Limit.L1.MaxFieldAngle=x"), 1, p,
      error));
  EXPECT_NE(error.find("root.PTZ.Limit.L1.MaxFieldAngle: \"x\""), std::string::npos) << error;
  // Only one of the two: no field angles, no error.
  ASSERT_TRUE(parse_ptz_params(edit(base, "root.PTZ.Limit.L1.MinFieldAngle", ""), 1, p, error))
      << error;
  EXPECT_FALSE(p.field_angle_wide_deg);
}

TEST(VapixParams, NotAListing) {
  PtzParams p;
  std::string error;
  EXPECT_FALSE(parse_ptz_params("<!DOCTYPE html><html><body>Login</body></html>", 1, p, error));
  EXPECT_EQ(error, "an HTML page, not key=value lines");
  EXPECT_FALSE(parse_ptz_params("", 1, p, error));
  EXPECT_EQ(error, "an empty body (no key=value lines)");
  EXPECT_FALSE(parse_ptz_params(" \r\n\r\n", 1, p, error));
  EXPECT_EQ(error, "an empty body (no key=value lines)");
  EXPECT_FALSE(
      parse_ptz_params("# Error: Error -1 getting param in group 'root.PTZ'\n", 1, p, error));
  EXPECT_EQ(error, "the camera answered with an error: Error -1 getting param in group 'root.PTZ'");
  // Truncated mid-listing: the last line has no '='.
  const std::string full = fixture("ptz_m1054_fw5.51.txt");
  const std::string cut = full.substr(0, full.find("root.PTZ.Limit.L1.MaxTilt") + 12);
  EXPECT_FALSE(parse_ptz_params(cut, 1, p, error));
  EXPECT_NE(error.find("line 10: \"root.PTZ.Lim\" is not key=value"), std::string::npos) << error;
  // Truncated after "MinPan=" (before the Support lines): nothing is advertised as absolute, so
  // nothing is present and the driver's connect() refuses the camera (kUnsupported).
  const std::string cut2 = full.substr(0, full.find("MinPan=") + 7);
  ASSERT_TRUE(parse_ptz_params(cut2, 1, p, error)) << error;
  EXPECT_FALSE(p.pan.present() || p.tilt.present() || p.zoom.present());
  // The same cut with Support first: the empty value is named.
  const std::string support = "root.PTZ.Support.S1.AbsolutePan=true\n";
  EXPECT_FALSE(parse_ptz_params(support + cut2, 1, p, error));
  EXPECT_EQ(error, "root.PTZ.Limit.L1.MinPan: \"\" is not a finite number");
}

TEST(VapixParams, Enormous) {
  std::string body = fixture("ptz_m1054_fw5.51.txt");
  body.reserve(kMaxParamBody + 100);
  while (body.size() <= kMaxParamBody) body += "root.PTZ.Pad=" + std::string(1000, 'x') + "\n";
  PtzParams p;
  std::string error;
  EXPECT_FALSE(parse_ptz_params(body, 1, p, error));
  EXPECT_NE(error.find("over the 1048576-byte limit"), std::string::npos) << error;
  std::string lines;
  for (std::size_t i = 0; i <= kMaxLines; ++i) lines += "root.a" + std::to_string(i) + "=1\n";
  EXPECT_FALSE(parse_ptz_params(lines, 1, p, error));
  EXPECT_EQ(error, "more than 20000 lines");
}

TEST(VapixPosition, RecordedBody) {
  Position p;
  std::string error;
  ASSERT_TRUE(parse_position(fixture("query_position.txt"), p, error)) << error;
  EXPECT_DOUBLE_EQ(*p.pan, 51.2891);
  EXPECT_DOUBLE_EQ(*p.tilt, 46.1914);
  EXPECT_DOUBLE_EQ(*p.zoom, 1);
  // Inside the recorded limits of the same unit (query=limits).
  std::map<std::string, std::string> limits;
  ASSERT_TRUE(parse_key_values(fixture("query_limits.txt"), kMaxPositionBody, "", limits, error));
  EXPECT_EQ(limits.at("MinTilt"), "-20");
  EXPECT_EQ(limits.at("MaxFieldAngle"), "623");
  ptzcov::drivers::PtzRanges r;
  r.pan = {std::stod(limits.at("MinPan")), std::stod(limits.at("MaxPan"))};
  r.tilt = {std::stod(limits.at("MinTilt")), std::stod(limits.at("MaxTilt"))};
  r.zoom = {std::stod(limits.at("MinZoom")), std::stod(limits.at("MaxZoom"))};
  ptzcov::drivers::NativePose pose;
  ASSERT_TRUE(position_in_ranges(p, r, pose, error)) << error;
  EXPECT_DOUBLE_EQ(pose.pan, 51.2891);
  EXPECT_DOUBLE_EQ(pose.tilt, 46.1914);
  EXPECT_DOUBLE_EQ(pose.zoom, 1);
}

TEST(VapixPosition, ZoomOnlyAndCrlf) {
  Position p;
  std::string error;
  ASSERT_TRUE(parse_position("zoom=2500 \r\nfocus=8265\r\n", p, error)) << error;
  EXPECT_FALSE(p.pan);
  EXPECT_EQ(*p.zoom, 2500);
  ptzcov::drivers::PtzRanges r;
  r.zoom = {1, 9999};
  ptzcov::drivers::NativePose pose;
  ASSERT_TRUE(position_in_ranges(p, r, pose, error)) << error;
  EXPECT_EQ(pose.zoom, 2500);
  r.pan = {-180, 180};
  EXPECT_FALSE(position_in_ranges(p, r, pose, error));
  EXPECT_EQ(error, "pan: missing from the position");
}

TEST(VapixPosition, Bad) {
  Position p;
  std::string error;
  EXPECT_FALSE(parse_position("pan=12.5\ntilt=abc\nzoom=1\n", p, error));
  EXPECT_EQ(error, "tilt: \"abc\" is not a finite number");
  EXPECT_FALSE(parse_position("pan=inf\n", p, error));
  EXPECT_EQ(error, "pan: \"inf\" is not a finite number");
  EXPECT_FALSE(parse_position("pan=NaN\n", p, error));
  EXPECT_EQ(error, "pan: \"NaN\" is not a finite number");
  EXPECT_FALSE(parse_position("iris=6427\nfocus=8265\n", p, error));
  EXPECT_EQ(error, "no pan, tilt or zoom key among 2 keys");
  EXPECT_FALSE(parse_position("Error: ptz driver not loaded\n", p, error));
  EXPECT_EQ(error, "the camera answered with an error: ptz driver not loaded");
  EXPECT_FALSE(parse_position("<html><head><title>401</title></head></html>", p, error));
  EXPECT_EQ(error, "an HTML page, not key=value lines");
  EXPECT_FALSE(parse_position("pan=51.2891\ntilt=", p, error));
  EXPECT_EQ(error, "tilt: \"\" is not a finite number");
  EXPECT_FALSE(parse_position("pan=51.2891\ntil", p, error));
  EXPECT_EQ(error, "line 2: \"til\" is not key=value");
  EXPECT_FALSE(parse_position(std::string(kMaxPositionBody + 1, 'a'), p, error));
  EXPECT_NE(error.find("over the 16384-byte limit"), std::string::npos);
  ASSERT_TRUE(parse_position("pan=190\ntilt=0\nzoom=1\n", p, error));
  ptzcov::drivers::PtzRanges r;
  r.pan = {-170, 170};
  r.tilt = {-20, 90};
  r.zoom = {1, 9999};
  ptzcov::drivers::NativePose pose;
  EXPECT_FALSE(position_in_ranges(p, r, pose, error));
  EXPECT_EQ(error, "pan: 190 is outside the advertised -170 .. 170");
}

TEST(VapixErrorBody, Forms) {
  EXPECT_EQ(error_body("Error: pan out of range\n").value_or("-"), "pan out of range");
  EXPECT_EQ(error_body("\r\n# Error: Error -1 getting param in group 'root.X'\r\n").value_or("-"),
            "Error -1 getting param in group 'root.X'");
  EXPECT_EQ(error_body("#Error:").value_or("-"), "(no message)");
  EXPECT_FALSE(error_body("pan=1\nError: later lines do not count\n"));
  EXPECT_FALSE(error_body(""));
  EXPECT_FALSE(error_body("root.Brand.Brand=AXIS"));
  EXPECT_EQ(error_body("Error: " + std::string(500, 'x'))->size(), 203u);
}

}  // namespace
