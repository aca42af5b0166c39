// `ptzcov calibrate` against the real `ptzcov camsim` process: camsim's cameras have a known
// calibration (their scene's), so the block the command writes is compared with it: the angle of
// view at each zoom it measured, and where the fitted pan/tilt maps point. One camera is mounted
// turned and with its pan wired the other way round; the configuration given says neither. The
// written configuration passes `ptzcovd --check-config`, and the docs' example commands run here.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/test/camsim_process.hpp"
#include "ptzcov/test/process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ptzcov::test::Outcome;
namespace drivers = ptzcov::drivers;
constexpr double kDeg = std::numbers::pi / 180.0;

const std::string kScene = std::string(PTZCOV_SOURCE_DIR) + "/tests/calibrate/calib-scene.json";

// The tolerances the test holds the command to (docs/calibration.md quotes them).
constexpr double kAlphaTolerance = 0.01;  // relative, of the half angle of view
constexpr double kDirectionToleranceDeg = 0.1;

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

Outcome calibrate(std::vector<std::string> args) {
  args.insert(args.begin(), {PTZCOV_BIN, "calibrate"});
  return ptzcov::test::run(std::move(args));
}

const ptzcov::camsim::SimCamera& truth_of(const ptzcov::camsim::Scene& scene,
                                          const std::string& id) {
  for (const auto& c : scene.cameras)
    if (c.id == id) return c;
  throw std::runtime_error("no camera " + id);
}

// The zooms the command says it measured ("zoom Z: alpha A deg from N sighting(s)").
std::vector<double> measured_zooms(const std::string& err) {
  std::vector<double> out;
  const std::regex line(R"(ptzcov calibrate: zoom ([0-9.]+): alpha [0-9.]+ deg from)");
  for (std::sregex_iterator it(err.begin(), err.end(), line), end; it != end; ++it)
    out.push_back(std::stod((*it)[1].str()));
  return out;
}

// The block's calibration against camsim's: the angle of view at every measured zoom, and the
// direction at native poses all over the range.
void expect_matches_truth(const json& block, const ptzcov::camsim::SimCamera& truth,
                          const std::string& err) {
  const drivers::Calibration fitted =
      drivers::calibration_from_json(block, truth.cal.position, "calibration");
  const std::vector<double> zooms = measured_zooms(err);
  EXPECT_GE(zooms.size(), 5u) << err;
  double worst_alpha = 0.0, worst_direction = 0.0;
  for (double z : zooms) {
    const double want = truth.cal.zoom.to_alpha(z);
    worst_alpha = std::max(worst_alpha, std::abs(fitted.zoom.to_alpha(z) - want) / want);
    EXPECT_NEAR(fitted.zoom.to_alpha(z), want, kAlphaTolerance * want)
        << "zoom " << z << ": fitted " << fitted.zoom.to_alpha(z) / kDeg << " deg, camsim "
        << want / kDeg << " deg";
  }
  // Native poses over the camera's whole range (camsim's native units: generic, degrees or
  // tenths of a degree).
  const auto& tp = truth.cal.pan;
  const auto& tt = truth.cal.tilt;
  for (int i = 0; i <= 10; ++i) {
    const double pan = tp.native_min + (tp.native_max - tp.native_min) * (0.025 + 0.095 * i);
    for (int j = 0; j <= 3; ++j) {
      const double tilt = tt.native_min + (tt.native_max - tt.native_min) * (0.05 + 0.3 * j);
      const Eigen::Vector3d a = drivers::direction(fitted, pan, tilt);
      const Eigen::Vector3d b = drivers::direction(truth.cal, pan, tilt);
      const double off = std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
      worst_direction = std::max(worst_direction, off);
      EXPECT_LT(off, kDirectionToleranceDeg)
          << truth.id << ": native pan " << pan << " tilt " << tilt;
    }
  }
  // The figures docs/calibration.md quotes.
  std::printf("%s: %zu zooms measured, worst alpha error %.3f %%, worst direction error %.4f deg\n",
              truth.id.c_str(), zooms.size(), 100.0 * worst_alpha, worst_direction);
}

