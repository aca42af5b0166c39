#include "ptzcov/daemon/service.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ptzcov/daemon/log.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/render/render.hpp"
#include "ptzcov/vision/annotate.hpp"
#include "service_impl.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

constexpr const char* kLegacyTokensDoc = "tokens";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(std::vector<ConfigProblem>{{path, "cannot read"}});
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What a density may hold on the site the state runs.
DensityLimits site_limits(const AcceptedState& a) {
  return DensityLimits::of(a.config.config().grid);
}

json shown_density(const DensityBook& book) {
  json d = book.to_json();
  d.erase("next_id");
  return d;
}

// The service's state at start: the file's, with what the state directory kept. Saved state
// that cannot be restored refuses the start when `require_restore`; else it is set aside (kept
// as evidence, out of the way of the next save) and the file's part runs.
AcceptedState initial_state(const json& config_doc, const std::optional<StateStore>& store,
                            const Service::Options& options) {
  if (!store) return accepted_from_file(config_doc, options.max_cells);
  RestoreReport report;
  AcceptedState a = restore_accepted(*store, config_doc, options.max_cells, unix_ms_now(), report);
  for (const auto& [level, text] : report.notes) log(level, text);
  if (options.require_restore && !report.unrestorable.empty()) {
    std::string reasons;
    for (const auto& r : report.unrestorable) reasons += "; " + r;
    throw StoreError("the saved state cannot be restored (" + reasons.substr(2) +
                     "); nothing was changed. Repair or remove those files, or start without "
                     "--require-state to run on the config file and keep them aside");
  }
  for (const auto& file : report.unusable_files) {
    try {
      log_error("state: " + file.string() + " kept aside as " +
                store->set_aside(file).filename().string());
    } catch (const StoreError& e) {
      log_error(std::string("state: ") + e.what());
    }
  }
  return a;
}

std::optional<StateStore> open_store(const std::filesystem::path& dir) {
  if (dir.empty()) return std::nullopt;
  return StateStore(dir);
}

}  // namespace

// ---- Impl: the request side -----------------------------------------------------------------

AcceptedState Service::Impl::accepted_copy() const {
  std::lock_guard lock(mutex);
  return accepted;
}

void Service::Impl::save_accepted(const AcceptedState& a) {
  if (!store) return;
  try {
    store->save(kAcceptedDocument, accepted_record(a));
    std::lock_guard lock(snapshot_mutex);
    ++metrics.state_saves;
  } catch (const StoreError& e) {
    {
      std::lock_guard lock(snapshot_mutex);
      ++metrics.state_save_errors;
    }
    log_error(std::string("state: ") + e.what());
    throw ServiceError(ErrorKind::kStorage,
                       std::string("the change could not be saved: ") + e.what());
  }
}

void Service::Impl::commit(AcceptedState next, bool config_changed, bool density_changed) {
  if (config_changed) ++next.config_revision;
  if (density_changed) ++next.density_revision;
  save_accepted(next);
  // The stream hears of the change at once; the loop applies it at its next iteration.
  std::vector<std::shared_ptr<const std::string>> messages;
  if (density_changed) {
    messages.push_back(stream_message(
        MessageType::kDensity,
        {{"revision", next.density_revision}, {"density", shown_density(next.density)}}));
  }
  if (config_changed) {
    messages.push_back(stream_message(MessageType::kConfig, {{"revision", next.config_revision},
                                                             {"config", next.config.redacted()}}));
    // The obstacles have a message of their own, so that the map follows an edit without
    // comparing configurations.
    json shown = next.config.obstacles();
    json before;
    {
      std::lock_guard lock(mutex);
      before = accepted.config.obstacles();
    }
    if (shown != before) {
      messages.push_back(stream_message(
          MessageType::kObstacles,
          {{"revision", next.config_revision}, {"obstacles", std::move(shown["obstacles"])}}));
    }
  }
  {
    std::lock_guard lock(mutex);
    accepted = std::move(next);
    wake.notify_all();
  }
  for (auto& m : messages) broadcast(std::move(m));
}

// ---- construction ---------------------------------------------------------------------------

