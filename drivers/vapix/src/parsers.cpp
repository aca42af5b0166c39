// VAPIX body parsers: key=value lines into maps, then the few keys the driver uses, checked.
#include "ptzcov/vapix/parsers.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

#include "ptzcov/soap/xml.hpp"

namespace ptzcov::vapix {

namespace {

constexpr std::string_view kBlank = " \t\r\f\v";

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(kBlank);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(kBlank);
  return s.substr(b, e - b + 1);
}

// What an unexpected line looks like, quoted and bounded, for error messages.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  if (s.size() > 40) out += "...";
  return out + "\"";
}

bool is_html(std::string_view body) {
  const auto head = trim(body.substr(0, 200));
  return head.rfind("<", 0) == 0;
}

// "<key>: reason" for a numeric key; nullopt value when the key is missing.
bool number(const std::map<std::string, std::string>& kv, const std::string& key,
            std::optional<double>& out, std::string& error) {
  out.reset();
  const auto it = kv.find(key);
  if (it == kv.end()) return true;
  out = soap::finite_number(it->second);
  if (!out) error = key + ": " + quote(it->second) + " is not a finite number";
  return out.has_value();
}

bool boolean(const std::map<std::string, std::string>& kv, const std::string& key, bool& out,
             std::string& error) {
  out = false;
  const auto it = kv.find(key);
  if (it == kv.end()) return true;
  if (it->second == "true" || it->second == "yes") {
    out = true;
  } else if (it->second != "false" && it->second != "no") {
    error = key + ": " + quote(it->second) + " is not true or false";
    return false;
  }
  return true;
}

std::string value(const std::map<std::string, std::string>& kv, const std::string& key) {
  const auto it = kv.find(key);
  return it == kv.end() ? std::string() : it->second;
}

// An absolutely movable axis's limits: both present, numeric, Min < Max, inside [lo, hi].
bool axis_limits(const std::map<std::string, std::string>& kv, const std::string& limit,
                 const std::string& support, const char* axis, double lo, double hi,
                 drivers::Range& out, std::string& error) {
  const std::string min_key = limit + "Min" + axis, max_key = limit + "Max" + axis;
  std::optional<double> mn, mx;
  if (!number(kv, min_key, mn, error) || !number(kv, max_key, mx, error)) return false;
  for (const auto* k : {&min_key, &max_key}) {
    if (!(k == &min_key ? mn : mx)) {
      error = *k + ": missing, but " + support + "Absolute" + axis + "=true";
      return false;
    }
  }
  if (!(*mn < *mx)) {
    error = min_key + ": " + value(kv, min_key) + " is not below " + max_key + " (" +
            value(kv, max_key) + ")";
    return false;
  }
  if (*mn < lo || *mx > hi) {
    error = (*mn < lo ? min_key : max_key) + ": outside " + std::to_string(lo) + " .. " +
            std::to_string(hi);
    return false;
  }
  out = {*mn, *mx};
  return true;
}

}  // namespace

std::optional<std::string> error_body(std::string_view body) {
  std::size_t pos = 0;
  while (pos < body.size()) {
    const auto nl = body.find('\n', pos);
    const auto line = trim(body.substr(pos, nl == std::string_view::npos ? nl : nl - pos));
    pos = nl == std::string_view::npos ? body.size() : nl + 1;
    if (line.empty()) continue;
    std::string_view rest = line;
    if (rest.rfind("#", 0) == 0) rest = trim(rest.substr(1));
    if (rest.size() >= 6 && (rest.substr(0, 6) == "Error:" || rest.substr(0, 6) == "error:")) {
      auto msg = std::string(trim(rest.substr(6)));
      if (msg.size() > 200) msg = msg.substr(0, 200) + "...";
      return msg.empty() ? std::string("(no message)") : msg;
    }
    return std::nullopt;
  }
  return std::nullopt;
}

bool parse_key_values(std::string_view body, std::size_t max_body, std::string_view root_prefix,
                      std::map<std::string, std::string>& out, std::string& error) {
  out.clear();
  if (body.size() > max_body) {
    error = "body of " + std::to_string(body.size()) + " bytes is over the " +
            std::to_string(max_body) + "-byte limit";
    return false;
  }
  if (auto e = error_body(body)) {
    error = "the camera answered with an error: " + *e;
    return false;
  }
  if (is_html(body)) {
    error = "an HTML page, not key=value lines";
    return false;
  }
  std::size_t pos = 0, line_no = 0;
  while (pos < body.size()) {
    const auto nl = body.find('\n', pos);
    const auto raw = body.substr(pos, nl == std::string_view::npos ? nl : nl - pos);
    pos = nl == std::string_view::npos ? body.size() : nl + 1;
    ++line_no;
    if (line_no > kMaxLines) {
      error = "more than " + std::to_string(kMaxLines) + " lines";
      return false;
    }
    const auto line = trim(raw);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    const auto key = eq == std::string_view::npos ? line : trim(line.substr(0, eq));
    const std::string where = "line " + std::to_string(line_no);
    if (eq == std::string_view::npos || key.empty()) {
      error = where + ": " + quote(line) + " is not key=value";
      return false;
    }
    if (key.find_first_of(kBlank) != std::string_view::npos ||
        key.find('\0') != std::string_view::npos) {
      error = where + ": key " + quote(key) + " contains blanks";
      return false;
    }
    if (!root_prefix.empty() && key.rfind(root_prefix, 0) != 0) {
      error = where + ": key " + quote(key) + " does not start with " + std::string(root_prefix);
      return false;
    }
    auto [it, inserted] = out.emplace(std::string(key), std::string(trim(line.substr(eq + 1))));
    if (!inserted) {
      error = it->first + ": given twice";
      return false;
    }
  }
  if (out.empty()) {
    error = "an empty body (no key=value lines)";
    return false;
  }
  return true;
}