class Calibrate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new ptzcov::test::CamsimProcess(PTZCOV_BIN, kScene);
    ASSERT_TRUE(sim_->ready());
    scene_ = new ptzcov::camsim::Scene(ptzcov::camsim::load_scene(kScene));
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete scene_;
    sim_ = nullptr;
    scene_ = nullptr;
  }
  // camsim's printed configuration with `id`'s block (an ONVIF camera's) replaced by what an
  // installer would write before calibrating: a level mount, ONVIF's usual generic pan/tilt, a
  // guessed lens. A vendor camera's block stays as printed: its mount (ISAPI: and its lens).
  static fs::path naive_config(const fs::path& dir, const std::string& id) {
    json doc = json::parse(sim_->print_config(false));
    for (auto& c : doc["cameras"]) {
      if (c["id"] != id || c["driver"] != "onvif") continue;
      c["calibration"] = {{"mount", {{"yaw_deg", 0}, {"pitch_deg", 0}, {"roll_deg", 0}}},
                          {"pan", {{"native", {-1, 1}}, {"angle_deg", {-180, 180}}}},
                          {"tilt", {{"native", {-1, 1}}, {"angle_deg", {-90, 0}}}},
                          {"zoom", {{"table", {{0, 20}, {1, 2}}}}}};
    }
    const fs::path p = dir / "ptzcovd.json";
    write(p, "// the site's configuration, before calibration\n" + doc.dump(2) + "\n");
    return p;
  }
  static inline ptzcov::test::CamsimProcess* sim_ = nullptr;
  static inline ptzcov::camsim::Scene* scene_ = nullptr;
};

