// Service::Impl: the service's state, shared by the request side (service.cpp) and the loop's
// thread (service_loop.cpp).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/daemon/control_loop.hpp"
#include "ptzcov/daemon/density_book.hpp"
#include "ptzcov/daemon/service.hpp"
#include "ptzcov/daemon/state_document.hpp"
#include "ptzcov/daemon/state_store.hpp"

namespace ptzcov::daemon {

// What readers see: immutable once published.
struct Snapshot {
  nlohmann::json state;
  std::shared_ptr<const std::string> state_text;
  std::shared_ptr<const coverage::Site> site;  // null before the first iteration
  coverage::Model model;
  std::vector<coverage::Camera> cameras;  // online, at their measured poses
  std::vector<std::string> camera_ids;
};

// The accepted configuration: what the API changed, as persisted.
struct Accepted {
  nlohmann::json config_doc;           // with passwords, without "density"
  std::optional<DaemonConfig> config;  // parsed from config_doc (always set); density unused
  DensityBook density;
  std::string config_source;   // fingerprint of the file's configuration it derives from
  std::string density_source;  // ... and of the file's density
  std::int64_t config_revision = 1;
  std::int64_t density_revision = 1;
};

struct Service::Impl {
  explicit Impl(Options o) : options(std::move(o)), raster_engine({.threads = 1}) {}

  // ---- request side (service.cpp) ----
  Accepted accepted_copy() const;
  // Validates a configuration document (without density) into a DaemonConfig; throws
  // ServiceError naming the field (with `strip_prefix` removed, for single-camera requests).
  DaemonConfig validate_config(const nlohmann::json& config_doc,
                               const std::string& strip_prefix = {}) const;
  // Saves and installs; throws ServiceError 503 when the state cannot be made durable.
  void commit(Accepted next, bool config_changed, bool density_changed);
  void save_accepted(const Accepted& a, bool config, bool density);

  // ---- loop side (service_loop.cpp) ----
  void run(std::int64_t seen_config_revision, std::int64_t seen_density_revision);
  void expire_events();  // drops ended events, saved and announced like any density change
  // Installs the state built from `report` (null: nothing has run) as the snapshot and sends
  // the stream its messages: camera status changes, then {"type": kind, "state"}.
  void publish(const IterationReport* report, const DaemonConfig& config, const ControlLoop* loop,
               const char* kind);
  void broadcast(const nlohmann::json& message);

  Options options;
  std::optional<StateStore> store;
  ApiConfig api_at_start;

  mutable std::mutex write_mutex;  // one writer at a time: validate, save, install
  mutable std::mutex mutex;        // accepted, control flags
  std::condition_variable wake;
  Accepted accepted;
  TokenStore tokens;
  bool paused = false;
  int step_requests = 0;
  bool stopping = false;
  std::int64_t publications = 0;  // the state_revision of the last published state

  mutable std::mutex delivery_mutex;  // publications reach subscribers in order
  mutable std::mutex snapshot_mutex;  // snapshot, subscribers, metrics
  std::shared_ptr<const Snapshot> snapshot;
  std::map<std::uint64_t, Subscriber> subscribers;
  std::uint64_t next_subscriber = 1;
  ServiceMetrics metrics;
  std::vector<bool> last_online;  // per camera, to tell status changes

  std::unique_ptr<ControlLoop> loop;
  std::thread thread;

  mutable std::mutex raster_mutex;
  mutable coverage::Engine raster_engine;
};

std::string fingerprint(const nlohmann::json& doc);

}  // namespace ptzcov::daemon
