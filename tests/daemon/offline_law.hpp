// What a live loop's iterations must agree with: the offline discrete law run from the same first
// measured poses with the same limits, to 1e-6 in H and 0.05 degree in every direction.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/daemon/control_loop.hpp"
#include "ptzcov/drivers/camera_model.hpp"

namespace ptzcov::test {

inline void expect_offline_law_agrees(const daemon::ControlLoop& loop,
                                      const std::vector<daemon::IterationReport>& reports) {
  std::vector<coverage::Camera> cams;
  for (std::size_t i = 0; i < loop.config().cameras.size(); ++i) {
    const auto& cal = loop.config().cameras[i].calibration;
    coverage::Camera c;
    c.position = cal.position;
    c.direction = reports.front().cameras[i].direction;
    c.half_angle = reports.front().cameras[i].half_angle;
    c.params = loop.config().cameras[i].params;
    c.limits = drivers::limits_of(cal);
    cams.push_back(c);
  }
  coverage::Engine engine;
  const auto offline = coverage::simulate(engine, loop.site(), loop.config().model, cams,
                                          {.iterations = static_cast<int>(reports.size()) - 1});
  EXPECT_NEAR(offline.back().H, reports.back().H, 1e-6 * reports.back().H);
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const double angle = std::acos(std::min(
        1.0, offline.back().cameras[i].direction.dot(reports.back().cameras[i].direction)));
    EXPECT_LT(angle * 180 / std::numbers::pi, 0.05) << loop.config().cameras[i].id;
  }
}

}  // namespace ptzcov::test
