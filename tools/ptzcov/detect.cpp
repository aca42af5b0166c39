// ptzcov detect: AprilTags in image files, as JSON lines, with the pose when the camera is known.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ptzcov/cli/args.hpp"
#include "ptzcov/vision/detector.hpp"
#include "ptzcov/vision/families.hpp"
#include "ptzcov/vision/image.hpp"
#include "ptzcov/vision/tag_pose.hpp"

namespace ptzcov::cli {
namespace {

constexpr const char* kUsage =
    "usage: ptzcov detect IMAGE... [--family F] [--decimate D] [--sigma S] [--no-refine-edges]\n"
    "                     [--sharpening X] [--threads N] [--max-hamming B]\n"
    "                     [--fx FX --fy FY --cx CX --cy CY --tag-size S]\n"
    "\n"
    "Detects AprilTags in each JPEG or PNG IMAGE and prints one JSON line per image:\n"
    "  {\"image\", \"width\", \"height\", \"detections\": [{\"id\", \"family\", \"hamming\",\n"
    "   \"decision_margin\", \"corners\" [[x, y] x4, the library's order], \"center\" [x, y],\n"
    "   \"pose\": {\"R\" [[3] x3], \"t\" [x, y, z] (m), \"error\"}}]}\n"
    "Pixels: the image's top-left corner is (0, 0). The pose (p_camera = R p_tag + t; camera x\n"
    "right, y down, z forward) is given only with all of --fx --fy --cx --cy (pixels) and\n"
    "--tag-size (metres, the black square's edge); otherwise \"pose\" is null.\n"
    "  --family F         tag family, or several comma-separated (default tag36h11)\n"
    "  --decimate D       quad decimation, >= 1 (default 2)\n"
    "  --sigma S          Gaussian blur before quad detection, >= 0 (default 0)\n"
    "  --no-refine-edges  do not refine the quads' edges (refined by default)\n"
    "  --sharpening X     decode sharpening (default 0.25)\n"
    "  --threads N        detector threads (default 1)\n"
    "  --max-hamming B    bit errors corrected, 0..3 (default 2)\n"
    "Exit 0 on success, 2 on bad arguments or an unreadable image (one line on stderr, nothing\n"
    "on stdout).\n";

struct Camera {
  vision::Intrinsics k;
  double tag_size = 0.0;
};

std::vector<std::string> split_families(const std::string& v) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= v.size()) {
    const std::size_t comma = std::min(v.find(',', start), v.size());
    out.push_back(v.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path + ": cannot be read");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  if (in.bad()) throw UsageError(path + ": read error");
  return bytes;
}

nlohmann::json point(const Eigen::Vector2d& p) {
  return {p.x(), p.y()};
}

nlohmann::json detection_json(const vision::Detection& d, const std::optional<Camera>& cam) {
  nlohmann::json corners = nlohmann::json::array();
  for (const auto& c : d.corners) corners.push_back(point(c));
  nlohmann::json pose = nullptr;
  if (cam) {
    const vision::TagPose p = vision::estimate_pose(d, cam->k, cam->tag_size);
    nlohmann::json r = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) r.push_back({p.R(i, 0), p.R(i, 1), p.R(i, 2)});
    pose = {{"R", r}, {"t", {p.t.x(), p.t.y(), p.t.z()}}, {"error", p.error}};
  }
  return {{"id", d.id},           {"family", d.family},
          {"hamming", d.hamming}, {"decision_margin", d.decision_margin},
          {"corners", corners},   {"center", point(d.center)},
          {"pose", pose}};
}

}  // namespace

int run_detect(Args args) {
  vision::DetectorOptions options;
  std::optional<Camera> camera;
  std::vector<std::string> images;
  try {
    ArgReader reader(args,
                     {"--family", "--decimate", "--sigma", "--sharpening", "--threads",
                      "--max-hamming", "--fx", "--fy", "--cx", "--cy", "--tag-size"},
                     {"--help", "-h", "--no-refine-edges"});
    if (reader.has("--help") || reader.has("-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    images = reader.positional();
    if (images.empty()) throw UsageError("expected at least one IMAGE");
    if (const auto f = reader.value("--family")) options.families = split_families(*f);
    for (const auto& f : options.families) {
      if (!vision::is_family(f)) {
        std::string known;
        for (const auto& n : vision::family_names()) known += (known.empty() ? "" : ", ") + n;
        throw UsageError("--family: unknown AprilTag family '" + f + "' (known: " + known + ")");
      }
    }
    if (const auto d = reader.number("--decimate")) options.decimate = *d;
    if (const auto s = reader.number("--sigma")) options.sigma = *s;
    if (const auto s = reader.number("--sharpening")) options.decode_sharpening = *s;
    if (const auto t = reader.integer("--threads", 1, 64)) options.threads = static_cast<int>(*t);
    if (const auto h = reader.integer("--max-hamming", 0, 3))
      options.max_hamming = static_cast<int>(*h);
    options.refine_edges = !reader.has("--no-refine-edges");
    if (const std::string e = vision::validate(options); !e.empty()) throw UsageError("--" + e);
    const char* kCameraFlags[] = {"--fx", "--fy", "--cx", "--cy", "--tag-size"};
    int given = 0;
    for (const char* f : kCameraFlags) given += reader.value(f) ? 1 : 0;
    if (given != 0 && given != 5) {
      throw UsageError("--fx --fy --cx --cy --tag-size: give all five for a pose, or none");
    }
    if (given == 5) {
      Camera c{{*reader.number("--fx"), *reader.number("--fy"), *reader.number("--cx"),
                *reader.number("--cy")},
               *reader.number("--tag-size")};
      if (!(c.k.fx > 0)) throw UsageError("--fx: must be > 0");
      if (!(c.k.fy > 0)) throw UsageError("--fy: must be > 0");
      if (!(c.tag_size > 0)) throw UsageError("--tag-size: must be > 0 (metres)");
      camera = c;
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "ptzcov detect: %s (see ptzcov detect --help)\n", e.what());
    return 2;
  }

  // Everything is read and detected before anything is printed: a bad image among good ones
  // leaves stdout empty, as promised.
  std::vector<std::string> lines;
  try {
    vision::Detector detector(options);
    for (const auto& path : images) {
      const std::vector<std::uint8_t> bytes = read_file(path);
      const vision::DecodedImage image = vision::decode_gray(bytes);
      if (!image.ok()) throw UsageError(path + ": " + image.error);
      nlohmann::json dets = nlohmann::json::array();
      for (const auto& d : detector.detect(image.gray)) dets.push_back(detection_json(d, camera));
      lines.push_back(nlohmann::json{
          {"image", path},
          {"width", image.info.width},
          {"height", image.info.height},
          {"detections",
           dets}}.dump());
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "ptzcov detect: %s\n", e.what());
    return 2;
  }
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  return 0;
}

}  // namespace ptzcov::cli
