// The real `ptzcov detect` process: the reference detections through the CLI, poses, and every
// bad input ending with one line on stderr, exit code 2 and nothing on stdout.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "fixture_detections.hpp"
#include "ptzcov/test/process.hpp"

namespace {

namespace fs = std::filesystem;
using ptzcov::test::Outcome;

const fs::path kFixtures = fs::path(PTZCOV_SHARED_DIR) / "fixtures" / "apriltag";
const fs::path kPhotos = kFixtures / "AprilRobotics-apriltag";
const char* kImages[] = {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c",
                         "34139872896_defdb2f8d9_c"};

Outcome detect(std::vector<std::string> args) {
  args.insert(args.begin(), std::string("detect"));
  args.insert(args.begin(), std::string(PTZCOV_BIN));
  return ptzcov::test::run(args);
}

std::vector<nlohmann::json> lines(const std::string& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) v.push_back(nlohmann::json::parse(line));
  return v;
}

void expect_reference(std::vector<std::string> flags, const std::string& suffix) {
  std::vector<std::string> args;
  for (const char* name : kImages)
    args.push_back((kPhotos / (std::string(name) + ".jpg")).string());
  args.insert(args.end(), flags.begin(), flags.end());
  const Outcome r = detect(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto images = lines(r.out);
  ASSERT_EQ(images.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(images[i]["image"], args[i]);
    EXPECT_EQ(images[i]["width"], 799);
    EXPECT_EQ(images[i]["height"], 533);
    std::vector<std::pair<int, std::array<Eigen::Vector2d, 4>>> found;
    for (const auto& d : images[i]["detections"]) {
      EXPECT_EQ(d["family"], "tag36h11");
      EXPECT_TRUE(d["pose"].is_null());
      std::array<Eigen::Vector2d, 4> c;
      for (std::size_t k = 0; k < 4; ++k) {
        c[k] = Eigen::Vector2d(d["corners"][k][0].get<double>(), d["corners"][k][1].get<double>());
      }
      found.emplace_back(d["id"].get<int>(), c);
    }
    const auto reference =
        ptzcov::test::read_reference((kPhotos / (std::string(kImages[i]) + suffix)).string());
    EXPECT_EQ(found.size(), reference.size()) << kImages[i];
    for (double e : ptzcov::test::corner_errors(reference, found)) EXPECT_LE(e, 0.2) << kImages[i];
  }
}

TEST(DetectCli, LibraryDefaultsReproduceTheReferenceDetections) {
  expect_reference({}, ".default-params.txt");
}

TEST(DetectCli, DecimationOneWithoutRefinementReproducesTheOtherReference) {
  expect_reference({"--decimate", "1", "--no-refine-edges"}, ".txt");
}

TEST(DetectCli, PrintsAPoseWhenTheCameraAndTagSizeAreGiven) {
  const Outcome r =
      detect({(kFixtures / "duckietown-rotation" / "test_image_rotation_-30.png").string(), "--fx",
              "329.8729619143081", "--fy", "332.94611303946357", "--cx", "528", "--cy", "396",
              "--tag-size", "0.065"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto images = lines(r.out);
  ASSERT_EQ(images.size(), 1u);
  ASSERT_EQ(images[0]["detections"].size(), 1u);
  const auto& d = images[0]["detections"][0];
  EXPECT_EQ(d["id"], 76);
  const auto& pose = d["pose"];
  ASSERT_TRUE(pose.is_object()) << d.dump();
  Eigen::Matrix3d rot;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      rot(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = pose["R"][i][j];
    }
  }
  EXPECT_NEAR(rot.determinant(), 1.0, 1e-9);
  const Eigen::Vector3d axis = rot.transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::atan2(axis.x(), axis.z()) * 180 / M_PI, -30.0, 5.0);  // as detector_test.cpp
  EXPECT_GT(pose["t"][2].get<double>(), 0.1);
  EXPECT_LT(pose["t"][2].get<double>(), 1.0);
}

struct BadCase {
  std::vector<std::string> args;
  std::string expected;  // in the one stderr line
};

TEST(DetectCli, BadInputEndsWithOneLineExitTwoAndNothingOnStdout) {
  const fs::path dir = ptzcov::test::fresh_scratch_dir("detect-cli", "bad");
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  };
  const std::string good = (kPhotos / "33369213973_9d9bb4cc96_c.jpg").string();
  std::ifstream in(good, std::ios::binary);
  const std::string jpeg((std::istreambuf_iterator<char>(in)), {});
  const std::string html = write("login.jpg", "<html><body>401</body></html>");
  const std::string empty = write("empty.jpg", "");
  const std::string truncated = write("truncated.jpg", jpeg.substr(0, jpeg.size() / 2));
  std::string zero = jpeg;
  const std::size_t sof = zero.find("\xFF\xC0");
  zero[sof + 5] = zero[sof + 6] = '\0';
  const std::string zero_size = write("zero.jpg", zero);
  const std::vector<BadCase> cases = {
      {{(dir / "missing.jpg").string()}, "missing.jpg: cannot be read"},
      {{html}, "login.jpg: not a JPEG or PNG image"},
      {{empty}, "empty.jpg: empty image (0 bytes)"},
      {{good, truncated}, "truncated.jpg: truncated jpeg"},
      {{zero_size}, "zero.jpg: jpeg image of zero size"},
      {{good, "--family", "tag99h1"}, "--family: unknown AprilTag family 'tag99h1'"},
      {{good, "--fx", "500", "--fy", "500", "--cx", "400", "--cy", "260", "--tag-size", "0"},
       "--tag-size: must be > 0"},
      {{good, "--fx", "500", "--fy", "500", "--cx", "400", "--cy", "260", "--tag-size", "-0.1"},
       "--tag-size: must be > 0"},
      {{good, "--fx", "500"}, "give all five"},
      {{good, "--decimate", "0"}, "--decimate: must be in [1, 16]"},
      {{}, "expected at least one IMAGE"},
  };
  for (const auto& c : cases) {
    const Outcome r = detect(c.args);
    EXPECT_EQ(r.code, 2) << c.expected;
    EXPECT_EQ(r.out, "") << c.expected;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