Service::Service(json config_doc, Options options) {
  std::optional<StateStore> store = open_store(options.state_dir);
  AcceptedState initial = initial_state(config_doc, store, options);
  const ApiConfig api_at_start = parse_config(config_doc, options.max_cells).api;
  impl_ = std::make_unique<Impl>(std::move(options), std::move(store), std::move(initial));
  Impl& s = *impl_;
  s.api_at_start = api_at_start;
  s.tokens = std::make_shared<const TokenStore>(std::move(s.options.tokens));
  s.options.tokens = TokenStore();
  // What runs is saved where it differs from what the directory holds, so that the directory
  // matches what runs; an unchanged state is not rewritten (a daemon with valid state starts on
  // a full disk), and a failed save leaves the daemon running on what it loaded: its writes
  // answer 503 until the disk recovers.
  if (s.store) {
    // Versions before the token file defined the set kept its hashes here, where a revoked
    // token survived (and came back from the backup): they go, so nothing can restore them.
    try {
      if (s.store->remove(kLegacyTokensDoc)) {
        log_warning(
            "state: removed tokens.json: the token file (--token-file) alone defines "
            "the tokens now");
      }
    } catch (const StoreError& e) {
      log_error(std::string("state: ") + e.what());
    }
    try {
      const auto held = s.store->load(kAcceptedDocument);
      if (!held.doc || held.from_backup || *held.doc != accepted_record(s.accepted))
        s.save_accepted(s.accepted);
      // Only once the one document holds both parts: the older two-document form goes.
      s.store->remove(kLegacyConfigDocument);
      s.store->remove(kLegacyDensityDocument);
    } catch (const std::exception& e) {
      log_error(std::string("state: not saved at start-up, running on the loaded state: ") +
                e.what());
    }
  }
  DaemonConfig running = s.accepted.config.config();
  running.density = s.accepted.density.effective();
  s.publish(nullptr, running, nullptr, Publication::kInitial);
}

Service::~Service() {
  stop();
}

// ---- reads ----------------------------------------------------------------------------------

std::shared_ptr<const std::string> Service::state_text() const {
  std::lock_guard lock(impl_->snapshot_mutex);
  return impl_->snapshot->state_text;
}

json Service::state() const {
  std::lock_guard lock(impl_->snapshot_mutex);
  return impl_->snapshot->state;
}

json Service::config() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->accepted.config.redacted();
}

json Service::cameras() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->accepted.config.redacted_cameras();
}

json Service::camera(const std::string& id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->accepted.config.redacted_camera(id);
}

json Service::density() const {
  json d;
  {
    std::lock_guard lock(impl_->mutex);
    d = shown_density(impl_->accepted.density);
  }
  d["tags"] = impl_->tags.density_components();
  return d;
}

json Service::obstacles() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->accepted.config.obstacles();
}

json Service::tags() const {
  return {{"tags", impl_->tags.tags_list()}};
}

json Service::scan() const {
  return impl_->tags.scan_document();
}

json Service::start_scan() {
  json doc = impl_->tags.request_scan();
  {
    std::lock_guard lock(impl_->mutex);
    impl_->wake.notify_all();
  }
  impl_->announce_scan();
  return doc;
}

json Service::cancel_scan() {
  json doc = impl_->tags.cancel_scan();
  impl_->announce_scan();
  return doc;
}

std::shared_ptr<const std::string> Service::snapshot(const std::string& camera_id,
                                                     bool annotate) const {
  std::size_t index = 0;
  {
    std::lock_guard lock(impl_->mutex);
    (void)impl_->accepted.config.redacted_camera(camera_id);  // kNotFound for an unknown id
    const auto& cameras = impl_->accepted.config.config().cameras;
    while (index < cameras.size() && cameras[index].id != camera_id) ++index;
  }
  const auto finder = impl_->tags.finder();
  if (!finder) {
    throw ServiceError(ErrorKind::kUnavailable,
                       "no snapshots: no tags are configured (the \"tags\" section)");
  }
  const auto outcomes = finder->outcomes();
  const auto it = outcomes.find(camera_id);
  if (it == outcomes.end() || !it->second.jpeg || it->second.jpeg->empty()) {
    throw ServiceError(ErrorKind::kUnavailable,
                       "camera \"" + camera_id + "\" has taken no snapshot yet");
  }
  const LookOutcome& look = it->second;
  if (!look.error.empty()) {
    throw ServiceError(
        ErrorKind::kUnavailable,
        "camera \"" + camera_id + "\"'s latest snapshot was unusable: " + look.error);
  }
  if (!annotate) return std::make_shared<const std::string>(look.jpeg->begin(), look.jpeg->end());
  vision::AnnotateOptions options;
  options.colour = vision::camera_colour(index);
  const vision::AnnotatedImage drawn = vision::annotate(*look.jpeg, look.detections, options);
  if (!drawn.ok()) {
    throw ServiceError(
        ErrorKind::kUnavailable,
        "camera \"" + camera_id + "\"'s latest snapshot is not an image: " + drawn.error);
  }
  return std::make_shared<const std::string>(drawn.jpeg.begin(), drawn.jpeg.end());
}

