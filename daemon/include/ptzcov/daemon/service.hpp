// Service: ptzcovd's logic behind the API: the accepted configuration and density, their
// persistence, the control loop's thread, and the published state that readers and the
// WebSocket stream see.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/daemon/camera_link.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/daemon/service_error.hpp"
#include "ptzcov/daemon/tokens.hpp"

namespace ptzcov::daemon {

// The loop's counters for /metrics.
struct ServiceMetrics {
  std::int64_t iterations = 0;  // completed
  double H = 0.0;               // of the last iteration
  bool converged = false;
  bool paused = false;
  int cameras_total = 0;
  int cameras_online = 0;
  std::int64_t camera_io_errors = 0;    // failed camera calls (reads, moves, connects)
  double last_iteration_seconds = 0.0;  // wall time of the last iteration, settling included
  double compute_seconds_total = 0.0;   // time spent in the coverage core
  std::int64_t iteration_failures = 0;  // iterations that threw (the loop waits and goes on)
  std::int64_t state_saves = 0;
  std::int64_t state_save_errors = 0;
  std::int64_t png_renders = 0;        // PNGs drawn (not those answered from the cache)
  std::int64_t raster_builds = 0;      // JSON rasters computed
  std::int64_t render_cache_hits = 0;  // PNGs answered from the cache
  // Tags (zero without a "tags" section; the finder's counts restart when the section changes).
  int tags_found = 0;
  std::int64_t scans = 0;                 // scans finished or cancelled
  std::int64_t tag_looks = 0;             // snapshots processed by the detection workers
  std::int64_t tag_looks_dropped = 0;     // refused by a full detection queue
  std::int64_t tag_looks_unusable = 0;    // snapshots that did not decode
  double tag_detect_seconds_total = 0.0;  // on the detection workers, off the loop's thread
};

class Service {
 public:
  struct Options {
    std::string config_path;          // the operator's file, re-read by reload(); may be empty
    std::filesystem::path state_dir;  // empty: nothing persists (tests of pure logic only)
    CameraFactory factory = make_camera;
    coverage::EngineOptions engine;
    std::int64_t max_cells = coverage::Grid::kDefaultMaxCells;
    // The tokens that authenticate (--token-file): exactly these, none kept elsewhere, so that a
    // token taken out of the file is refused once set_tokens() or a restart has the new set.
    TokenStore tokens;
    // Saved state that exists but cannot be restored (corrupt current and backup copies, content
    // this version refuses) makes the constructor throw StoreError, changing nothing; without
    // it such files are set aside and the config file's part runs.
    bool require_restore = false;
  };

