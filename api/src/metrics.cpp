#include "metrics.hpp"

#include <charconv>
#include <cmath>

namespace ptzcov::api {

namespace {

std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

std::string label_value(std::string_view v) {
  std::string out;
  for (const char c : v) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

void family(std::string& out, std::string_view name, std::string_view type, std::string_view help) {
  out.append("# HELP ").append(name).append(" ").append(help).append("\n");
  out.append("# TYPE ").append(name).append(" ").append(type).append("\n");
}

void sample(std::string& out, std::string_view name, double value) {
  out.append(name).append(" ").append(number(value)).append("\n");
}

std::string_view bounded_method(std::string_view m) noexcept {
  for (const std::string_view known :
       {"GET", "HEAD", "POST", "PUT", "DELETE", "PATCH", "OPTIONS"}) {
    if (m == known) return known;
  }
  return "OTHER";
}

}  // namespace

void ServerStats::record_request(std::string_view method, std::string_view route, int status,
                                 double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{std::string(bounded_method(method)), std::string(route), status}];
  auto& h = durations_[std::string(route)];
  for (std::size_t i = 0; i < kBuckets.size(); ++i) {
    if (seconds <= kBuckets[i]) {
      ++h.counts[i];
      break;
    }
  }
  h.sum += seconds;
  ++h.count;
}

std::string ServerStats::exposition(const daemon::ServiceMetrics& s,
                                    const RenderCounts& renders) const {
  std::string out;
  out.reserve(8192);
  const auto counter = [&](std::string_view name, std::string_view help, double v) {
    family(out, name, "counter", help);
    sample(out, name, v);
  };
  const auto gauge = [&](std::string_view name, std::string_view help, double v) {
    family(out, name, "gauge", help);
    sample(out, name, v);
  };
  counter("ptzcov_iterations_total", "Completed control-loop iterations.",
          static_cast<double>(s.iterations));
  gauge("ptzcov_coverage_H", "Coverage objective H of the last iteration.", s.H);
  gauge("ptzcov_converged", "1 when the loop is at rest (every target within tolerance).",
        s.converged ? 1 : 0);
  gauge("ptzcov_paused", "1 when the loop is paused.", s.paused ? 1 : 0);
  gauge("ptzcov_cameras_total", "Configured cameras.", s.cameras_total);
  gauge("ptzcov_cameras_online", "Cameras answering.", s.cameras_online);
  counter("ptzcov_camera_io_errors_total", "Failed camera calls (reads, moves, connects).",
          static_cast<double>(s.camera_io_errors));
  gauge("ptzcov_last_iteration_seconds", "Wall time of the last iteration, settling included.",
        s.last_iteration_seconds);
  counter("ptzcov_iteration_failures_total",
          "Iterations that failed (the state's loop_error says why; the loop goes on).",
          static_cast<double>(s.iteration_failures));
  counter("ptzcov_compute_seconds_total", "Time spent in the coverage core.",
          s.compute_seconds_total);
  counter("ptzcov_state_saves_total", "State files written.", static_cast<double>(s.state_saves));
  counter("ptzcov_state_save_errors_total", "State files that could not be written.",
          static_cast<double>(s.state_save_errors));
  family(out, "ptzcov_renders_total", "counter",
         "Coverage renders computed: PNG pictures drawn and JSON rasters built.");
  out.append("ptzcov_renders_total{format=\"png\"} ")
      .append(std::to_string(s.png_renders))
      .append("\n");
  out.append("ptzcov_renders_total{format=\"json\"} ")
      .append(std::to_string(s.raster_builds))
      .append("\n");
  counter("ptzcov_render_cache_hits_total",
          "PNG requests answered with the picture already drawn for the publication.",
          static_cast<double>(s.render_cache_hits));
  gauge("ptzcov_render_requests_pending",
        "/coverage requests waiting for a render or joined to one in progress.", renders.pending);
  counter("ptzcov_renders_refused_total",
          "/coverage requests refused (503) for a full render queue.",
          static_cast<double>(renders.refused));

  gauge("ptzcov_tags_found", "AprilTags the cameras found and keep.", s.tags_found);
  counter("ptzcov_scans_total", "Tag scans finished or cancelled.", static_cast<double>(s.scans));
  counter("ptzcov_tag_looks_total", "Snapshots processed by the tag detection workers.",
          static_cast<double>(s.tag_looks));
  counter("ptzcov_tag_looks_dropped_total",
          "Snapshots dropped for a full detection queue (the workers fall behind).",
          static_cast<double>(s.tag_looks_dropped));
  counter("ptzcov_tag_looks_unusable_total", "Snapshots that did not decode as an image.",
          static_cast<double>(s.tag_looks_unusable));
  counter("ptzcov_tag_detect_seconds_total",
          "Time the detection workers spent decoding, detecting and localising (off the loop).",
          s.tag_detect_seconds_total);

  gauge("ptzcov_http_connections", "Open HTTP and WebSocket connections.", connections.load());
  counter("ptzcov_http_connections_refused_total", "Connections refused at max_connections.",
          static_cast<double>(connections_refused.load()));
  gauge("ptzcov_websocket_clients", "Connected /api/v1/stream clients.", websocket_clients.load());
  counter("ptzcov_websocket_dropped_total",
          "Stream clients dropped for falling more than ws_max_queue messages behind.",
          static_cast<double>(websocket_dropped.load()));

  std::lock_guard lock(mutex_);
  family(out, "ptzcov_http_requests_total", "counter", "HTTP requests answered.");
  for (const auto& [key, n] : requests_) {
    const auto& [method, route, status] = key;
    out.append("ptzcov_http_requests_total{method=\"")
        .append(label_value(method))
        .append("\",route=\"")
        .append(label_value(route))
        .append("\",status=\"")
        .append(std::to_string(status))
        .append("\"} ")
        .append(std::to_string(n))
        .append("\n");
  }
  family(out, "ptzcov_http_request_duration_seconds", "histogram",
         "Time from a complete request to its response ready to send.");
  for (const auto& [route, h] : durations_) {
    const std::string prefix =
        "ptzcov_http_request_duration_seconds_bucket{route=\"" + label_value(route) + "\",le=\"";
    std::int64_t cumulative = 0;
    for (std::size_t i = 0; i < kBuckets.size(); ++i) {
      cumulative += h.counts[i];
      out.append(prefix)
          .append(number(kBuckets[i]))
          .append("\"} ")
          .append(std::to_string(cumulative))
          .append("\n");
    }
    out.append(prefix).append("+Inf\"} ").append(std::to_string(h.count)).append("\n");
    const std::string labels = "{route=\"" + label_value(route) + "\"} ";
    out.append("ptzcov_http_request_duration_seconds_sum")
        .append(labels)
        .append(number(h.sum))
        .append("\n");
    out.append("ptzcov_http_request_duration_seconds_count")
        .append(labels)
        .append(std::to_string(h.count))
        .append("\n");
  }
  return out;
}

}  // namespace ptzcov::api
