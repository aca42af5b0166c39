// The service's loop thread: waits for work, applies accepted changes, iterates, publishes.
#include <algorithm>
#include <chrono>

#include "ptzcov/daemon/log.hpp"
#include "ptzcov/drivers/printable.hpp"
#include "service_impl.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

SteadyClock::duration seconds(double s) {
  return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}

// The longest an idle loop waits between turns, so that its heartbeat keeps coming well
// inside the stall limit.
SteadyClock::duration heartbeat_period(double stall_limit_s) {
  return std::min<SteadyClock::duration>(std::chrono::seconds(1), seconds(stall_limit_s / 4));
}

}  // namespace

void Service::start() {
  Impl& s = *impl_;
  if (s.thread.joinable()) return;
  std::int64_t config_revision = 0, density_revision = 0;
  std::optional<DaemonConfig> config;
  {
    std::lock_guard lock(s.mutex);
    s.stopping = false;
    config = s.accepted.config.config();
    config->density = s.accepted.density.effective();
    config_revision = s.accepted.config_revision;
    density_revision = s.accepted.density_revision;
  }
  s.stall_limit_s.store(config->loop.stall_limit_s());
  s.tags.configure(config->tags);
  config->density = s.with_tags(std::move(config->density));
  s.loop = std::make_unique<ControlLoop>(std::move(*config), s.options.factory, s.options.engine);
  s.beat();
  s.thread = std::thread(
      [&s, config_revision, density_revision] { s.run(config_revision, density_revision); });
}

void Service::stop() {
  Impl& s = *impl_;
  {
    std::lock_guard lock(s.mutex);
    s.stopping = true;
    s.wake.notify_all();
  }
  if (s.loop) s.loop->cancel();
  (void)s.tags.cancel_scan();  // a scan's cameras finish the view in hand
  if (s.thread.joinable()) s.thread.join();
  s.heartbeat.store(0);
}

Service::LoopHealth Service::loop_health() const {
  const std::int64_t last = impl_->heartbeat.load();
  if (last == 0) return LoopHealth::kNotRunning;
  const auto age = SteadyClock::now() - SteadyClock::time_point(SteadyClock::duration(last));
  return age <= seconds(impl_->stall_limit_s.load()) ? LoopHealth::kTurning : LoopHealth::kStalled;
}

void Service::Impl::beat() noexcept {
  heartbeat.store(SteadyClock::now().time_since_epoch().count());
}

void Service::Impl::expire_events() {
  std::lock_guard w(write_mutex);
  AcceptedState next = accepted_copy();
  if (!next.density.expire(unix_ms_now())) return;
  try {
    commit(std::move(next), false, true);
  } catch (const ServiceError& e) {
    // Not saved: the expired events stay in the file and are dropped again when it is loaded.
    std::lock_guard lock(mutex);
    accepted.density.expire(unix_ms_now());
    ++accepted.density_revision;
  }
}