namespace {

// The last published snapshot, refused until it has a site with a camera online.
std::shared_ptr<const Snapshot> coverable(std::mutex& snapshot_mutex,
                                          const std::shared_ptr<const Snapshot>& published) {
  std::shared_ptr<const Snapshot> snap;
  {
    std::lock_guard lock(snapshot_mutex);
    snap = published;
  }
  if (!snap->site || snap->cameras.empty()) {
    throw ServiceError(ErrorKind::kUnavailable, "no iteration with a camera online has run yet");
  }
  return snap;
}

// `resolution` with every axis divided by the smallest integer factor f (ceil(n / f) cells) that
// leaves at most max_cells cells.
Eigen::VectorXi sampled_resolution(const Eigen::VectorXi& resolution, std::int64_t max_cells) {
  const int largest = resolution.maxCoeff();
  for (int f = 1;; ++f) {
    Eigen::VectorXi r = resolution;
    std::int64_t cells = 1;
    for (Eigen::Index k = 0; k < r.size(); ++k) {
      r[k] = (resolution[k] + f - 1) / f;
      cells *= r[k];
    }
    if (cells <= max_cells || f >= largest) return r;
  }
}

void check_width(int width_px) {
  if (width_px < 64 || width_px > 4096) throw invalid("width", "expected 64 to 4096 pixels");
}

}  // namespace

json Service::coverage(std::int64_t max_cells) const {
  if (max_cells < 1) throw invalid("max_cells", "expected at least 1 cell");
  const auto snap = coverable(impl_->snapshot_mutex, impl_->snapshot);
  const coverage::Grid& g = snap->site->grid();
  const Eigen::VectorXi resolution = sampled_resolution(g.resolution(), max_cells);
  // A coarser site over the same box and density when the site's own raster would be too big.
  std::optional<coverage::Site> sampled;
  if (resolution != g.resolution()) {
    try {
      sampled.emplace(coverage::Grid(g.min(), g.max(), resolution), snap->site->density(),
                      snap->site->obstacles());
    } catch (const std::invalid_argument&) {
      // Every centre of the coarse grid fell inside a box.
      throw invalid("max_cells", "too few cells to sample the site around its obstacles");
    }
  }
  const coverage::Site& site = sampled ? *sampled : *snap->site;
  coverage::Diagram d;
  {
    std::lock_guard lock(impl_->raster_mutex);
    d = impl_->raster_engine.diagram(site, snap->model, snap->cameras, {.raster = true});
  }
  ++impl_->raster_builds;
  json res = json::array(), full = json::array(), lo = json::array(), hi = json::array();
  for (int k = 0; k < g.dim(); ++k) {
    res.push_back(resolution[k]);
    full.push_back(g.resolution()[k]);
    lo.push_back(g.min()[k]);
    hi.push_back(g.max()[k]);
  }
  return {{"iteration", snap->state.value("iteration", 0)},
          {"H", d.H},
          {"resolution", res},
          {"site_resolution", full},
          {"min", lo},
          {"max", hi},
          {"camera_ids", snap->camera_ids},
          {"owner", d.raster->owner},
          {"quality", d.raster->quality}};
}

std::shared_ptr<const std::string> Service::Impl::picture(
    const std::shared_ptr<const Snapshot>& snap, int width_px) const {
  std::lock_guard lock(picture_mutex);
  if (pictured.lock() != snap) return nullptr;
  for (const auto& p : pictures) {
    if (p.width_px == width_px) {
      ++render_cache_hits;
      return p.png;
    }
  }
  return nullptr;
}

