// ptzcov calibrate's maths and file handling: focal lengths from tags and marks, the pan/tilt
// least squares, the lens law, and the byte-preserving splice into a configuration.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "calibrate.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/vision/tag_pose.hpp"

namespace ptzcov::calibrate {
namespace {

namespace f = fields;
using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;

double round_to(double x, double unit) {
  return std::round(x / unit) * unit + 0.0;  // + 0.0: no -0 in the output
}

drivers::Calibration model_of(const Eigen::Vector3d& position, const Eigen::Matrix3d& mount,
                              const LinearAxis& pan, const LinearAxis& tilt) {
  drivers::Calibration c;
  c.position = position;
  c.mount = mount;
  c.pan = {0.0, 1.0, pan.offset, pan.offset + pan.scale};
  c.tilt = {0.0, 1.0, tilt.offset, tilt.offset + tilt.scale};
  return c;
}

Eigen::VectorXd residuals(const std::vector<Observation>& obs, const Eigen::Vector3d& position,
                          const Eigen::Matrix3d& mount, int width, int height,
                          const Eigen::Vector4d& p) {
  Eigen::VectorXd r(2 * static_cast<Eigen::Index>(obs.size()));
  const LinearAxis pan{p[0], p[1]}, tilt{p[2], p[3]};
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const auto& o = obs[i];
    const auto px = project(position, mount, pan, tilt, o.pose, o.f_px, width, height, o.target);
    const Eigen::Vector2d d = px ? Eigen::Vector2d(*px - o.pixel) : Eigen::Vector2d(1e4, 1e4);
    r.segment<2>(2 * static_cast<Eigen::Index>(i)) = d;
  }
  return r;
}

// Angle between the rays through two pixels at focal length f.
double ray_angle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                 double focal) {
  const Eigen::Vector3d ra(a.x() - c.x(), a.y() - c.y(), focal);
  const Eigen::Vector3d rb(b.x() - c.x(), b.y() - c.y(), focal);
  return std::atan2(ra.cross(rb).norm(), ra.dot(rb));
}

}  // namespace

double focal_from_tag(const vision::Detection& d, int width, int height, double size_m,
                      double distance_m) {
  // The estimated distance grows with the focal length assumed (nearly in proportion), so a
  // few rescalings find the one that puts the tag where it is.
  double focal = 0.5 * height / std::tan(20.0 * kDeg);
  for (int i = 0; i < 40; ++i) {
    const vision::Intrinsics k{focal, focal, 0.5 * width, 0.5 * height};
    const double r = vision::estimate_pose(d, k, size_m).t.norm();
    if (!(r > 0.0) || !std::isfinite(r)) return std::nan("");
    const double next = focal * distance_m / r;
    const bool done = std::abs(next - focal) < 1e-10 * focal;
    focal = next;
    if (done) break;
  }
  return focal;
}

std::optional<double> focal_from_marks(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                       int width, int height, double distance_m,
                                       double separation_m) {
  const double theta = 2.0 * std::atan(0.5 * separation_m / distance_m);
  const Eigen::Vector2d c(0.5 * width, 0.5 * height);
  // The angle falls monotonically as the focal length grows: bisect on its logarithm.
  double lo = std::log(1e-3), hi = std::log(1e8);
  if (ray_angle(a, b, c, std::exp(lo)) < theta || ray_angle(a, b, c, std::exp(hi)) > theta)
    return std::nullopt;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ray_angle(a, b, c, std::exp(mid)) > theta ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& position,
                                       const Eigen::Matrix3d& mount, const LinearAxis& pan,
                                       const LinearAxis& tilt, const drivers::NativePose& pose,
                                       double f_px, int width, int height,
                                       const Eigen::Vector3d& point) {
  const drivers::Calibration c = model_of(position, mount, pan, tilt);
  const Eigen::Vector3d x = drivers::optical_rotation(c, pose).transpose() * (point - position);
  if (!(x.z() > 1e-9)) return std::nullopt;
  return Eigen::Vector2d(0.5 * width + f_px * x.x() / x.z(), 0.5 * height + f_px * x.y() / x.z());
}