void Service::Impl::run(std::int64_t seen_config, std::int64_t seen_density) {
  bool at_rest = false;
  bool published_paused = false;
  SteadyClock::time_point next_due = SteadyClock::now();
  SteadyClock::time_point next_look = SteadyClock::now();
  std::uint64_t seen_tags = 0;  // the finder's revision the loop's density has
  std::shared_ptr<const TagFinder> seen_finder = tags.finder();
  if (seen_finder) seen_tags = seen_finder->revision();
  std::optional<IterationReport> last;
  while (true) {
    beat();
    expire_events();
    // The tags' side, decided with none of the service's locks held (TagWork's come last).
    const std::shared_ptr<TagFinder> finder = tags.finder();
    if (finder) finder->forget(unix_ms_now());
    const bool tags_changed = finder != seen_finder || (finder && finder->revision() != seen_tags);
    const bool scan_due = tags.scan_pending();
    const double recheck_s = tags.config().recheck_period_s;
    const bool look_due =
        finder && recheck_s > 0.0 && at_rest && SteadyClock::now() >= next_look && !scan_due;
    std::optional<DaemonConfig> config;
    std::optional<coverage::Density> density;
    bool config_changed = false, density_changed = false, paused_now = false;
    {
      std::unique_lock lock(mutex);
      if (stopping) return;
      paused_now = paused;
      if (paused != published_paused) {
        published_paused = paused;
        lock.unlock();
        publish(last ? &*last : nullptr, loop->config(), loop.get(), Publication::kControl);
        continue;
      }
      config_changed = accepted.config_revision != seen_config;
      density_changed = accepted.density_revision != seen_density;
      bool go = false;
      if (paused) {
        if (step_requests > 0) {
          --step_requests;
          go = true;
        }
      } else {
        go = config_changed || density_changed || tags_changed || scan_due || look_due ||
             !at_rest || SteadyClock::now() >= next_due;
      }
      if (!go) {
        SteadyClock::time_point until =
            std::min(paused ? SteadyClock::time_point::max() : next_due,
                     SteadyClock::now() + heartbeat_period(stall_limit_s.load()));
        if (finder && recheck_s > 0.0 && !paused) until = std::min(until, next_look);
        if (const auto expiry = accepted.density.next_expiry_ms()) {
          const auto in =
              std::chrono::milliseconds(std::max<std::int64_t>(0, *expiry - unix_ms_now()));
          until = std::min(until, SteadyClock::now() + in + std::chrono::milliseconds(1));
        }
        wake.wait_until(lock, until);
        continue;
      }
      if (config_changed) {
        config = accepted.config.config();
        seen_config = accepted.config_revision;
      }
      if (config_changed || density_changed || tags_changed || scan_due) {
        density = accepted.density.effective();
        seen_density = accepted.density_revision;
      }
    }
    try {
      if (config_changed) {
        stall_limit_s.store(config->loop.stall_limit_s());
        tags.configure(config->tags);
        config->density = with_tags(std::move(*density));
        density.reset();
        loop->reconfigure(std::move(*config), options.factory);
        last.reset();  // its cameras may no longer be the configured ones
      }
      // The loop waits for the scan: the law runs on the density the scan found.
      if (scan_due && !paused_now) scan_tags();
      if (look_due) {
        tags.note_look(loop->look(*finder, unix_ms_now()));
        next_look = SteadyClock::now() + seconds(recheck_s);
      }
      const std::shared_ptr<TagFinder> now_finder = tags.finder();
      const std::uint64_t now_tags = now_finder ? now_finder->revision() : 0;
      if (now_finder != seen_finder || now_tags != seen_tags) {
        seen_finder = now_finder;
        seen_tags = now_tags;
        announce_tags();
        if (!density) {
          std::lock_guard lock(mutex);
          density = accepted.density.effective();
          seen_density = accepted.density_revision;
        }
      }
      if (density) loop->set_density(with_tags(std::move(*density)));
      if (look_due && !density) {
        // Nothing changed: the cameras stay at rest and the iteration below is not needed.
        continue;
      }
      IterationReport report = loop->step();
      last = std::move(report);
      {
        std::lock_guard lock(mutex);
        loop_error.clear();
        loop_failures = 0;
        loop_error_since.clear();
      }
      publish(&*last, loop->config(), loop.get(), Publication::kIteration);
      const LoopConfig& lc = loop->config().loop;
      at_rest = last->converged || last->model_cameras.empty();
      next_due = SteadyClock::now() + seconds(last->model_cameras.empty()
                                                  ? std::min(lc.rest_poll_s, lc.retry_min_s)
                                                  : lc.rest_poll_s);
    } catch (const std::exception& e) {
      // The loop must outlive anything one iteration meets; say so everywhere a user looks (the
      // state, the stream, the metrics), wait a little and go on.
      log_error(std::string("iteration failed: ") + e.what());
      {
        std::lock_guard lock(mutex);
        if (loop_failures++ == 0) loop_error_since = utc_timestamp_now();
        loop_error = drivers::printable(e.what());
      }
      {
        std::lock_guard lock(snapshot_mutex);
        ++metrics.iteration_failures;
      }
      publish(last ? &*last : nullptr, loop->config(), loop.get(), Publication::kLoopError);
      at_rest = true;
      next_due = SteadyClock::now() + seconds(loop->config().loop.rest_poll_s);
    }
  }
}