  // `config_doc` is the document `config` was parsed from (kept to answer GET /config). When
  // the state directory holds accepted changes made against the same file content, they win
  // over it; when the file changed since, the file wins (and that is logged). Throws
  // ConfigError or StoreError when neither gives a usable configuration.
  Service(nlohmann::json config_doc, Options options);
  ~Service();  // stops the loop
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Starts the loop thread. stop() asks it to finish its iteration (camera calls are bounded
  // by their deadlines) and joins it; safe to call twice.
  void start();
  void stop();
  // The loop thread: not started (or stopped), turning (it has shown progress, a turn of its
  // loop, within loop.stall_timeout_s: it turns at least once a second when idle, and an
  // iteration is bounded by its camera deadlines), or stalled (running, but silent for longer:
  // a driver call that ignores its deadline, a deadlock).
  enum class LoopHealth { kNotRunning, kTurning, kStalled };
  LoopHealth loop_health() const;
  // ptzcovd feeds systemd's watchdog only while this holds, so that a hung loop gets the service
  // restarted; GET /health answers 503 while the loop is stalled.
  bool loop_responsive() const { return loop_health() == LoopHealth::kTurning; }

  // ---- reads: any thread, never wait for the loop ------------------------------------------
  // GET /state: the last published state document, serialized once per publication.
  std::shared_ptr<const std::string> state_text() const;
  nlohmann::json state() const;
  // GET /config: the accepted configuration document, without passwords and without "density"
  // (that is /density).
  nlohmann::json config() const;
  nlohmann::json cameras() const;                      // GET /cameras: {"cameras": [...]}
  nlohmann::json camera(const std::string& id) const;  // throws ServiceError kNotFound
  // GET /density: {"base", "gaussians": [{"id", "mean", "sigma", "weight"}],
  //                "events": [{"id", "mean", "sigma", "weight", "ttl_s", "expires_at"}],
  //                "tags": [{"id": "<family>:<id>", "source": "tag", "mean", "sigma", "weight"}]}
  // The tags' components are the cameras' finding: a PUT neither sets nor removes them.
  nlohmann::json density() const;
  // GET /obstacles: {"obstacles": [{"min": [x, y, z], "max": [x, y, z]}, ...]}: the accepted
  // configuration's environment.obstacles (the loop runs on them from its next iteration).
  nlohmann::json obstacles() const;
  // GET /tags: {"tags": [{"family", "id", "size_m", "position", "uncertainty_m", "seen_by",
  // "last_seen_ms"}]}: empty without a "tags" section.
  nlohmann::json tags() const;
  // GET /scan: {"state": "idle" | "pending" | "scanning" | "done" | "cancelled", "cancelling",
  // "views_planned", "views_done", "tags_found", "requested_ms", "started_ms", "finished_ms",
  // "problems": [{"camera", "reason"}]}.
  nlohmann::json scan() const;
  // POST /scan: the loop scans before its next iteration (a scan running goes on), then
  // resumes on the density found; while paused, the scan waits for resume. Throws kConflict
  // without a "tags" section. DELETE /scan: a pending scan is dropped, a running one stops after
  // each camera's view in hand. Both return GET /scan.
  nlohmann::json start_scan();
  nlohmann::json cancel_scan();
  // GET /cameras/{id}/snapshot: the JPEG of the camera's latest look (scan or re-check), as the
  // camera sent it, or with `annotate` its tags outlined in the camera's colour (the dashboard's
  // and the coverage picture's, by the camera's place in the configuration). Throws kNotFound for
  // an unknown camera, kUnavailable before its first look or when that look was not an image.
  std::shared_ptr<const std::string> snapshot(const std::string& camera_id,
                                              bool annotate = false) const;
  // GET /coverage: the owner/quality raster at the measured poses of the last iteration. JSON:
  // {"iteration", "H", "resolution": [nx, ny, nz], "site_resolution", "min", "max",
  //  "camera_ids", "owner": [...], "quality": [...]}
  // cell index = ix + nx * (iy + ny * iz); owner -1 where no camera sees the cell. A site of more
  // than `max_cells` cells is sampled on a coarser grid over the same box: every axis of
  // "site_resolution" divided by the smallest integer factor f that fits (ceil(n / f) cells), so
  // that the document stays bounded whatever the site; H is that grid's. Throws kInvalid when
  // max_cells < 1, kUnavailable before an iteration with a camera online.
  static constexpr std::int64_t kDefaultMaxRasterCells = 1'000'000;
  nlohmann::json coverage(std::int64_t max_cells = kDefaultMaxRasterCells) const;
  // The picture of the last publication, width_px (64..4096) wide: drawn once per publication
  // and width (the last few widths are kept), so identical requests get the same bytes. Throws
  // kInvalid / kUnavailable / kRender.
  std::shared_ptr<const std::string> coverage_png(int width_px) const;
  // The same when already drawn for the current publication, else null: never draws, never
  // waits for a drawing. Throws kInvalid for a bad width.
  std::shared_ptr<const std::string> cached_coverage_png(int width_px) const;
  ServiceMetrics metrics() const;
  ApiConfig api_config() const;  // as accepted at start (listener changes apply at restart)
  std::optional<Role> authenticate(std::string_view bearer_token) const;
  bool has_tokens() const;
  // SIGHUP: the token file's new set replaces the running one; a token no longer in it is
  // refused from the next request on (a stream already open stays open).
  void set_tokens(TokenStore tokens);

  // ---- writes: validated, persisted, then applied by the loop at its next iteration --------
  // Each throws ServiceError (naming the field) and changes nothing when the request is bad,
  // and returns only once the change is durable in the state directory.
  // PUT /config: a whole configuration document, as in the config file. Cameras given without
  // "password" keep the stored one when their id and url are unchanged. "density", if present,
  // replaces the density. Returns the new GET /config.
  nlohmann::json put_config(const nlohmann::json& doc);
  nlohmann::json add_camera(const nlohmann::json& camera);  // POST /cameras; 409 on a taken id
  nlohmann::json put_camera(const std::string& id, const nlohmann::json& camera);
  void delete_camera(const std::string& id);
  // PUT /density: {"base", "gaussians": [{"mean", "sigma", "weight", optional "id"}]}; events
  // are kept. Returns the new GET /density.
  nlohmann::json put_density(const nlohmann::json& doc);
  nlohmann::json add_gaussian(const nlohmann::json& gaussian);  // returns it with its "id"
  void delete_gaussian(const std::string& id);
  // POST /events: {"position", "weight", "sigma", "ttl_s"}: a Gaussian that expires by itself.
  nlohmann::json add_event(const nlohmann::json& event);  // returns it with "id", "expires_at"
  // PUT /obstacles: {"obstacles": [...]} replaces environment.obstacles in the accepted
  // configuration (a configuration change: saved with it, a new config_revision, the loop
  // wakes). Refused, naming the field: a bad box, more than DaemonConfig::kMaxObstacles, a
  // camera inside a box, boxes covering every cell. Returns the new GET /obstacles.
  nlohmann::json put_obstacles(const nlohmann::json& doc);
  void pause();
  void resume();
  void step();  // one iteration while paused (ignored when running)
  // SIGHUP: re-read the config file; the file replaces the accepted configuration. Throws
  // ConfigError and keeps the running configuration when the file is bad.
  void reload();

  // ---- stream -------------------------------------------------------------------------------
  // Messages are JSON text: {"type": "state", "state": {...}} first (delivered through
  // `initial`, atomically with the subscription, so no publication is missed or repeated), then
  // {"type": "iteration", "state": {...}} after each iteration, {"type": "camera", "id",
  // "status", "error", "iteration"} when a camera goes online or offline, {"type": "density",
  // "density": {...}} and {"type": "config", "config": {...}} when those change, and after a
  // config message {"type": "obstacles", "revision", "obstacles": [...]} when the obstacles did.
  // The callback runs on the loop's thread (or a writer's) and must not block: queue the message
  // and return. It may be called until unsubscribe() returns, so whatever it touches must outlive
  // that; for that unsubscribe() waits for a delivery in flight, so it must not be called while
  // holding a lock the callback takes.
  using Subscriber = std::function<void(std::shared_ptr<const std::string> message)>;
  std::uint64_t subscribe(Subscriber on_message, std::shared_ptr<const std::string>& initial);
  void unsubscribe(std::uint64_t id);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptzcov::daemon
