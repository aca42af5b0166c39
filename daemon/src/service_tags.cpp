// The loop thread's tag work: scanning, the tag-driven density, and the stream's tag messages.
#include "ptzcov/daemon/log.hpp"
#include "service_impl.hpp"

namespace ptzcov::daemon {

void Service::Impl::scan_tags() {
  const std::shared_ptr<TagFinder> finder = tags.finder();
  if (!finder) return;
  tags.begin_scan(unix_ms_now());
  log_info("scan: started");
  announce_scan();
  // Each look and each view is progress: the heartbeat goes on through a scan however long it
  // is, since every view is bounded by the camera deadlines.
  const auto clock = [this] {
    beat();
    return unix_ms_now();
  };
  const auto on_view = [this] {
    beat();
    announce_scan();
  };
  const LookReport report =
      loop->scan(*finder, tags.config(), tags.progress(), tags.cancel_flag(), clock, on_view);
  finder->drain();  // the detections of the last views belong to the scan's outcome
  beat();
  tags.end_scan(report, unix_ms_now());
  const nlohmann::json doc = tags.scan_document();
  log_info("scan: " + doc["state"].get<std::string>() + ", " +
           std::to_string(doc["views_done"].get<int>()) + " of " +
           std::to_string(doc["views_planned"].get<int>()) + " views, " +
           std::to_string(doc["tags_found"].get<int>()) + " tags");
  for (const auto& p : report.problems) log_warning("scan: camera " + p.camera + ": " + p.reason);
  announce_scan();
}

coverage::Density Service::Impl::with_tags(coverage::Density density) const {
  for (auto& g : tags.components(3)) density.gaussians.push_back(std::move(g));
  return density;
}

void Service::Impl::announce_tags() {
  broadcast_built([this] {
    return stream_message(MessageType::kTags, {{"tags", tags.tags_list()}});
  });
}

void Service::Impl::announce_scan() {
  broadcast_built([this] {
    return stream_message(MessageType::kScan, {{"scan", tags.scan_document()}});
  });
}

}  // namespace ptzcov::daemon