void Service::Impl::publish(const IterationReport* report, const DaemonConfig& config,
                            const ControlLoop* control_loop, Publication kind) {
  // Held from the first read: the state's revision, tags and scan are read in delivery order.
  std::lock_guard order(delivery_mutex);
  StateFlags flags;
  {
    std::lock_guard lock(mutex);
    flags.paused = paused;
    flags.loop_error = loop_error;
    flags.loop_failures = loop_failures;
    flags.loop_error_since = loop_error_since;
    flags.config_revision = accepted.config_revision;
    flags.density_revision = accepted.density_revision;
    flags.state_revision = ++publications;
  }
  auto snap = std::make_shared<Snapshot>();
  snap->state = state_document(config, report, flags);
  snap->state["tags"] = tags.tags_list();
  snap->state["scan"] = tags.scan_document();
  const auto snapshot_errors = tags.camera_problems();
  for (auto& c : snap->state["cameras"]) {
    const auto it = snapshot_errors.find(c["id"].get<std::string>());
    c["snapshot_error"] = it == snapshot_errors.end() ? json(nullptr) : json(it->second);
  }
  snap->state_text = std::make_shared<const std::string>(snap->state.dump());
  snap->model = config.model;
  if (control_loop && report) {
    snap->site = control_loop->shared_site();
    snap->cameras = report->model_cameras;
    snap->camera_ids = report->model_camera_ids;
  }
  std::vector<std::shared_ptr<const std::string>> messages;
  if (report && kind == Publication::kIteration) {
    for (const CameraReport& c : report->cameras) {
      if (!c.status_changed) continue;
      if (c.online) {
        log_info("camera " + c.id + " online");
      } else {
        log_warning("camera " + c.id + " offline: " + c.last_error);
      }
      messages.push_back(
          stream_message(MessageType::kCamera, {{"id", c.id},
                                                {"status", c.online ? "online" : "offline"},
                                                {"error", c.last_error},
                                                {"iteration", report->iteration}}));
    }
  }
  if (kind == Publication::kIteration) {
    messages.push_back(stream_message(MessageType::kIteration, {{"state", snap->state}}));
  } else if (kind == Publication::kLoopError) {
    messages.push_back(stream_message(
        MessageType::kLoopError, {{"error", snap->state["loop_error"]}, {"state", snap->state}}));
  } else if (kind == Publication::kControl) {
    messages.push_back(
        stream_message(MessageType::kControl, {{"state", snap->state}, {"paused", flags.paused}}));
  }

  std::vector<Subscriber> targets;
  {
    std::lock_guard lock(snapshot_mutex);
    snapshot = std::move(snap);
    if (report) {
      metrics.iterations = report->iteration;
      metrics.H = report->H;
      metrics.converged = report->converged;
      metrics.cameras_total = static_cast<int>(report->cameras.size());
      metrics.cameras_online =
          static_cast<int>(std::count_if(report->cameras.begin(), report->cameras.end(),
                                         [](const CameraReport& c) { return c.online; }));
      std::int64_t errors = 0;
      for (const auto& c : report->cameras) errors += c.io_errors;
      metrics.camera_io_errors = std::max(metrics.camera_io_errors, errors);
      if (kind == Publication::kIteration) {
        metrics.last_iteration_seconds = report->seconds;
        metrics.compute_seconds_total += report->compute_seconds;
      }
    } else {
      metrics.cameras_total = static_cast<int>(config.cameras.size());
    }
    metrics.paused = flags.paused;
    for (const auto& [id, s] : subscribers) targets.push_back(s);
  }
  call_subscribers(targets, messages);
}

void Service::Impl::broadcast(std::shared_ptr<const std::string> text) {
  broadcast_built([&text] { return std::move(text); });
}

void Service::Impl::broadcast_built(
    const std::function<std::shared_ptr<const std::string>()>& build) {
  std::lock_guard order(delivery_mutex);
  std::shared_ptr<const std::string> text = build();
  std::vector<Subscriber> targets;
  {
    std::lock_guard lock(snapshot_mutex);
    for (const auto& [id, s] : subscribers) targets.push_back(s);
  }
  call_subscribers(targets, {std::move(text)});
}

const char* to_string(MessageType type) noexcept {
  switch (type) {
    case MessageType::kState:
      return "state";
    case MessageType::kIteration:
      return "iteration";
    case MessageType::kControl:
      return "control";
    case MessageType::kCamera:
      return "camera";
    case MessageType::kDensity:
      return "density";
    case MessageType::kConfig:
      return "config";
    case MessageType::kLoopError:
      return "loop_error";
    case MessageType::kTags:
      return "tags";
    case MessageType::kScan:
      return "scan";
    case MessageType::kObstacles:
      return "obstacles";
  }
  return "state";
}

std::shared_ptr<const std::string> stream_message(MessageType type, json fields) {
  json message = {{"type", to_string(type)}};
  message.update(fields);
  return std::make_shared<const std::string>(message.dump());
}

void Service::Impl::call_subscribers(
    const std::vector<Subscriber>& targets,
    const std::vector<std::shared_ptr<const std::string>>& messages) {
  delivering_thread.store(std::this_thread::get_id());
  for (const auto& m : messages)
    for (const auto& s : targets) s(m);
  delivering_thread.store(std::thread::id());
}

}  // namespace ptzcov::daemon
