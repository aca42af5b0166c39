// The "fake" block of a ptzcovd camera entry, and the fake device it describes.
//
//   "driver": "fake",
//   "fake": {"speed": {"pan": 0.5, "tilt": 0.5, "zoom": 0.5},   native units per second, > 0
//            "initial": {"pan": 0, "tilt": -0.5, "zoom": 0},    native, inside the advertised range
//            "ranges": {"pan": [-1, 1], "tilt": [-1, 1], "zoom": [0, 1]},   advertised
//            "hang": "read"}   that operation never returns (connect, read, move, stop, snapshot)
//
// Every field is optional. Defaults: the ranges are the calibration's native ranges (so a
// camsim --print-config entry with "driver": "fake" advertises what that simulated camera
// does), [x, x] advertises no such axis; the initial pose is the middle of each range; pan and
// tilt turn at 90 degrees per second (through the calibration's native-per-degree), zoom crosses
// half its native range per second; no operation hangs. "hang" is there to test what a driver
// call that ignores its deadline does to a daemon (its watchdog), in a real process.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/fake/fake_camera.hpp"

namespace ptzcov::fake {

// What the configuration says; empty fields take the defaults.
struct Options {
  struct Axes {
    std::optional<double> pan, tilt, zoom;
    bool operator==(const Axes&) const = default;
  };
  struct Ranges {
    std::optional<std::array<double, 2>> pan, tilt, zoom;
    bool operator==(const Ranges&) const = default;
  };
  Axes speed;
  Axes initial;
  Ranges ranges;
  std::optional<Operation> hang;
  bool operator==(const Options&) const = default;
};

// Both throw fields::FieldError naming "<where>.<field>" and the reason.
Options options_from_json(const nlohmann::json& value, const std::string& where);
// The device for camera `id` with this calibration; checks what needs both (the initial pose
// against the ranges).
Setup resolve(const Options& options, const drivers::Calibration& calibration,
              const std::string& id, const std::string& where);

}  // namespace ptzcov::fake
