// Reading the AprilRobotics reference detections and matching a detector's output against them.
#pragma once

#include <array>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ptzcov::test {

struct ReferenceDetection {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners;
};

// Lines "ID, (x0 y0), (x1 y1), (x2 y2), (x3 y3)" as in the fixture's .txt files.
inline std::vector<ReferenceDetection> read_reference(const std::string& path) {
  std::vector<ReferenceDetection> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    for (char& c : line) {
      if (c == ',' || c == '(' || c == ')') c = ' ';
    }
    std::istringstream s(line);
    ReferenceDetection r;
    s >> r.id;
    for (auto& p : r.corners) s >> p.x() >> p.y();
    if (s) out.push_back(r);
  }
  return out;
}

// For each reference, the largest corner error (px) to the detection of the same id whose
// centre is nearest its own; a missing match gives infinity.
inline std::vector<double> corner_errors(
    const std::vector<ReferenceDetection>& reference,
    const std::vector<std::pair<int, std::array<Eigen::Vector2d, 4>>>& found) {
  std::vector<double> errors;
  for (const auto& r : reference) {
    const Eigen::Vector2d rc = (r.corners[0] + r.corners[1] + r.corners[2] + r.corners[3]) / 4;
    double best_d = std::numeric_limits<double>::infinity();
    double err = std::numeric_limits<double>::infinity();
    for (const auto& [id, corners] : found) {
      if (id != r.id) continue;
      const Eigen::Vector2d c = (corners[0] + corners[1] + corners[2] + corners[3]) / 4;
      if ((c - rc).norm() < best_d) {
        best_d = (c - rc).norm();
        err = 0.0;
        for (std::size_t k = 0; k < 4; ++k) {
          err = std::max(err, (corners[k] - r.corners[k]).cwiseAbs().maxCoeff());
        }
      }
    }
    errors.push_back(err);
  }
  return errors;
}

}  // namespace ptzcov::test