PanTiltFit fit_pan_tilt(const std::vector<Observation>& obs, const Eigen::Vector3d& position,
                        const Eigen::Matrix3d& mount, int width, int height,
                        const PanTiltFit& start) {
  Eigen::Vector4d p(start.pan.scale, start.pan.offset, start.tilt.scale, start.tilt.offset);
  auto cost_of = [&](const Eigen::Vector4d& q) {
    return residuals(obs, position, mount, width, height, q).squaredNorm();
  };
  double cost = cost_of(p);
  double lambda = 1e-3;
  for (int iter = 0; iter < 200; ++iter) {
    const Eigen::VectorXd r = residuals(obs, position, mount, width, height, p);
    Eigen::MatrixXd jac(r.size(), 4);
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-7 * std::max(1e-2, std::abs(p[k]));
      Eigen::Vector4d q = p;
      q[k] += h;
      jac.col(k) = (residuals(obs, position, mount, width, height, q) - r) / h;
    }
    const Eigen::Matrix4d jtj = jac.transpose() * jac;
    const Eigen::Vector4d g = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix4d a = jtj;
      for (int k = 0; k < 4; ++k) a(k, k) += lambda * std::max(jtj(k, k), 1e-12);
      const Eigen::Vector4d step = a.ldlt().solve(-g);
      const Eigen::Vector4d next = p + step;
      const double c = cost_of(next);
      if (std::isfinite(c) && c < cost) {
        const bool converged = cost - c < 1e-12 * (1.0 + cost);
        p = next;
        cost = c;
        lambda = std::max(lambda / 3.0, 1e-12);
        improved = true;
        if (converged) iter = 1000;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  PanTiltFit out;
  out.pan = {p[0], p[1]};
  out.tilt = {p[2], p[3]};
  const Eigen::VectorXd r = residuals(obs, position, mount, width, height, p);
  double sum = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double e = r.segment<2>(2 * static_cast<Eigen::Index>(i)).norm();
    out.residual_px.push_back(e);
    sum += e * e;
  }
  out.rms_px = obs.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(obs.size()));
  return out;
}

std::vector<PanTiltFit> initial_guesses(const Observation& base, double du_dpan, double dv_dtilt,
                                        const Eigen::Vector3d& position,
                                        const Eigen::Matrix3d& mount, int, int) {
  const Eigen::Vector3d d = mount.transpose() * (base.target - position);
  const double bearing = std::atan2(d.y(), d.x());
  const double elevation = std::atan2(d.z(), std::hypot(d.x(), d.y()));
  // Near the image's centre a pan of x radians moves a point by about f x cos(elevation)
  // pixels, a tilt of x radians by f x.
  const double pan_rate = std::abs(du_dpan) / (base.f_px * std::max(std::cos(elevation), 0.05));
  const double tilt_rate = std::abs(dv_dtilt) / base.f_px;
  std::vector<PanTiltFit> out;
  for (const double sp : {1.0, -1.0}) {
    for (const double st : {1.0, -1.0}) {
      PanTiltFit g;
      g.pan.scale = sp * pan_rate;
      g.pan.offset = bearing - g.pan.scale * base.pose.pan;
      g.tilt.scale = st * tilt_rate;
      g.tilt.offset = elevation - g.tilt.scale * base.pose.tilt;
      out.push_back(g);
    }
  }
  return out;
}

