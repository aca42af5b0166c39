// VAPIX response parsers: param.cgi key=value lists, ptz.cgi position bodies and error bodies
// (pure functions, no I/O; every failure is one line naming the key or line).
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::vapix {

// Bounds: a 12-camera encoder's root.PTZ listing is ~30 KB, a position body under 200 bytes.
inline constexpr std::size_t kMaxParamBody = 1u << 20;
inline constexpr std::size_t kMaxPositionBody = 16u << 10;
inline constexpr std::size_t kMaxLines = 20000;

// VAPIX zoom is an integer 1 (wide) .. 9999 (tele) on every unit.
inline constexpr double kZoomMin = 1.0;
inline constexpr double kZoomMax = 9999.0;

// "Error: ..." or "# Error: ..." as the first non-blank line: VAPIX reports failures with HTTP
// 200 and such a body. The message without the prefix, or nullopt for any other body.
std::optional<std::string> error_body(std::string_view body);

// key=value lines, LF or CRLF, trailing blanks trimmed, blank lines skipped; a key must be
// non-empty, free of blanks and given once. `root_prefix` (e.g. "root.") is required of every key
// when non-empty. False with "line N: reason" or "<key>: reason".
bool parse_key_values(std::string_view body, std::size_t max_body, std::string_view root_prefix,
                      std::map<std::string, std::string>& out, std::string& error);

// What connect() needs from param.cgi?action=list&group=root.Brand,root.Properties,root.PTZ.
struct PtzParams {
  drivers::DeviceInfo device;  // manufacturer root.Brand.Brand, model ProdNbr (else
                               // ProdFullName), firmware Properties.Firmware.Version, serial
                               // Properties.System.SerialNumber; empty when not listed
  std::string full_name;       // root.Brand.ProdFullName
  bool absolute_pan = false;   // root.PTZ.Support.S<n>.AbsolutePan (missing = false)
  bool absolute_tilt = false;
  bool absolute_zoom = false;
  // In the device's units (degrees; zoom 1..9999); Range{} (not present) where the axis is not
  // absolutely movable.
  drivers::Range pan, tilt, zoom;
  // root.PTZ.Limit.L<n>.MaxFieldAngle / MinFieldAngle, in degrees (the unit lists tenths of a
  // degree: the Q1798-LE's 731 / 210 are its datasheet's 73.1 / 21.0 degrees horizontal).
  std::optional<double> field_angle_wide_deg;  // MaxFieldAngle, at zoom min
  std::optional<double> field_angle_tele_deg;  // MinFieldAngle, at zoom max
};

// `camera` is VAPIX's 1-based camera= index (Limit.L<camera>, Support.S<camera>). An axis with
// Absolute*=true needs numeric, finite Min/Max limits with Min < Max (zoom within 1..9999).
bool parse_ptz_params(std::string_view body, int camera, PtzParams& out, std::string& error);

// ptz.cgi?query=position: pan=, tilt=, zoom= (others such as iris= are ignored). Each key given
// must be a finite number; at least one of the three must be given.
struct Position {
  std::optional<double> pan, tilt, zoom;
};
bool parse_position(std::string_view body, Position& out, std::string& error);

// The position's axes that `ranges` presents must be given and inside the range (with a margin of
// 1e-6 of its span for rounding); the others are ignored. Fills `pose` (absent axes 0).
bool position_in_ranges(const Position& position, const drivers::PtzRanges& ranges,
                        drivers::NativePose& pose, std::string& error);

}  // namespace ptzcov::vapix