void Service::Impl::keep_picture(const std::shared_ptr<const Snapshot>& snap, int width_px,
                                 std::shared_ptr<const std::string> png) const {
  std::lock_guard lock(picture_mutex);
  if (pictured.lock() != snap) {
    pictures.clear();
    pictured = snap;  // weak: the cache does not keep an old site alive
  }
  std::erase_if(pictures, [&](const Picture& p) { return p.width_px == width_px; });
  if (pictures.size() >= kPicturesKept) pictures.erase(pictures.begin());
  pictures.push_back({width_px, std::move(png)});
}

std::shared_ptr<const std::string> Service::cached_coverage_png(int width_px) const {
  check_width(width_px);
  const auto snap = coverable(impl_->snapshot_mutex, impl_->snapshot);
  return impl_->picture(snap, width_px);
}

std::shared_ptr<const std::string> Service::coverage_png(int width_px) const {
  check_width(width_px);
  const auto snap = coverable(impl_->snapshot_mutex, impl_->snapshot);
  if (auto png = impl_->picture(snap, width_px)) return png;
  std::lock_guard lock(impl_->raster_mutex);
  // Drawn meanwhile by the holder of raster_mutex that this call waited for?
  if (auto png = impl_->picture(snap, width_px)) return png;
  std::vector<std::uint8_t> bytes;
  try {
    bytes = render::render_png_bytes(
        impl_->raster_engine, *snap->site, snap->model, snap->cameras,
        {.width_px = width_px,
         .title = "iteration " + std::to_string(snap->state.value("iteration", 0))});
  } catch (const render::RenderError& e) {
    throw ServiceError(ErrorKind::kRender, e.what());
  }
  ++impl_->png_renders;
  auto png = std::make_shared<const std::string>(bytes.begin(), bytes.end());
  impl_->keep_picture(snap, width_px, png);
  return png;
}

ServiceMetrics Service::metrics() const {
  ServiceMetrics m;
  {
    std::lock_guard lock(impl_->snapshot_mutex);
    m = impl_->metrics;
  }
  m.png_renders = impl_->png_renders.load();
  m.raster_builds = impl_->raster_builds.load();
  m.render_cache_hits = impl_->render_cache_hits.load();
  if (const auto finder = impl_->tags.finder()) {
    const FinderCounts c = finder->counts();
    m.tags_found = static_cast<int>(finder->tags().size());
    m.tag_looks = c.looks;
    m.tag_looks_dropped = c.dropped;
    m.tag_looks_unusable = c.unusable;
    m.tag_detect_seconds_total = c.detect_seconds;
  }
  m.scans = impl_->tags.scans();
  return m;
}

ApiConfig Service::api_config() const {
  return impl_->api_at_start;
}

std::optional<Role> Service::authenticate(std::string_view bearer_token) const {
  std::shared_ptr<const TokenStore> tokens;
  {
    std::lock_guard lock(impl_->tokens_mutex);
    tokens = impl_->tokens;
  }
  return tokens->authenticate(bearer_token);
}

bool Service::has_tokens() const {
  std::lock_guard lock(impl_->tokens_mutex);
  return !impl_->tokens->empty();
}

void Service::set_tokens(TokenStore tokens) {
  auto next = std::make_shared<const TokenStore>(std::move(tokens));
  std::lock_guard lock(impl_->tokens_mutex);
  impl_->tokens = std::move(next);
}

// ---- writes ---------------------------------------------------------------------------------

json Service::put_config(const json& doc) {
  if (!doc.is_object()) throw invalid("", "expected a JSON object");
  const auto density = doc.find("density");
  impl_->write(true, density != doc.end(), [&](AcceptedState& next) {
    next.config.replace(doc);
    // The density kept (or the one given) must suit the new site too.
    const DensityLimits limits = site_limits(next);
    try {
      if (density == doc.end()) {
        next.density.check(limits);
      } else {
        next.density.replace(*density, limits);
      }
    } catch (const ServiceError& e) {
      throw ServiceError(e.kind(), e.what(),
                         e.field().empty() ? "density" : "density." + e.field());
    }
  });
  return config();
}

json Service::add_camera(const json& camera) {
  json added;
  impl_->write(true, false, [&](AcceptedState& next) { added = next.config.add_camera(camera); });
  return added;
}

json Service::put_camera(const std::string& id, const json& camera) {
  json stored;
  impl_->write(true, false,
               [&](AcceptedState& next) { stored = next.config.put_camera(id, camera); });
  return stored;
}