json axis_block(const LinearAxis& a, double lo, double hi, bool pan, double pivot,
                std::vector<std::string>& notes) {
  LinearAxis m = a;
  double at_lo = m.at(lo) / kDeg, at_hi = m.at(hi) / kDeg;
  if (pan) {
    const double span = at_hi - at_lo;
    if (std::abs(std::abs(span) - 360.0) < kFullTurnSlackDeg && std::abs(span) != 360.0) {
      // A camera that turns all the way round: the model must know that every pan is reachable.
      // The scale gives way about the pose measured at, where the fit is best.
      std::ostringstream s;
      s << "pan: the fitted span " << round_to(span, 0.001)
        << " degrees is taken as a full turn (the pan wraps)";
      notes.push_back(s.str());
      const double angle = m.at(pivot);
      m.scale = (span > 0 ? 2.0 : -2.0) * std::numbers::pi / (hi - lo);
      m.offset = angle - m.scale * pivot;
      at_lo = round_to(m.at(lo) / kDeg, 0.001);
      at_hi = at_lo + (span > 0 ? 360.0 : -360.0);
    }
  } else {
    // An end a little beyond straight down (or up): the native range stops where the map
    // reaches 90 degrees, the map itself unchanged.
    const double grid = (hi - lo) * 1e-6;
    for (double* end : {&lo, &hi}) {
      const double angle = m.at(*end) / kDeg;
      if (std::abs(angle) <= 90.0 || std::abs(angle) >= 91.0) continue;
      const double limit = (angle > 0 ? 90.0 : -90.0) * kDeg;
      double native = (limit - m.offset) / m.scale;
      native = end == &lo ? std::ceil(native / grid) * grid : std::floor(native / grid) * grid;
      std::ostringstream s;
      s << "tilt: the fitted map reaches " << round_to(angle, 0.001) << " degrees at native "
        << *end << ": its native range stops at " << native << " (" << (angle > 0 ? 90 : -90)
        << " degrees)";
      notes.push_back(s.str());
      *end = native;
    }
    at_lo = std::clamp(round_to(m.at(lo) / kDeg, 0.001), -90.0, 90.0);
    at_hi = std::clamp(round_to(m.at(hi) / kDeg, 0.001), -90.0, 90.0);
  }
  return {{"native", {lo, hi}}, {"angle_deg", {round_to(at_lo, 0.001), round_to(at_hi, 0.001)}}};
}

std::optional<LensLaw> fit_lens(const std::vector<ZoomSample>& samples) {
  if (samples.size() < 2) return std::nullopt;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(samples.size()), 2);
  Eigen::VectorXd y(static_cast<Eigen::Index>(samples.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    a(k, 0) = 1.0;
    a(k, 1) = samples[i].zoom;
    y[k] = 1.0 / std::tan(samples[i].alpha);
  }
  const Eigen::Vector2d c = a.colPivHouseholderQr().solve(y);
  if (!c.allFinite()) return std::nullopt;
  const double zmin = std::min_element(samples.begin(), samples.end(), [](auto& l, auto& r) {
                        return l.zoom < r.zoom;
                      })->zoom;
  const double zmax = std::max_element(samples.begin(), samples.end(), [](auto& l, auto& r) {
                        return l.zoom < r.zoom;
                      })->zoom;
  if (!(zmax > zmin)) return std::nullopt;
  return LensLaw{c[0], c[1]};
}

drivers::ZoomTable zoom_table(std::vector<ZoomSample> samples, const std::optional<LensLaw>& law,
                              double native_min, double native_max,
                              std::vector<std::string>& notes) {
  std::sort(samples.begin(), samples.end(),
            [](const ZoomSample& l, const ZoomSample& r) { return l.zoom < r.zoom; });
  drivers::ZoomTable t;
  for (std::size_t i = 0; i < samples.size();) {
    std::size_t j = i;
    double sum = 0.0;
    while (j < samples.size() && samples[j].zoom - samples[i].zoom < 1e-9)
      sum += samples[j++].alpha;
    t.points.emplace_back(samples[i].zoom, sum / static_cast<double>(j - i));
    i = j;
  }
  const auto monotone = [](const std::vector<std::pair<double, double>>& p) {
    if (p.size() < 2) return true;
    const bool falling = p[1].second < p[0].second;
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (!(p[i].first > p[i - 1].first)) return false;
      if (falling ? !(p[i].second < p[i - 1].second) : !(p[i].second > p[i - 1].second))
        return false;
    }
    return true;
  };
  if (!monotone(t.points) && law) {
    notes.push_back(
        "zoom: the measured angles are not monotone in zoom: the table holds the lens law's");
    for (auto& p : t.points) p.second = law->alpha(p.first);
  }
  if (!law) return t;
  const auto try_end = [&](double z, bool front) {
    const double inv = law->c0 + law->c1 * z;
    if (!(inv > 0.0)) {
      notes.push_back("zoom: the lens law gives no angle at native " + std::to_string(z) +
                      ": the table stops at the last measured zoom");
      return;
    }
    auto p = t.points;
    if (front) {
      p.insert(p.begin(), {z, law->alpha(z)});
    } else {
      p.emplace_back(z, law->alpha(z));
    }
    if (!monotone(p)) return;
    std::ostringstream s;
    s << "zoom: native " << z << " not measured: " << round_to(law->alpha(z) / kDeg, 0.001)
      << " degrees from the lens law (extrapolated)";
    notes.push_back(s.str());
    t.points = std::move(p);
  };
  if (!t.points.empty() && native_min < t.points.front().first - 1e-9) try_end(native_min, true);
  if (!t.points.empty() && native_max > t.points.back().first + 1e-9) try_end(native_max, false);
  return t;
}

