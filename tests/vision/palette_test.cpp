// One colour per camera everywhere: annotated snapshots (vision), the coverage picture (render)
// and the dashboard (web/view.js's PALETTE) agree.
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ptzcov/render/render.hpp"
#include "ptzcov/vision/annotate.hpp"

namespace {

using ptzcov::vision::camera_colour;
using ptzcov::vision::kCameraColours;
using ptzcov::vision::Rgb;

TEST(CameraPalette, VisionAndRenderGiveEachCameraTheSameColour) {
  for (std::size_t i = 0; i < 3 * kCameraColours; ++i) {
    const Rgb v = camera_colour(i);
    const auto bgr = ptzcov::render::camera_colour(i);
    EXPECT_EQ(v.b, bgr[0]) << i;
    EXPECT_EQ(v.g, bgr[1]) << i;
    EXPECT_EQ(v.r, bgr[2]) << i;
  }
  EXPECT_EQ(camera_colour(kCameraColours + 3), camera_colour(3));
  EXPECT_FALSE(camera_colour(0) == camera_colour(1));
}

TEST(CameraPalette, VisionMatchesTheDashboardsPalette) {
  std::ifstream in(std::string(PTZCOV_SOURCE_DIR) + "/web/view.js");
  ASSERT_TRUE(in) << "web/view.js";
  std::stringstream text;
  text << in.rdbuf();
  const std::string js = text.str();
  std::smatch line;
  ASSERT_TRUE(std::regex_search(js, line, std::regex(R"(const PALETTE = \[([^\]]*)\])")));
  const std::string list = line[1].str();
  std::vector<Rgb> web;
  const std::regex hex(R"rx("#([0-9a-fA-F]{6})")rx");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), hex); it != std::sregex_iterator();
       ++it) {
    const unsigned v = static_cast<unsigned>(std::stoul((*it)[1].str(), nullptr, 16));
    web.push_back({std::uint8_t(v >> 16), std::uint8_t((v >> 8) & 0xFF), std::uint8_t(v & 0xFF)});
  }
  ASSERT_EQ(web.size(), kCameraColours);
  for (std::size_t i = 0; i < web.size(); ++i) {
    EXPECT_EQ(camera_colour(i), web[i]) << i;
  }
}

}  // namespace
