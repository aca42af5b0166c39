// ONVIF response parsing: tolerant of extra elements, strict about the values we use.
#include "ptzcov/onvif/parsers.hpp"

#include <charconv>
#include <cmath>

#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/wsse.hpp"

namespace ptzcov::onvif {
namespace ns = soap::ns;
using soap::Element;

namespace {

bool expect(const Element& r, std::string_view local, std::string& error) {
  if (r.local_name() == local) return true;
  error = "expected <" + std::string(local) + "> but the Body holds <" +
          std::string(r ? r.local_name() : "nothing") + ">";
  return false;
}

std::optional<int> int_child(const Element& e, std::string_view local) {
  const Element c = e.child(ns::kSchema, local);
  if (!c) return std::nullopt;
  const std::string t = c.trimmed_text();
  int v = 0;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

bool read_range(const Element& range, drivers::Range& out) {
  const auto lo = soap::finite_number(range.child(ns::kSchema, "Min").trimmed_text());
  const auto hi = soap::finite_number(range.child(ns::kSchema, "Max").trimmed_text());
  if (!lo || !hi || *lo > *hi) return false;
  out = {*lo, *hi};
  return true;
}

// Picks the space whose URI matches `preferred`, else the first one listed.
Element pick_space(const Element& spaces, std::string_view local, std::string_view preferred) {
  const auto all = spaces.children(ns::kSchema, local);
  for (const auto& s : all) {
    if (!preferred.empty() && s.child(ns::kSchema, "URI").trimmed_text() == preferred) return s;
  }
  return all.empty() ? Element() : all.front();
}

}  // namespace

bool parse_system_date_and_time(const Element& r, std::chrono::system_clock::time_point& utc,
                                std::string& error) {
  if (!expect(r, "GetSystemDateAndTimeResponse", error)) return false;
  const Element sdt = r.child(ns::kDevice, "SystemDateAndTime");
  const Element u = sdt.child(ns::kSchema, "UTCDateTime");
  if (!u) {
    error = "SystemDateAndTime has no UTCDateTime";
    return false;
  }
  const Element d = u.child(ns::kSchema, "Date");
  const Element t = u.child(ns::kSchema, "Time");
  const auto y = int_child(d, "Year"), mo = int_child(d, "Month"), day = int_child(d, "Day");
  const auto h = int_child(t, "Hour"), mi = int_child(t, "Minute"), s = int_child(t, "Second");
  if (!y || !mo || !day || !h || !mi || !s) {
    error = "UTCDateTime lacks a numeric Year/Month/Day/Hour/Minute/Second";
    return false;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02dZ", *y, *mo, *day, *h, *mi, *s);
  const auto parsed = soap::parse_utc(buf);
  if (!parsed) {
    error = std::string("UTCDateTime is not a valid date: ") + buf;
    return false;
  }
  utc = *parsed;
  return true;
}

bool parse_capabilities(const Element& r, ServiceAddresses& out, std::string& error) {
  if (!expect(r, "GetCapabilitiesResponse", error)) return false;
  const Element caps = r.child(ns::kDevice, "Capabilities");
  if (!caps) {
    error = "GetCapabilitiesResponse has no Capabilities";
    return false;
  }
  out.device = caps.child(ns::kSchema, "Device").child(ns::kSchema, "XAddr").trimmed_text();
  out.media = caps.child(ns::kSchema, "Media").child(ns::kSchema, "XAddr").trimmed_text();
  out.ptz = caps.child(ns::kSchema, "PTZ").child(ns::kSchema, "XAddr").trimmed_text();
  return true;
}

bool parse_services(const Element& r, ServiceAddresses& out, std::string& error) {
  if (!expect(r, "GetServicesResponse", error)) return false;
  for (const Element& s : r.children(ns::kDevice, "Service")) {
    const std::string n = s.child(ns::kDevice, "Namespace").trimmed_text();
    const std::string x = s.child(ns::kDevice, "XAddr").trimmed_text();
    if (x.empty()) continue;
    if (n == ns::kDevice) out.device = x;
    if (n == ns::kMedia) out.media = x;
    if (n == ns::kPtz) out.ptz = x;
  }
  return true;
}

bool parse_device_information(const Element& r, drivers::DeviceInfo& out, std::string& error) {
  if (!expect(r, "GetDeviceInformationResponse", error)) return false;
  out.manufacturer = r.child(ns::kDevice, "Manufacturer").trimmed_text();
  out.model = r.child(ns::kDevice, "Model").trimmed_text();
  out.firmware = r.child(ns::kDevice, "FirmwareVersion").trimmed_text();
  out.serial = r.child(ns::kDevice, "SerialNumber").trimmed_text();
  return true;
}

bool parse_profiles(const Element& r, std::vector<Profile>& out, std::string& error) {
  if (!expect(r, "GetProfilesResponse", error)) return false;
  out.clear();
  for (const Element& p : r.children(ns::kMedia, "Profiles")) {
    Profile prof;
    prof.token = p.attr("token").value_or("");
    if (prof.token.empty()) {
      error = "a Profiles element has no token attribute";
      return false;
    }
    prof.name = p.child(ns::kSchema, "Name").trimmed_text();
    if (const Element c = p.child(ns::kSchema, "PTZConfiguration")) {
      PtzConfigRef ref;
      ref.token = c.attr("token").value_or("");
      ref.node_token = c.child(ns::kSchema, "NodeToken").trimmed_text();
      Element pt = c.child(ns::kSchema, "DefaultAbsolutePantTiltPositionSpace");
      if (!pt) pt = c.child(ns::kSchema, "DefaultAbsolutePanTiltPositionSpace");
      ref.default_pan_tilt_space = pt.trimmed_text();
      ref.default_zoom_space =
          c.child(ns::kSchema, "DefaultAbsoluteZoomPositionSpace").trimmed_text();
      if (!ref.token.empty()) prof.ptz = std::move(ref);
    }
    out.push_back(std::move(prof));
  }
  return true;
}

bool parse_configuration_options(const Element& r, const PtzConfigRef& config,
                                 drivers::PtzRanges& out, std::string& error) {
  if (!expect(r, "GetConfigurationOptionsResponse", error)) return false;
  const Element spaces = r.child(ns::kPtz, "PTZConfigurationOptions").child(ns::kSchema, "Spaces");
  if (!spaces) {
    error = "PTZConfigurationOptions has no Spaces";
    return false;
  }
  out = {};
  if (const Element pt =
          pick_space(spaces, "AbsolutePanTiltPositionSpace", config.default_pan_tilt_space)) {
    out.pan_tilt_space = pt.child(ns::kSchema, "URI").trimmed_text();
    if (!read_range(pt.child(ns::kSchema, "XRange"), out.pan) ||
        !read_range(pt.child(ns::kSchema, "YRange"), out.tilt)) {
      error = "AbsolutePanTiltPositionSpace has a missing or inverted XRange/YRange";
      return false;
    }
  }
  if (const Element z =
          pick_space(spaces, "AbsoluteZoomPositionSpace", config.default_zoom_space)) {
    out.zoom_space = z.child(ns::kSchema, "URI").trimmed_text();
    if (!read_range(z.child(ns::kSchema, "XRange"), out.zoom)) {
      error = "AbsoluteZoomPositionSpace has a missing or inverted XRange";
      return false;
    }
  }
  return true;
}

bool parse_ptz_status(const Element& r, const drivers::PtzRanges& ranges, drivers::PtzReading& out,
                      std::string& error) {
  if (!expect(r, "GetStatusResponse", error)) return false;
  const Element st = r.child(ns::kPtz, "PTZStatus");
  if (!st) {
    error = "GetStatusResponse has no PTZStatus";
    return false;
  }
  // ONVIF makes Position and each of its axes optional; for an axis the camera has, a missing
  // value is an error (a pose made of defaults would be fed to the law as measured).
  const bool has_pan_tilt = ranges.pan.present() || ranges.tilt.present();
  const bool has_zoom = ranges.zoom.present();
  const Element pos = st.child(ns::kSchema, "Position");
  if (!pos && (has_pan_tilt || has_zoom)) {
    error = "PTZStatus has no Position";
    return false;
  }
  if (!pos.child(ns::kSchema, "PanTilt") && has_pan_tilt) {
    error = "Position has no PanTilt, but the camera advertises pan/tilt";
    return false;
  }
  if (!pos.child(ns::kSchema, "Zoom") && has_zoom) {
    error = "Position has no Zoom, but the camera advertises zoom";
    return false;
  }
  if (const Element pt = pos.child(ns::kSchema, "PanTilt")) {
    const auto x = soap::finite_number(pt.attr("x").value_or(""));
    const auto y = soap::finite_number(pt.attr("y").value_or(""));
    if (!x || !y) {
      error = "Position/PanTilt lacks numeric x and y";
      return false;
    }
    out.pose.pan = *x;
    out.pose.tilt = *y;
  }
  if (const Element z = pos.child(ns::kSchema, "Zoom")) {
    const auto x = soap::finite_number(z.attr("x").value_or(""));
    if (!x) {
      error = "Position/Zoom lacks a numeric x";
      return false;
    }
    out.pose.zoom = *x;
  }
  out.moving = false;
  const Element ms = st.child(ns::kSchema, "MoveStatus");
  auto is_moving = [](const Element& e) { return soap::iequals(e.trimmed_text(), "MOVING"); };
  const auto axes = ms.children();
  if (axes.empty()) {
    out.moving = is_moving(ms);  // pre-2.0 firmware: a bare value
  } else {
    for (const Element& a : axes) out.moving = out.moving || is_moving(a);
  }
  return true;
}

bool parse_snapshot_uri(const Element& r, std::string& uri, std::string& error) {
  if (!expect(r, "GetSnapshotUriResponse", error)) return false;
  uri = r.child(ns::kMedia, "MediaUri").child(ns::kSchema, "Uri").trimmed_text();
  if (uri.empty()) {
    error = "GetSnapshotUriResponse has no MediaUri/Uri";
    return false;
  }
  return true;
}

const Profile* pick_profile(const std::vector<Profile>& profiles, const std::string& wanted) {
  for (const auto& p : profiles) {
    if (wanted.empty() ? p.ptz.has_value() : p.token == wanted) return &p;
  }
  return nullptr;
}

}  // namespace ptzcov::onvif