MarksResult read_marks(const json& doc, const std::string& name) {
  MarksResult out;
  f::Object root(doc, name);
  const Eigen::VectorXd image = root.vector("image", 2);
  if (!(image[0] >= 1 && image[1] >= 1 && image[0] == std::floor(image[0]) &&
        image[1] == std::floor(image[1])))
    throw f::FieldError(root.path_of("image"), "must be [width, height] in whole pixels");
  const int width = static_cast<int>(image[0]), height = static_cast<int>(image[1]);
  double distance = 0.0, separation = 0.0;
  root.read_positive("distance_m", distance);
  root.read_positive("separation_m", separation);
  const auto geometry = [&](f::Object& o, double& d, double& s) {
    d = distance;
    s = separation;
    o.read_positive("distance_m", d);
    o.read_positive("separation_m", s);
    if (!(d > 0.0)) throw f::FieldError(o.path_of("distance_m"), "missing (here or at the top)");
    if (!(s > 0.0)) throw f::FieldError(o.path_of("separation_m"), "missing (here or at the top)");
  };
  const json& zooms = f::array(root.at("zoom"), root.path_of("zoom"));
  for (std::size_t i = 0; i < zooms.size(); ++i) {
    f::Object z(zooms[i], f::index(root.path_of("zoom"), i));
    const double native = z.number("native");
    const Eigen::VectorXd a = z.vector("a", 2), b = z.vector("b", 2);
    double d = 0.0, s = 0.0;
    geometry(z, d, s);
    z.finish();
    const auto focal = focal_from_marks(a, b, width, height, d, s);
    if (!focal)
      throw f::FieldError(z.path_of("b"),
                          "the marks are too close together in the image for "
                          "separation_m at distance_m");
    out.zoom.push_back({native, alpha_of_focal(*focal, height)});
  }
  if (out.zoom.empty()) throw f::FieldError(root.path_of("zoom"), "needs at least one entry");
  if (root.has("pan")) {
    f::Object p = root.object("pan");
    const Eigen::VectorXd range = p.vector("native_range", 2);
    if (!(range[0] < range[1]))
      throw f::FieldError(p.path_of("native_range"), "must be [min, max] with min < max");
    const double a = p.number("a"), b = p.number("b");
    if (a == b) throw f::FieldError(p.path_of("b"), "must differ from pan.a");
    double d = 0.0, s = 0.0;
    geometry(p, d, s);
    const double theta = 2.0 * std::atan(0.5 * s / d);
    // A is left of B as the camera sees them: turning from A to B turns the camera clockwise
    // seen from above, a negative angle in the mount's right-handed convention.
    LinearAxis axis{-theta / (b - a), 0.0};
    if (const json* bearing = p.find("bearing_deg_a")) {
      axis.offset = f::number(*bearing, p.path_of("bearing_deg_a")) * kDeg - axis.scale * a;
    } else {
      out.notes.push_back(
          "pan: no pan.bearing_deg_a: the offset is not measured (the angle at native 0 is "
          "taken as 0)");
    }
    p.finish();
    out.pan = axis;
    out.pan_native_min = range[0];
    out.pan_native_max = range[1];
  }
  root.finish();
  return out;
}