TEST_F(Calibrate, ALevelCameraGetsCamsimsCalibrationAndTheDaemonTakesIt) {
  const fs::path dir = ptzcov::test::fresh_scratch_dir("calibrate", "level");
  const fs::path config = naive_config(dir, "cam1");
  fs::permissions(config, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  const Outcome r = calibrate({"--config", config.string(), "--camera", "cam1", "--tag",
                               "0:0.35:2.6,1.9,0", "--tag", "2:0.06:2.3,1.5,0", "--write"});
  ASSERT_EQ(r.code, 0) << r.err;
  // Replaced through a rename, its mode kept (0640), no temporary file left beside it.
  EXPECT_EQ(fs::status(config).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".calibrate-"), std::string::npos) << e.path();
  EXPECT_EQ(r.out, "");  // --write: the block goes to the file
  const std::string text = ptzcov::test::slurp(config);
  EXPECT_EQ(text.rfind("// the site's configuration, before calibration\n", 0), 0u);
  const json doc = ptzcov::fields::parse(text, "config", true);
  expect_matches_truth(doc["cameras"][0]["calibration"], truth_of(*scene_, "cam1"), r.err);
  // The pan rises counter-clockwise, as configured: no sign complaint.
  EXPECT_NE(r.err.find("rising native pan turns left"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("WRONG"), std::string::npos) << r.err;
  // cam2's block is untouched.
  const json before = json::parse(sim_->print_config(false));
  EXPECT_EQ(doc["cameras"][1], before["cameras"][1]);
  // The residual summary: pixels and degrees, at most a fraction of a pixel on a perfect camera.
  const std::regex rms(R"(pan/tilt residuals: rms ([0-9.]+) px)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, rms)) << r.err;
  EXPECT_LT(std::stod(m[1].str()), 0.5);

  const Outcome check = ptzcov::test::run({PTZCOVD_BIN, "--check-config", config.string()});
  EXPECT_EQ(check.code, 0) << check.out << check.err;
}

TEST_F(Calibrate, ATurnedMountWithItsPanWiredBackwardsIsFound) {
  const fs::path dir = ptzcov::test::fresh_scratch_dir("calibrate", "turned");
  const fs::path config = naive_config(dir, "cam2");
  // To stdout this time: the file stays as it was.
  const std::string before = ptzcov::test::slurp(config);
  const Outcome r = calibrate({"--config", config.string(), "--camera", "cam2", "--tag",
                               "1:0.35:3.4,4.7,0", "--tag", "3:0.06:3.0,4.3,0", "--zooms", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ptzcov::test::slurp(config), before);
  const json block = json::parse(r.out);
  expect_matches_truth(block, truth_of(*scene_, "cam2"), r.err);
  EXPECT_NE(r.err.find("configured pan: its sign is WRONG"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rising native pan turns right"), std::string::npos) << r.err;
  // The scene's truth: pan angle -180 * native about a mount turned by 30 degrees, so the fitted
  // map (on the configured level mount) is 30 - 180 * native: 210 at -1, -150 at +1.
  EXPECT_NEAR(block["pan"]["angle_deg"][0].get<double>(), 210.0, 0.1);
  EXPECT_NEAR(block["pan"]["angle_deg"][1].get<double>(), -150.0, 0.1);

  // Written in, the daemon takes it.
  json doc = ptzcov::fields::parse(before, "config", true);
  doc["cameras"][1]["calibration"] = block;
  write(config, doc.dump(2));
  const Outcome check = ptzcov::test::run({PTZCOVD_BIN, "--check-config", config.string()});
  EXPECT_EQ(check.code, 0) << check.out << check.err;
}

// The manual method merged into a configured block: its zoom and pan replace the configured
// ones, the mount and tilt stay, and the daemon takes the result.
TEST_F(Calibrate, TwoMarkMeasurementsMergeIntoTheConfiguredBlock) {
  const fs::path dir = ptzcov::test::fresh_scratch_dir("calibrate", "marks");
  const fs::path config = naive_config(dir, "cam1");
  write(dir / "marks.json", R"({"image": [640, 360], "distance_m": 5, "separation_m": 0.5,
    "zoom": [{"native": 0, "a": [300, 180], "b": [340, 180]},
             {"native": 1, "a": [100, 180], "b": [540, 180]}],
    "pan": {"native_range": [-1, 1], "a": 0.1, "b": 0.1318, "bearing_deg_a": 10}})");
  const Outcome r = calibrate({"--marks", (dir / "marks.json").string(), "--config",
                               config.string(), "--camera", "cam1", "--write"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = ptzcov::fields::parse(ptzcov::test::slurp(config), "config", true);
  const json& block = doc["cameras"][0]["calibration"];
  EXPECT_EQ(block["tilt"]["angle_deg"], json::array({-90, 0}));  // kept
  EXPECT_EQ(block["mount"]["yaw_deg"], 0);
  // 40 px for 0.5 m at 5 m: f = 400 px (centred marks: 20 px = f tan(atan(0.05))); 440 px: 4400.
  ASSERT_EQ(block["zoom"]["table"].size(), 2u);
  EXPECT_NEAR(block["zoom"]["table"][0][1].get<double>(), std::atan(180.0 / 400.0) / kDeg, 1e-3);
  EXPECT_NEAR(block["zoom"]["table"][1][1].get<double>(), std::atan(180.0 / 4400.0) / kDeg, 1e-3);
  // A to B clockwise: the angle falls as the native pan rises.
  EXPECT_GT(block["pan"]["angle_deg"][0].get<double>(), block["pan"]["angle_deg"][1].get<double>());
  const Outcome check = ptzcov::test::run({PTZCOVD_BIN, "--check-config", config.string()});
  EXPECT_EQ(check.code, 0) << check.out << check.err;
}

// The vendor drivers' native units: VAPIX degrees with pan clockwise, ISAPI tenths of a degree
// with pan clockwise and tilt rising downwards.
TEST_F(Calibrate, VapixAndIsapiCamerasInTheirOwnUnits) {
  for (const auto& [id, tags] :
       {std::pair{"cam3", std::vector<std::string>{"0:0.35:2.6,1.9,0", "2:0.06:2.3,1.5,0"}},
        std::pair{"cam4", std::vector<std::string>{"1:0.35:3.4,4.7,0", "3:0.06:3.0,4.3,0"}}}) {
    const fs::path dir = ptzcov::test::fresh_scratch_dir("calibrate", id);
    const fs::path config = naive_config(dir, id);
    const Outcome r = calibrate({"--config", config.string(), "--camera", id, "--tag", tags[0],
                                 "--tag", tags[1], "--write"});
    ASSERT_EQ(r.code, 0) << id << ": " << r.err;
    const json doc = ptzcov::fields::parse(ptzcov::test::slurp(config), "config", true);
    for (const auto& c : doc["cameras"])
      if (c["id"] == id) expect_matches_truth(c["calibration"], truth_of(*scene_, id), r.err);
    EXPECT_NE(r.err.find("rising native pan turns right"), std::string::npos) << r.err;
    const Outcome check = ptzcov::test::run({PTZCOVD_BIN, "--check-config", config.string()});
    EXPECT_EQ(check.code, 0) << check.out << check.err;
  }
}

TEST_F(Calibrate, BadInputNamesTheOptionOrFieldAndExits2) {
  const fs::path dir = ptzcov::test::fresh_scratch_dir("calibrate", "bad");
  const fs::path config = naive_config(dir, "cam1");
  const std::string c = config.string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--config", c, "--camera", "cam1", "--tag", "0:big:1,2,0"}, "--tag"},
      {{"--config", c, "--camera", "cam1", "--tag", "0:0.35:1,2"}, "--tag"},
      {{"--config", c, "--camera", "cam1", "--tag", "0:0.35:1,2,0", "--zooms", "1"}, "--zooms"},
      {{"--config", c, "--camera", "cam1", "--tag", "0:0.35:1,2,0", "--timeout", "0"}, "--timeout"},
      {{"--config", c, "--camera", "nope", "--tag", "0:0.35:1,2,0"}, "no camera with id \"nope\""},
      {{"--config", c, "--tag", "0:0.35:1,2,0"}, "--camera"},
      {{"--config", c, "--camera", "cam1"}, "--tag"},
      {{"http://127.0.0.1:1/onvif/device_service", "--tag", "0:0.35:1,2,0"}, "--position"},
      {{"--config", (dir / "missing.json").string(), "--camera", "cam1", "--tag", "0:0.35:1,2,0"},
       "missing.json"},
  };
  for (const auto& [args, needle] : cases) {
    const Outcome r = calibrate(args);
    EXPECT_EQ(r.code, 2) << args.back() << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
  // A marks file with a bad field: its path is named.
  write(dir / "marks.json", R"({"image": [640, 360], "zoom": [{"native": 0, "a": [1, 2]}]})");
  const Outcome m = calibrate({"--marks", (dir / "marks.json").string()});
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("zoom[0].b"), std::string::npos) << m.err;
}

TEST_F(Calibrate, AnUnreachableOrSilentCameraFailsWithExit1) {
  const fs::path dir = ptzcov::test::fresh_scratch_dir("calibrate", "unreachable");
  // A port with a listener that never answers (the connection completes in its backlog), and a
  // port nobody listens on.
  const int silent = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(silent, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(silent, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(silent, 8), 0);
  socklen_t len = sizeof addr;
  ASSERT_EQ(::getsockname(silent, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  const int silent_port = ntohs(addr.sin_port);
  const int closed = ::socket(AF_INET, SOCK_STREAM, 0);
  addr.sin_port = 0;
  ASSERT_EQ(::bind(closed, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  len = sizeof addr;
  ASSERT_EQ(::getsockname(closed, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  const int closed_port = ntohs(addr.sin_port);
  ::close(closed);

  for (const auto& [port, word] :
       {std::pair{silent_port, "timeout"}, std::pair{closed_port, "unreachable"}}) {
    const Outcome r = calibrate(
        {"http://127.0.0.1:" + std::to_string(port) + "/onvif/device_service", "--user", "admin",
         "--password", "x", "--position", "0,0,3", "--tag", "0:0.35:2,1,0", "--timeout", "1"});
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("connecting to http://127.0.0.1:" + std::to_string(port)),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(word), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
  ::close(silent);
  (void)dir;
}

// The commands of docs/calibration.md's `<!-- example: calibrate -->` block, run as written
// against the demo scene's cam1 (the example config's camera), its config at the path the docs
// use mapped to a scratch file, and the marks file of the `<!-- example: calibrate-marks -->`
// block; the page's sample `<!-- example: calibration -->` block passes ptzcovd --check-config.
std::string fenced_block(const std::string& doc, const std::string& marker) {
  const std::size_t at = doc.find("<!-- example: " + marker + " -->");
  if (at == std::string::npos) return {};
  const std::size_t open = doc.find("```", at);
  const std::size_t body = doc.find('\n', open) + 1;
  return doc.substr(body, doc.find("```", body) - body);
}

TEST(CalibrateDocs, TheGuidesCommandsRunAsWritten) {
  const std::string doc =
      ptzcov::test::slurp(std::string(PTZCOV_SOURCE_DIR) + "/docs/calibration.md");
  const std::string commands = fenced_block(doc, "calibrate");
  const std::string marks = fenced_block(doc, "calibrate-marks");
  ASSERT_FALSE(commands.empty());
  ASSERT_FALSE(marks.empty());
  ptzcov::test::CamsimProcess sim(PTZCOV_BIN, ptzcov::test::demo_scene_path(), "cam1");
  ASSERT_TRUE(sim.ready());
  const fs::path dir = ptzcov::test::fresh_scratch_dir("calibrate", "docs");
  write(dir / "ptzcovd.json", sim.print_config(false));
  write(dir / "marks.json", marks);

  // One command per line; a trailing backslash continues it.
  std::istringstream in(commands);
  std::string line, cmd;
  std::string first_summary;
  int ran = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\\') {
      cmd += line.substr(0, line.size() - 1) + " ";
      continue;
    }
    cmd += line;
    std::istringstream words(cmd);
    cmd.clear();
    std::vector<std::string> argv;
    for (std::string w; words >> w;) {
      if (argv.empty() && w == "ptzcov")
        w = PTZCOV_BIN;
      else if (argv.empty() && w == "ptzcovd")
        w = PTZCOVD_BIN;
      else if (w == "/etc/ptzcov/ptzcovd.json")
        w = (dir / "ptzcovd.json").string();
      else if (w == "marks.json")
        w = (dir / "marks.json").string();
      argv.push_back(w);
    }
    if (argv.empty() || argv[0].starts_with("#")) continue;
    const Outcome r = ptzcov::test::run(argv);
    EXPECT_EQ(r.code, 0) << line << "\n" << r.out << r.err;
    if (ran == 0) first_summary = r.err;
    ++ran;
  }
  EXPECT_GE(ran, 3);
  // The page's sample summary is the first command's, line by line, any number for a number.
  const auto shapes = [](const std::string& text) {
    static const std::regex number(R"(-?[0-9]+(\.[0-9]+)?)");
    std::vector<std::string> out;
    std::istringstream lines(text);
    for (std::string l; std::getline(lines, l);)
      if (l.starts_with("ptzcov calibrate: ")) out.push_back(std::regex_replace(l, number, "#"));
    return out;
  };
  const std::string printed = fenced_block(doc, "calibrate-output");
  ASSERT_FALSE(printed.empty());
  EXPECT_EQ(shapes(first_summary), shapes(printed)) << first_summary;
  // The page's sample block, as the calibration of the same camera, is a valid configuration.
  const std::string sample = fenced_block(doc, "calibration");
  ASSERT_FALSE(sample.empty());
  json with_sample = ptzcov::fields::parse(sim.print_config(false), "config", true);
  with_sample["cameras"][0]["calibration"] =
      ptzcov::fields::parse("{" + sample + "}", "sample", true)["calibration"];
  write(dir / "sample.json", with_sample.dump(2));
  const Outcome checked =
      ptzcov::test::run({PTZCOVD_BIN, "--check-config", (dir / "sample.json").string()});
  EXPECT_EQ(checked.code, 0) << checked.out << checked.err;
  // The written block is camsim's to the tolerances above, at the measured zooms.
  const json written =
      ptzcov::fields::parse(ptzcov::test::slurp(dir / "ptzcovd.json"), "config", true);
  const auto scene = ptzcov::camsim::load_scene(ptzcov::test::demo_scene_path());
  const drivers::Calibration fitted = drivers::calibration_from_json(
      written["cameras"][0]["calibration"], scene.cameras[0].cal.position, "calibration");
  for (double z : {0.0, 0.2, 0.4}) {
    const double want = scene.cameras[0].cal.zoom.to_alpha(z);
    EXPECT_NEAR(fitted.zoom.to_alpha(z), want, kAlphaTolerance * want) << "zoom " << z;
  }
}

}  // namespace
