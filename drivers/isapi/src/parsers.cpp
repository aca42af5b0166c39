// ISAPI body parsing: tolerant of namespaces and extra elements, strict about the values used.
#include "ptzcov/isapi/parsers.hpp"

#include <charconv>
#include <cmath>
#include <vector>

namespace ptzcov::isapi {
using soap::Element;
using soap::kAnyNs;

namespace {

// Firmwares differ in the case of a few names (Min/min, AbsoluteHigh/absoluteHigh).
Element child_ci(const Element& e, std::string_view local) {
  if (!e) return {};
  for (const Element& c : e.children()) {
    if (soap::iequals(c.local_name(), local)) return c;
  }
  return {};
}

std::string name_of(const Element& e) {
  return e ? std::string(e.local_name()) : std::string("nothing");
}

bool expect_root(const Element& root, std::initializer_list<std::string_view> names,
                 std::string& error) {
  for (auto n : names) {
    if (root && soap::iequals(root.local_name(), n)) return true;
  }
  if (is_response_status(root)) {
    ResponseStatus rs;
    std::string why;
    error = parse_response_status(root, rs, why)
                ? "the camera answered " + rs.describe()
                : "the camera answered a ResponseStatus (" + why + ")";
    return false;
  }
  error =
      "expected <" + std::string(*names.begin()) + "> but the body holds <" + name_of(root) + ">";
  return false;
}

// A number child `local` of `parent`: error names parent/local when missing or not numeric.
std::optional<double> number_child(const Element& parent, std::string_view where,
                                   std::string_view local, std::string& error) {
  const Element c = child_ci(parent, local);
  if (!c) {
    error = std::string(where) + " has no <" + std::string(local) + ">";
    return std::nullopt;
  }
  const std::string t = c.trimmed_text();
  auto v = soap::finite_number(t);
  if (!v) {
    error = std::string(where) + "/" + std::string(local) + " is not a number: '" +
            t.substr(0, 40) + "'";
  }
  return v;
}

// <XRange><Min>a</Min><Max>b</Max></XRange> under `space`.
std::optional<drivers::Range> min_max(const Element& space, std::string_view space_name,
                                      std::string_view range_name, std::string& error) {
  const Element r = child_ci(space, range_name);
  const std::string where = std::string(space_name) + "/" + std::string(range_name);
  if (!r) {
    error = std::string(space_name) + " has no <" + std::string(range_name) + ">";
    return std::nullopt;
  }
  const auto lo = number_child(r, where, "Min", error);
  if (!lo) return std::nullopt;
  const auto hi = number_child(r, where, "Max", error);
  if (!hi) return std::nullopt;
  if (*lo > *hi) {
    error = where + " has Min " + std::to_string(*lo) + " above Max " + std::to_string(*hi);
    return std::nullopt;
  }
  return drivers::Range{*lo, *hi};
}

// <azimuth min="0" max="3600"/> or <azimuth opt="0,3600"/>.
std::optional<drivers::Range> attr_range(const Element& e, std::string_view where,
                                         std::string& error) {
  const auto lo = e.attr("min"), hi = e.attr("max");
  std::optional<double> a, b;
  if (lo && hi) {
    a = soap::finite_number(*lo);
    b = soap::finite_number(*hi);
  } else if (const auto opt = e.attr("opt")) {
    std::string_view rest = *opt;
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      const auto v = soap::finite_number(rest.substr(0, comma));
      if (!v) {
        a.reset();
        break;
      }
      a = a ? std::min(*a, *v) : *v;
      b = b ? std::max(*b, *v) : *v;
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
  } else {
    error = std::string(where) + " has neither min/max nor opt attributes";
    return std::nullopt;
  }
  if (!a || !b) {
    error = std::string(where) + " has a non-numeric range attribute";
    return std::nullopt;
  }
  if (*a > *b) {
    error = std::string(where) + " has min above max";
    return std::nullopt;
  }
  return drivers::Range{*a, *b};
}

// What came instead of XML (the same wording as http::describe_body, which lives with Beast).
std::string describe(std::string_view body) {
  if (soap::trim(body).empty()) return "an empty body";
  const auto head = body.substr(0, 200);
  for (const char* marker : {"<html", "<HTML", "<!DOCTYPE html", "<!DOCTYPE HTML"}) {
    if (head.find(marker) != std::string_view::npos) return "an HTML page";
  }
  return "a body of " + std::to_string(body.size()) + " bytes";
}

bool check_range(const std::optional<drivers::Range>& r, std::string_view where, double lo,
                 double hi, std::string& error) {
  if (!r) return true;
  if (r->min < lo || r->max > hi) {
    error = std::string(where) + " " + std::to_string(r->min) + ".." + std::to_string(r->max) +
            " is outside " + std::to_string(lo) + ".." + std::to_string(hi);
    return false;
  }
  return true;
}

}  // namespace

std::string ResponseStatus::describe() const {
  std::string s = "statusCode " + std::to_string(status_code);
  std::string detail = status_string;
  if (!sub_status_code.empty()) detail += (detail.empty() ? "" : ", ") + sub_status_code;
  if (!detail.empty()) s += " (" + detail + ")";
  return s;
}

soap::Document parse_xml(std::string_view body, std::string& error) {
  std::string why;
  soap::Document doc = soap::Document::parse(body, why, {kMaxBodyBytes});
  if (!doc) error = "not XML (" + describe(body) + "): " + why;
  return doc;
}

bool is_response_status(const Element& root) noexcept {
  return root && soap::iequals(root.local_name(), "ResponseStatus");
}

bool parse_response_status(const Element& root, ResponseStatus& out, std::string& error) {
  if (!is_response_status(root)) {
    error = "expected <ResponseStatus> but the body holds <" + name_of(root) + ">";
    return false;
  }
  ResponseStatus rs;
  const auto code = number_child(root, "ResponseStatus", "statusCode", error);
  if (!code) return false;
  if (*code != std::floor(*code) || *code < 0 || *code > 1000) {
    error = "ResponseStatus/statusCode " + std::to_string(*code) + " is not a status code";
    return false;
  }
  rs.status_code = static_cast<int>(*code);
  rs.request_url = child_ci(root, "requestURL").trimmed_text();
  rs.status_string = child_ci(root, "statusString").trimmed_text();
  rs.sub_status_code = child_ci(root, "subStatusCode").trimmed_text();
  out = std::move(rs);
  return true;
}

bool parse_device_info(const Element& root, drivers::DeviceInfo& out, std::string& error) {
  if (!expect_root(root, {"DeviceInfo"}, error)) return false;
  drivers::DeviceInfo d;
  d.model = child_ci(root, "model").trimmed_text();
  if (d.model.empty()) {
    error = "DeviceInfo has no <model>";
    return false;
  }
  d.manufacturer = child_ci(root, "manufacturer").trimmed_text();
  d.firmware = child_ci(root, "firmwareVersion").trimmed_text();
  if (const std::string date = child_ci(root, "firmwareReleasedDate").trimmed_text();
      !date.empty() && !d.firmware.empty()) {
    d.firmware += " " + date;
  }
  d.serial = child_ci(root, "serialNumber").trimmed_text();
  out = std::move(d);
  return true;
}

bool parse_capabilities(const Element& root, Capabilities& out, std::string& error) {
  if (!expect_root(root, {"PTZChanelCap", "PTZChannelCap"}, error)) return false;
  Capabilities caps;
  const Element pt = child_ci(root, "AbsolutePanTiltPositionSpace");
  const Element z = child_ci(root, "AbsoluteZoomPositionSpace");
  if (pt || z) {
    caps.source = "AbsolutePanTiltPositionSpace";
    if (pt) {
      caps.azimuth = min_max(pt, "AbsolutePanTiltPositionSpace", "XRange", error);
      if (!caps.azimuth) return false;
      caps.elevation = min_max(pt, "AbsolutePanTiltPositionSpace", "YRange", error);
      if (!caps.elevation) return false;
    }
    if (z) {
      // ZRange on most firmwares; XRange on a few (a 1-D space written like the 2-D one).
      const char* name = child_ci(z, "ZRange") ? "ZRange" : "XRange";
      caps.zoom = min_max(z, "AbsoluteZoomPositionSpace", name, error);
      if (!caps.zoom) return false;
    }
  } else if (const Element ah = child_ci(root, "AbsoluteHigh")) {
    caps.source = "AbsoluteHigh";
    const std::pair<const char*, std::optional<drivers::Range>*> axes[] = {
        {"azimuth", &caps.azimuth}, {"elevation", &caps.elevation}, {"absoluteZoom", &caps.zoom}};
    for (const auto& [name, slot] : axes) {
      if (const Element e = child_ci(ah, name)) {
        *slot = attr_range(e, std::string("AbsoluteHigh/") + name, error);
        if (!*slot) return false;
      }
    }
  }
  if (!check_range(caps.azimuth, "azimuth range", 0.0, kTenthsPerTurn, error) ||
      !check_range(caps.elevation, "elevation range", -kMaxElevation, kMaxElevation, error) ||
      !check_range(caps.zoom, "zoom range", 1.0, kMaxZoom, error)) {
    return false;
  }
  out = std::move(caps);
  return true;
}

bool parse_status(const Element& root, PtzStatus& out, std::string& error) {
  if (!expect_root(root, {"PTZStatus"}, error)) return false;
  const Element ah = child_ci(root, "AbsoluteHigh");
  PtzStatus st;
  if (!ah) {
    out = st;  // no position at all: the camera decides whether that is an error
    return true;
  }
  auto axis = [&](const char* name, std::optional<double>& slot, double lo, double hi) {
    if (!child_ci(ah, name)) return true;
    const auto v = number_child(ah, "PTZStatus/AbsoluteHigh", name, error);
    if (!v) return false;
    if (*v < lo || *v > hi) {
      error = std::string("PTZStatus/AbsoluteHigh/") + name + " " + std::to_string(*v) +
              " is outside " + std::to_string(lo) + ".." + std::to_string(hi);
      return false;
    }
    slot = v;
    return true;
  };
  if (!axis("azimuth", st.azimuth, 0.0, kTenthsPerTurn) ||
      !axis("elevation", st.elevation, -kMaxElevation, kMaxElevation) ||
      !axis("absoluteZoom", st.zoom, 1.0, kMaxZoom)) {
    return false;
  }
  if (st.azimuth && *st.azimuth >= kTenthsPerTurn) st.azimuth = 0.0;  // 3600 is 0
  out = st;
  return true;
}

namespace {

template <typename T, typename F>
bool from_body(std::string_view body, T& out, std::string& error, F parse) {
  const soap::Document doc = parse_xml(body, error);
  if (!doc) return false;
  return parse(doc.root(), out, error);
}

}  // namespace

bool parse_device_info(std::string_view body, drivers::DeviceInfo& out, std::string& error) {
  return from_body(body, out, error, [](const Element& r, drivers::DeviceInfo& o, std::string& e) {
    return parse_device_info(r, o, e);
  });
}
bool parse_capabilities(std::string_view body, Capabilities& out, std::string& error) {
  return from_body(body, out, error, [](const Element& r, Capabilities& o, std::string& e) {
    return parse_capabilities(r, o, e);
  });
}
bool parse_status(std::string_view body, PtzStatus& out, std::string& error) {
  return from_body(body, out, error, [](const Element& r, PtzStatus& o, std::string& e) {
    return parse_status(r, o, e);
  });
}
bool parse_response_status(std::string_view body, ResponseStatus& out, std::string& error) {
  return from_body(body, out, error, [](const Element& r, ResponseStatus& o, std::string& e) {
    return parse_response_status(r, o, e);
  });
}

}  // namespace ptzcov::isapi