// ---- The configuration splice ----------------------------------------------------------------

namespace {

// A value of a JSON-with-comments text and where it lies.
struct Node {
  std::size_t begin = 0, end = 0;
  char kind = 0;     // '{', '[', '"', or 'v' (number or literal)
  std::string text;  // a string's decoded value
  struct Member {
    std::string key;
    std::size_t key_begin = 0;
    std::unique_ptr<Node> value_ptr = std::make_unique<Node>();
    Node& value() const { return *value_ptr; }
  };
  std::vector<Member> members;
  std::vector<Node> items;
};

class Scanner {
 public:
  Scanner(const std::string& text, std::string name) : t_(text), name_(std::move(name)) {}

  Node document() {
    Node n = value(0);
    skip();
    if (i_ != t_.size()) fail("text after the document");
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw f::FieldError(name_, why + " (at byte " + std::to_string(i_) + ")");
  }
  void skip() {
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        ++i_;
      } else if (t_.compare(i_, 2, "//") == 0) {
        while (i_ < t_.size() && t_[i_] != '\n') ++i_;
      } else if (t_.compare(i_, 2, "/*") == 0) {
        const std::size_t e = t_.find("*/", i_ + 2);
        if (e == std::string::npos) fail("unterminated comment");
        i_ = e + 2;
      } else {
        break;
      }
    }
  }
  std::string string_value() {
    std::string out;
    ++i_;  // the quote
    while (i_ < t_.size() && t_[i_] != '"') {
      if (t_[i_] == '\\') {
        if (++i_ >= t_.size()) break;
        const char e = t_[i_];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e;  // ids are plain: enough to compare them
      } else {
        out += t_[i_];
      }
      ++i_;
    }
    if (i_ >= t_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  Node value(int depth) {
    if (depth > f::kMaxDepth) fail("nested too deep");
    skip();
    if (i_ >= t_.size()) fail("unexpected end");
    Node n;
    n.begin = i_;
    const char c = t_[i_];
    if (c == '{' || c == '[') {
      n.kind = c;
      ++i_;
      skip();
      const char close = c == '{' ? '}' : ']';
      if (i_ < t_.size() && t_[i_] == close) {
        ++i_;
      } else {
        for (;;) {
          if (c == '{') {
            skip();
            if (i_ >= t_.size() || t_[i_] != '"') fail("expected a member name");
            Node::Member m;
            m.key_begin = i_;
            m.key = string_value();
            skip();
            if (i_ >= t_.size() || t_[i_] != ':') fail("expected ':'");
            ++i_;
            *m.value_ptr = value(depth + 1);
            n.members.push_back(std::move(m));
          } else {
            n.items.push_back(value(depth + 1));
          }
          skip();
          if (i_ < t_.size() && t_[i_] == ',') {
            ++i_;
            continue;
          }
          if (i_ < t_.size() && t_[i_] == close) {
            ++i_;
            break;
          }
          fail(std::string("expected ',' or '") + close + "'");
        }
      }
    } else if (c == '"') {
      n.kind = '"';
      n.text = string_value();
    } else {
      n.kind = 'v';
      while (i_ < t_.size() && std::string_view(",}]/ \t\r\n").find(t_[i_]) == std::string::npos)
        ++i_;
      if (i_ == n.begin) fail("expected a value");
    }
    n.end = i_;
    return n;
  }

  const std::string& t_;
  std::string name_;
  std::size_t i_ = 0;
};

// One line, with spaces after ':' and ',': how the example config writes small objects.
std::string inline_dump(const json& j) {
  if (j.is_object()) {
    // The order the example config writes them in, then the rest (sorted).
    static const char* const kOrder[] = {"yaw_deg", "pitch_deg", "roll_deg", "native", "angle_deg"};
    std::vector<std::string> keys;
    for (const char* k : kOrder)
      if (j.contains(k)) keys.emplace_back(k);
    for (const auto& [k, v] : j.items())
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    std::string s = "{";
    for (std::size_t i = 0; i < keys.size(); ++i)
      s += (i ? ", " : "") + json(keys[i]).dump() + ": " + inline_dump(j[keys[i]]);
    return s + "}";
  }
  if (j.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + inline_dump(j[i]);
    return s + "]";
  }
  return j.dump();
}

std::size_t column_of(const std::string& text, std::size_t pos) {
  const std::size_t nl = text.rfind('\n', pos == 0 ? 0 : pos - 1);
  return nl == std::string::npos ? pos : pos - nl - 1;
}

}  // namespace