void Service::delete_camera(const std::string& id) {
  impl_->write(true, false, [&](AcceptedState& next) { next.config.remove_camera(id); });
}

json Service::put_density(const json& doc) {
  impl_->write(false, true,
               [&](AcceptedState& next) { next.density.replace(doc, site_limits(next)); });
  return density();
}

json Service::add_gaussian(const json& gaussian) {
  json added;
  impl_->write(false, true, [&](AcceptedState& next) {
    added = component_to_json(next.density.add_gaussian(gaussian, site_limits(next)), false);
  });
  return added;
}

void Service::delete_gaussian(const std::string& id) {
  impl_->write(false, true, [&](AcceptedState& next) { next.density.remove_gaussian(id); });
}

json Service::add_event(const json& event) {
  json added;
  impl_->write(false, true, [&](AcceptedState& next) {
    added =
        component_to_json(next.density.add_event(event, unix_ms_now(), site_limits(next)), true);
  });
  return added;
}

json Service::put_obstacles(const json& doc) {
  if (!doc.is_object()) throw invalid("", "expected a JSON object {\"obstacles\": [...]}");
  for (const auto& [key, value] : doc.items()) {
    if (key != "obstacles") throw invalid(key, "unknown field (expected only \"obstacles\")");
  }
  const auto list = doc.find("obstacles");
  if (list == doc.end()) throw invalid("obstacles", "missing");
  impl_->write(true, false, [&](AcceptedState& next) { next.config.replace_obstacles(*list); });
  return obstacles();
}

void Service::pause() {
  std::lock_guard lock(impl_->mutex);
  impl_->paused = true;
  impl_->wake.notify_all();
}

void Service::resume() {
  std::lock_guard lock(impl_->mutex);
  impl_->paused = false;
  impl_->step_requests = 0;
  impl_->wake.notify_all();
}

void Service::step() {
  std::lock_guard lock(impl_->mutex);
  if (impl_->paused) ++impl_->step_requests;
  impl_->wake.notify_all();
}

void Service::reload() {
  if (impl_->options.config_path.empty()) {
    throw ConfigError(std::vector<ConfigProblem>{{"(reload)", "no config file to reload"}});
  }
  json doc;
  const std::string text = read_text(impl_->options.config_path);
  try {
    doc = fields::parse(text, impl_->options.config_path, /*comments=*/true);
  } catch (const fields::FieldError& e) {
    throw ConfigError(std::vector<ConfigProblem>{{e.field(), e.reason()}});
  }
  AcceptedState file = accepted_from_file(doc, impl_->options.max_cells);
  std::lock_guard w(impl_->write_mutex);
  AcceptedState next = impl_->accepted_copy();
  next.config = std::move(file.config);
  next.config_source = std::move(file.config_source);
  const bool density_changed = file.density_source != next.density_source;
  if (density_changed) {
    next.density = std::move(file.density);
    next.density_source = std::move(file.density_source);
  }
  impl_->commit(std::move(next), true, density_changed);
  log_info("configuration reloaded from " + impl_->options.config_path +
           (density_changed ? " (with its density)" : " (the API's density kept)"));
}

// ---- stream ---------------------------------------------------------------------------------

std::uint64_t Service::subscribe(Subscriber on_message,
                                 std::shared_ptr<const std::string>& initial) {
  // Under the delivery lock no publication is half delivered: the subscriber gets every
  // message after the state it starts from, and none before.
  std::lock_guard order(impl_->delivery_mutex);
  std::lock_guard lock(impl_->snapshot_mutex);
  const std::uint64_t id = impl_->next_subscriber++;
  impl_->subscribers.emplace(id, std::move(on_message));
  initial = stream_message(MessageType::kState, {{"state", impl_->snapshot->state}});
  return id;
}

void Service::unsubscribe(std::uint64_t id) {
  {
    std::lock_guard lock(impl_->snapshot_mutex);
    impl_->subscribers.erase(id);
  }
  // A delivery copies its targets under the delivery lock and calls them while holding it: once
  // this thread has held that lock, no call to the removed callback is in flight or to come.
  // The delivering thread itself (a callback that unsubscribes) must not wait for itself.
  if (impl_->delivering_thread.load() != std::this_thread::get_id()) {
    std::lock_guard order(impl_->delivery_mutex);
  }
}

}  // namespace ptzcov::daemon
