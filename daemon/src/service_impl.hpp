// Service::Impl: the service's state, shared by the request side (service.cpp) and the loop's
// thread (service_loop.cpp).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/daemon/accepted_state.hpp"
#include "ptzcov/daemon/control_loop.hpp"
#include "ptzcov/daemon/density_book.hpp"
#include "ptzcov/daemon/service.hpp"
#include "ptzcov/daemon/state_document.hpp"
#include "ptzcov/daemon/state_store.hpp"
#include "tag_work.hpp"

namespace ptzcov::daemon {

// The stream's message types ({"type": ...}); see Service::subscribe.
enum class MessageType {
  kState,
  kIteration,
  kControl,
  kCamera,
  kDensity,
  kConfig,
  kLoopError,
  kTags,
  kScan,
  kObstacles,
};
const char* to_string(MessageType type) noexcept;

// A stream message: {"type": type} with `fields` merged in, serialized once for every client.
std::shared_ptr<const std::string> stream_message(MessageType type, nlohmann::json fields);

// What a publication of the state announces.
enum class Publication {
  kInitial,    // the state before any iteration: installed for readers, not streamed
  kIteration,  // after an iteration: camera status changes, then an "iteration" message
  kControl,    // pause/resume took effect: a "control" message with "paused"
  kLoopError,  // an iteration failed: a "loop_error" message with the error and the state
};

// What readers see: immutable once published.
struct Snapshot {
  nlohmann::json state;
  std::shared_ptr<const std::string> state_text;
  std::shared_ptr<const coverage::Site> site;  // null before the first iteration
  coverage::Model model;
  std::vector<coverage::Camera> cameras;  // online, at their measured poses
  std::vector<std::string> camera_ids;
};

struct Service::Impl {
  Impl(Options o, std::optional<StateStore> state_store, AcceptedState initial)
      : options(std::move(o)),
        store(std::move(state_store)),
        accepted(std::move(initial)),
        raster_engine({.threads = 1}) {}

  // ---- request side (service.cpp) ----
  AcceptedState accepted_copy() const;
  // Saves and installs; throws ServiceError kStorage when the state cannot be made durable.
  void commit(AcceptedState next, bool config_changed, bool density_changed);
  void save_accepted(const AcceptedState& a);
  // A write: `edit` changes a copy of the accepted state (throwing ServiceError to refuse), which
  // is then committed. One writer at a time.
  template <class Edit>
  void write(bool config_changed, bool density_changed, Edit&& edit) {
    std::lock_guard w(write_mutex);
    AcceptedState next = accepted_copy();
    edit(next);
    commit(std::move(next), config_changed, density_changed);
  }

  // ---- loop side (service_loop.cpp) ----
  void run(std::int64_t seen_config_revision, std::int64_t seen_density_revision);
  void expire_events();  // drops ended events, saved and announced like any density change
  // Installs the state built from `report` (null: nothing has run) as the snapshot and sends
  // the stream its messages: camera status changes, then {"type": kind, "state"}.
  void publish(const IterationReport* report, const DaemonConfig& config, const ControlLoop* loop,
               Publication kind);
  void broadcast(std::shared_ptr<const std::string> message);
  // Builds the message under delivery_mutex, then sends it: of two such messages, the one built
  // later is delivered later. A document read from state other threads change (the scan's
  // progress, advanced by every camera's thread at once) needs this; a prebuilt one does not.
  void broadcast_built(const std::function<std::shared_ptr<const std::string>()>& build);
  // The loop's tag work (service_tags.cpp): the scan, which the loop waits for; the operators'
  // density with the tags' components added; the stream's "tags" and "scan" messages.
  void scan_tags();
  coverage::Density with_tags(coverage::Density density) const;
  void announce_tags();
  void announce_scan();
  // Calls every target with every message, in order; the caller holds delivery_mutex.
  void call_subscribers(const std::vector<Subscriber>& targets,
                        const std::vector<std::shared_ptr<const std::string>>& messages);

  Options options;
  std::optional<StateStore> store;
  ApiConfig api_at_start;

  // Lock order: a thread holding one of these mutexes takes only those below it,
  //   write_mutex > delivery_mutex > mutex > snapshot_mutex > raster_mutex > picture_mutex,
  // and calls subscribers only under delivery_mutex with nothing below it held. ThreadSanitizer's
  // lock-order check holds the code to it in CI.
  // - A writer: write_mutex, then mutex (copy, install), then delivery_mutex > snapshot_mutex
  //   (broadcast), each released before the next but write_mutex.
  // - The loop: mutex for its decisions, released before it iterates or publishes; publishing
  //   takes delivery_mutex first and builds the state under it (> mutex for the flags, then
  //   snapshot_mutex), so a state and a scan message reach subscribers in the order they were read.
  // - Readers: one of mutex, snapshot_mutex or raster_mutex alone (the last with picture_mutex).
  mutable std::mutex write_mutex;  // one writer at a time: validate, save, install
  mutable std::mutex mutex;        // accepted, control flags
  std::condition_variable wake;
  AcceptedState accepted;
  bool paused = false;
  std::string loop_error;  // the last iteration's failure (StateFlags::loop_error)
  std::int64_t loop_failures = 0;
  std::string loop_error_since;
  int step_requests = 0;
  bool stopping = false;
  std::int64_t publications = 0;  // the state_revision of the last published state

  mutable std::mutex delivery_mutex;                 // publications reach subscribers in order
  std::atomic<std::thread::id> delivering_thread{};  // the one calling subscribers, if any
  mutable std::mutex snapshot_mutex;                 // snapshot, subscribers, metrics
  std::shared_ptr<const Snapshot> snapshot;
  std::map<std::uint64_t, Subscriber> subscribers;
  std::uint64_t next_subscriber = 1;
  ServiceMetrics metrics;

  // The finder, the scan and the tag documents. Its lock and the finder's are taken with none
  // of the above held (they come last in the lock order).
  TagWork tags;

  std::unique_ptr<ControlLoop> loop;
  std::thread thread;
  // Steady-clock ticks of the loop thread's last turn; 0 while it is not running.
  std::atomic<std::int64_t> heartbeat{0};
  std::atomic<double> stall_limit_s{0.0};
  void beat() noexcept;

  // Taken alone, by authentication and by set_tokens(); the set is swapped, never edited.
  mutable std::mutex tokens_mutex;
  std::shared_ptr<const TokenStore> tokens;

  mutable std::mutex raster_mutex;
  mutable coverage::Engine raster_engine;

  // The last publication's PNGs, by width (the most recently drawn last). Below raster_mutex in
  // the lock order; held only to look up or store.
  struct Picture {
    int width_px;
    std::shared_ptr<const std::string> png;
  };
  static constexpr std::size_t kPicturesKept = 4;
  mutable std::mutex picture_mutex;
  mutable std::weak_ptr<const Snapshot> pictured;  // the publication the pictures show
  mutable std::vector<Picture> pictures;
  // The PNG drawn for `snap` at that width, counted as a cache hit; null when there is none.
  std::shared_ptr<const std::string> picture(const std::shared_ptr<const Snapshot>& snap,
                                             int width_px) const;
  void keep_picture(const std::shared_ptr<const Snapshot>& snap, int width_px,
                    std::shared_ptr<const std::string> png) const;
  mutable std::atomic<std::int64_t> png_renders{0}, raster_builds{0}, render_cache_hits{0};
};

}  // namespace ptzcov::daemon