std::string block_text(const json& block, std::size_t indent) {
  const std::string pad(indent + 2, ' ');
  std::string s = "{";
  bool first = true;
  for (const char* key : {"mount", "pan", "tilt", "zoom"}) {
    if (!block.contains(key)) continue;
    s += std::string(first ? "" : ",") + "\n" + pad + "\"" + key + "\": " + inline_dump(block[key]);
    first = false;
  }
  return s + "\n" + std::string(indent, ' ') + "}";
}

std::string splice_calibration(const std::string& text, const std::string& camera_id,
                               const json& block, const std::string& name) {
  const json before = f::parse(text, name, true);
  const Node root = Scanner(text, name).document();
  if (root.kind != '{') throw f::FieldError(name, "must be a JSON object");
  const Node* cameras = nullptr;
  for (const auto& m : root.members)
    if (m.key == "cameras") cameras = &m.value();
  if (!cameras || cameras->kind != '[') throw f::FieldError(name + ": cameras", "missing");
  const Node* camera = nullptr;
  for (const auto& c : cameras->items) {
    if (c.kind != '{') continue;
    for (const auto& m : c.members)
      if (m.key == "id" && m.value().kind == '"' && m.value().text == camera_id) camera = &c;
  }
  if (!camera) throw f::FieldError(name + ": cameras", "no camera with id \"" + camera_id + "\"");
  std::string out = text;
  const Node::Member* existing = nullptr;
  for (const auto& m : camera->members)
    if (m.key == "calibration") existing = &m;
  if (existing) {
    const std::string b = block_text(block, column_of(text, existing->key_begin));
    out.replace(existing->value().begin, existing->value().end - existing->value().begin, b);
  } else if (!camera->members.empty()) {
    const auto& last = camera->members.back();
    const std::size_t indent = column_of(text, last.key_begin);
    out.insert(last.value().end,
               ",\n" + std::string(indent, ' ') + "\"calibration\": " + block_text(block, indent));
  } else {
    out.insert(camera->begin + 1, "\"calibration\": " + block_text(block, 0));
  }
  // The splice must change that block and nothing else.
  json expected = before;
  for (auto& c : expected["cameras"])
    if (c.is_object() && c.value("id", "") == camera_id) c["calibration"] = block;
  if (f::parse(out, name, true) != expected)
    throw std::runtime_error(name + ": internal error: the spliced file does not parse back");
  return out;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
  };
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + p.filename().string() + ".calibrate-XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) fail("cannot create a temporary file beside it");
  bool ok = ::fchmod(fd, exists ? (st.st_mode & 07777) : 0640) == 0;
  if (ok && exists && (st.st_uid != ::geteuid() || st.st_gid != ::getegid())) {
    if (::fchown(fd, st.st_uid, st.st_gid) != 0 && errno != EPERM) ok = false;
  }
  std::size_t done = 0;
  while (ok && done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      ok = false;
    else
      done += static_cast<std::size_t>(n);
  }
  if (ok && ::fsync(fd) != 0) ok = false;
  const int saved = errno;
  if (::close(fd) != 0 && ok) ok = false;
  if (!ok) {
    ::unlink(tmpl.c_str());
    errno = saved;
    fail("cannot write the temporary file");
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmpl.c_str());
    errno = e;
    fail("cannot replace it");
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace ptzcov::calibrate