bool parse_ptz_params(std::string_view body, int camera, PtzParams& out, std::string& error) {
  out = {};
  std::map<std::string, std::string> kv;
  if (!parse_key_values(body, kMaxParamBody, "root.", kv, error)) return false;
  out.device.manufacturer = value(kv, "root.Brand.Brand");
  out.full_name = value(kv, "root.Brand.ProdFullName");
  out.device.model = value(kv, "root.Brand.ProdNbr");
  if (out.device.model.empty()) out.device.model = out.full_name;
  out.device.firmware = value(kv, "root.Properties.Firmware.Version");
  out.device.serial = value(kv, "root.Properties.System.SerialNumber");

  const std::string n = std::to_string(camera);
  const std::string support = "root.PTZ.Support.S" + n + ".";
  const std::string limit = "root.PTZ.Limit.L" + n + ".";
  if (!boolean(kv, support + "AbsolutePan", out.absolute_pan, error) ||
      !boolean(kv, support + "AbsoluteTilt", out.absolute_tilt, error) ||
      !boolean(kv, support + "AbsoluteZoom", out.absolute_zoom, error))
    return false;
  // Pan and tilt limits are degrees; +-360 leaves room for units that list a full turn each way.
  if (out.absolute_pan && !axis_limits(kv, limit, support, "Pan", -360.0, 360.0, out.pan, error))
    return false;
  if (out.absolute_tilt && !axis_limits(kv, limit, support, "Tilt", -360.0, 360.0, out.tilt, error))
    return false;
  if (out.absolute_zoom &&
      !axis_limits(kv, limit, support, "Zoom", kZoomMin, kZoomMax, out.zoom, error))
    return false;

  std::optional<double> wide, tele;
  if (!number(kv, limit + "MaxFieldAngle", wide, error) ||
      !number(kv, limit + "MinFieldAngle", tele, error))
    return false;
  if (wide && tele) {
    if (!(*tele > 0.0) || !(*wide >= *tele) || !(*wide < 3600.0)) {
      error = limit + "MinFieldAngle: " + value(kv, limit + "MinFieldAngle") + " and " + limit +
              "MaxFieldAngle: " + value(kv, limit + "MaxFieldAngle") +
              " are not 0 < min <= max < 3600 (tenths of a degree)";
      return false;
    }
    out.field_angle_wide_deg = *wide / 10.0;
    out.field_angle_tele_deg = *tele / 10.0;
  }
  return true;
}

bool parse_position(std::string_view body, Position& out, std::string& error) {
  out = {};
  std::map<std::string, std::string> kv;
  if (!parse_key_values(body, kMaxPositionBody, "", kv, error)) return false;
  if (!number(kv, "pan", out.pan, error) || !number(kv, "tilt", out.tilt, error) ||
      !number(kv, "zoom", out.zoom, error))
    return false;
  if (!out.pan && !out.tilt && !out.zoom) {
    error = "no pan, tilt or zoom key among " + std::to_string(kv.size()) + " keys";
    return false;
  }
  return true;
}

bool position_in_ranges(const Position& p, const drivers::PtzRanges& ranges,
                        drivers::NativePose& pose, std::string& error) {
  pose = {};
  struct Axis {
    const char* name;
    const std::optional<double>& value;
    const drivers::Range& range;
    double& into;
  };
  for (const Axis& a :
       {Axis{"pan", p.pan, ranges.pan, pose.pan}, Axis{"tilt", p.tilt, ranges.tilt, pose.tilt},
        Axis{"zoom", p.zoom, ranges.zoom, pose.zoom}}) {
    if (!a.range.present()) continue;
    if (!a.value) {
      error = std::string(a.name) + ": missing from the position";
      return false;
    }
    const double margin = 1e-6 * (a.range.max - a.range.min);
    if (*a.value < a.range.min - margin || *a.value > a.range.max + margin) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s: %g is outside the advertised %g .. %g", a.name, *a.value,
                    a.range.min, a.range.max);
      error = buf;
      return false;
    }
    a.into = *a.value;
  }
  return true;
}

}  // namespace ptzcov::vapix
