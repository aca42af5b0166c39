#include "ptzcov/daemon/service.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ptzcov/daemon/log.hpp"
#include "ptzcov/render/render.hpp"
#include "service_impl.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

constexpr const char* kConfigDoc = "config";
constexpr const char* kDensityDoc = "density";
constexpr const char* kTokensDoc = "tokens";

// The configuration part of a file document, and its density part.
json without_density(json doc) {
  if (doc.is_object()) doc.erase("density");
  return doc;
}

// A camera request may echo what GET returned; "password_set" is read-only and dropped.
json strip_read_only(json camera) {
  if (camera.is_object()) camera.erase("password_set");
  return camera;
}

// Cameras given without a password keep the stored one when they reach the same device.
void carry_passwords(json& cameras, const json& old_cameras) {
  if (!cameras.is_array() || !old_cameras.is_array()) return;
  for (auto& c : cameras) {
    if (!c.is_object() || c.contains("password") || !c.contains("id")) continue;
    for (const auto& o : old_cameras) {
      if (o.value("id", json()) == c["id"] && o.value("url", json()) == c.value("url", json()) &&
          o.contains("password")) {
        c["password"] = o["password"];
      }
    }
  }
}

ServiceError from_config_error(const ConfigError& e, const std::string& strip_prefix) {
  std::string message;
  std::string field;
  for (const auto& p : e.problems()) {
    std::string f = p.field;
    if (!strip_prefix.empty() && f.rfind(strip_prefix, 0) == 0) {
      f = f.substr(strip_prefix.size());
      if (!f.empty() && f.front() == '.') f.erase(0, 1);
    }
    if (field.empty()) field = f;
    message += (message.empty() ? "" : "; ") + (f.empty() ? std::string() : f + ": ") + p.reason;
  }
  return invalid(field, message);
}

json empty_density() {
  return {{"base", 0.0}, {"gaussians", json::array()}};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(std::vector<ConfigProblem>{{path, "cannot read"}});
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string fingerprint(const json& doc) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : doc.dump()) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

// ---- Impl: the request side -----------------------------------------------------------------

Accepted Service::Impl::accepted_copy() const {
  std::lock_guard lock(mutex);
  return accepted;
}

DaemonConfig Service::Impl::validate_config(const json& config_doc,
                                            const std::string& strip_prefix) const {
  if (!config_doc.is_object()) throw invalid("", "expected a JSON object");
  json doc = config_doc;
  doc["density"] = empty_density();
  try {
    return parse_config(doc, options.max_cells);
  } catch (const ConfigError& e) {
    throw from_config_error(e, strip_prefix);
  }
}

void Service::Impl::save_accepted(const Accepted& a, bool config, bool density) {
  if (!store) return;
  try {
    if (config) {
      store->save(
          kConfigDoc,
          {{"source", a.config_source}, {"revision", a.config_revision}, {"config", a.config_doc}});
    }
    if (density) {
      store->save(kDensityDoc, {{"source", a.density_source},
                                {"revision", a.density_revision},
                                {"density", a.density.to_json()}});
    }
    std::lock_guard lock(snapshot_mutex);
    metrics.state_saves += (config ? 1 : 0) + (density ? 1 : 0);
  } catch (const StoreError& e) {
    {
      std::lock_guard lock(snapshot_mutex);
      ++metrics.state_save_errors;
    }
    log_error(std::string("state: ") + e.what());
    throw ServiceError(503, "storage", std::string("the change could not be saved: ") + e.what());
  }
}

void Service::Impl::commit(Accepted next, bool config_changed, bool density_changed) {
  if (config_changed) ++next.config_revision;
  if (density_changed) ++next.density_revision;
  save_accepted(next, config_changed, density_changed);
  // The stream hears of the change at once; the loop applies it at its next iteration.
  std::vector<json> messages;
  if (density_changed) {
    messages.push_back({{"type", "density"},
                        {"revision", next.density_revision},
                        {"density", next.density.to_json()}});
    messages.back()["density"].erase("next_id");
  }
  if (config_changed) {
    json shown = next.config_doc;
    if (shown.contains("cameras"))
      for (auto& c : shown["cameras"]) c = redact_camera(c);
    messages.push_back({{"type", "config"}, {"revision", next.config_revision}, {"config", shown}});
  }
  {
    std::lock_guard lock(mutex);
    accepted = std::move(next);
    wake.notify_all();
  }
  for (const auto& m : messages) broadcast(m);
}

// ---- construction ---------------------------------------------------------------------------

Service::Service(json config_doc, Options options)
    : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& s = *impl_;
  // The file must be valid on its own: it is what a reload or a stale state falls back to.
  const DaemonConfig file_config = parse_config(config_doc, s.options.max_cells);
  s.api_at_start = file_config.api;
  const json file_part = without_density(config_doc);
  const json file_density = config_doc.at("density");

  Accepted a;
  a.config_doc = file_part;
  a.config = file_config;
  a.density = DensityBook(file_config.density);
  a.config_source = fingerprint(file_part);
  a.density_source = fingerprint(file_density);

  if (!s.options.state_dir.empty()) {
    s.store.emplace(s.options.state_dir);
    const auto config_state = s.store->load(kConfigDoc);
    if (!config_state.problem.empty()) log_warning("state: " + config_state.problem);
    if (config_state.doc) {
      const json& d = *config_state.doc;
      if (d.value("source", std::string()) != a.config_source) {
        log_warning(
            "state: the config file changed since the API's changes were saved; the file "
            "wins");
      } else {
        try {
          a.config = s.validate_config(d.at("config"));
          a.config_doc = d.at("config");
          a.config_revision = d.value("revision", std::int64_t{1});
          log_info("state: configuration restored (revision " + std::to_string(a.config_revision) +
                   ")");
        } catch (const std::exception& e) {
          log_error(std::string("state: the saved configuration is unusable, using the file: ") +
                    e.what());
        }
      }
    }
    const auto density_state = s.store->load(kDensityDoc);
    if (!density_state.problem.empty()) log_warning("state: " + density_state.problem);
    if (density_state.doc) {
      const json& d = *density_state.doc;
      if (d.value("source", std::string()) != a.density_source) {
        log_warning(
            "state: the density in the config file changed since the API's changes were "
            "saved; the file wins");
      } else {
        try {
          a.density = DensityBook::from_json(d.at("density"));
          a.density_revision = d.value("revision", std::int64_t{1});
          log_info("state: density restored (revision " + std::to_string(a.density_revision) +
                   ", " + std::to_string(a.density.gaussians().size()) + " Gaussians, " +
                   std::to_string(a.density.events().size()) + " events)");
        } catch (const std::exception& e) {
          log_error(std::string("state: the saved density is unusable, using the file's: ") +
                    e.what());
        }
      }
    }
    a.density.expire(unix_ms_now());
    const auto token_state = s.store->load(kTokensDoc);
    if (!token_state.problem.empty()) log_warning("state: " + token_state.problem);
    if (token_state.doc) {
      try {
        s.tokens = TokenStore::from_json(*token_state.doc);
      } catch (const std::exception& e) {
        log_error(std::string("state: ") + e.what());
      }
    }
  }
  // Bootstrap tokens join the kept ones (once each).
  bool tokens_added = false;
  for (const auto& e : s.options.tokens.entries())
    tokens_added = s.tokens.add_hashed(e.role, e.sha256_hex) || tokens_added;
  if (tokens_added && s.store) s.store->save(kTokensDoc, s.tokens.to_json());
  // Whatever was chosen is saved, so that the state directory always matches what runs.
  s.accepted = std::move(a);
  if (s.store) s.save_accepted(s.accepted, true, true);
  DaemonConfig initial = *s.accepted.config;
  initial.density = s.accepted.density.effective();
  s.publish(nullptr, initial, nullptr, "state");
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
  json doc = impl_->accepted_copy().config_doc;
  if (doc.contains("cameras"))
    for (auto& c : doc["cameras"]) c = redact_camera(c);
  return doc;
}

json Service::cameras() const {
  json list = json::array();
  const json doc = impl_->accepted_copy().config_doc;
  for (const auto& c : doc.value("cameras", json::array())) list.push_back(redact_camera(c));
  return {{"cameras", list}};
}

json Service::camera(const std::string& id) const {
  const json doc = impl_->accepted_copy().config_doc;
  for (const auto& c : doc.value("cameras", json::array()))
    if (c.value("id", std::string()) == id) return redact_camera(c);
  throw not_found("no camera with id \"" + id + "\"");
}

json Service::density() const {
  json d = impl_->accepted_copy().density.to_json();
  d.erase("next_id");
  return d;
}

json Service::coverage() const {
  std::shared_ptr<const Snapshot> snap;
  {
    std::lock_guard lock(impl_->snapshot_mutex);
    snap = impl_->snapshot;
  }
  if (!snap->site || snap->cameras.empty()) {
    throw ServiceError(503, "unavailable", "no iteration with a camera online has run yet");
  }
  coverage::Diagram d;
  {
    std::lock_guard lock(impl_->raster_mutex);
    d = impl_->raster_engine.diagram(*snap->site, snap->model, snap->cameras, {.raster = true});
  }
  const auto& g = snap->site->grid();
  json res = json::array(), lo = json::array(), hi = json::array();
  for (int k = 0; k < g.dim(); ++k) {
    res.push_back(g.resolution()[k]);
    lo.push_back(g.min()[k]);
    hi.push_back(g.max()[k]);
  }
  return {{"iteration", snap->state.value("iteration", 0)},
          {"H", d.H},
          {"resolution", res},
          {"min", lo},
          {"max", hi},
          {"camera_ids", snap->camera_ids},
          {"owner", d.raster->owner},
          {"quality", d.raster->quality}};
}

std::vector<std::uint8_t> Service::coverage_png(int width_px) const {
  if (width_px < 64 || width_px > 4096) throw invalid("width", "expected 64 to 4096 pixels");
  std::shared_ptr<const Snapshot> snap;
  {
    std::lock_guard lock(impl_->snapshot_mutex);
    snap = impl_->snapshot;
  }
  if (!snap->site || snap->cameras.empty()) {
    throw ServiceError(503, "unavailable", "no iteration with a camera online has run yet");
  }
  std::lock_guard lock(impl_->raster_mutex);
  try {
    return render::render_png_bytes(
        impl_->raster_engine, *snap->site, snap->model, snap->cameras,
        {.width_px = width_px,
         .title = "iteration " + std::to_string(snap->state.value("iteration", 0))});
  } catch (const render::RenderError& e) {
    throw ServiceError(500, "render", e.what());
  }
}

ServiceMetrics Service::metrics() const {
  std::lock_guard lock(impl_->snapshot_mutex);
  return impl_->metrics;
}

ApiConfig Service::api_config() const {
  return impl_->api_at_start;
}

std::optional<Role> Service::authenticate(std::string_view bearer_token) const {
  return impl_->tokens.authenticate(bearer_token);
}

bool Service::has_tokens() const {
  return !impl_->tokens.empty();
}

// ---- writes ---------------------------------------------------------------------------------

json Service::put_config(const json& doc) {
  std::lock_guard w(impl_->write_mutex);
  if (!doc.is_object()) throw invalid("", "expected a JSON object");
  Accepted next = impl_->accepted_copy();
  json config_doc = without_density(doc);
  if (config_doc.contains("cameras") && config_doc["cameras"].is_array()) {
    for (auto& c : config_doc["cameras"]) c = strip_read_only(c);
    carry_passwords(config_doc["cameras"], next.config_doc.value("cameras", json::array()));
  }
  next.config = impl_->validate_config(config_doc);
  next.config_doc = std::move(config_doc);
  bool density_changed = false;
  if (const auto it = doc.find("density"); it != doc.end()) {
    try {
      next.density.replace(*it);
    } catch (const ServiceError& e) {
      throw ServiceError(e.http_status(), e.code(), e.what(),
                         e.field().empty() ? "density" : "density." + e.field());
    }
    density_changed = true;
  }
  impl_->commit(std::move(next), true, density_changed);
  return config();
}

namespace {

// The configuration document with `camera` at `index` (or appended when index is npos).
json with_camera(json config_doc, const json& camera, std::size_t index) {
  json& list = config_doc["cameras"];
  if (!list.is_array()) list = json::array();
  if (index == std::string::npos) {
    list.push_back(camera);
  } else {
    list[index] = camera;
  }
  return config_doc;
}

std::size_t camera_index(const json& config_doc, const std::string& id) {
  const json list = config_doc.value("cameras", json::array());
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i].value("id", std::string()) == id) return i;
  return std::string::npos;
}

}  // namespace

json Service::add_camera(const json& camera) {
  std::lock_guard w(impl_->write_mutex);
  if (!camera.is_object()) throw invalid("", "expected a JSON object");
  Accepted next = impl_->accepted_copy();
  const json c = strip_read_only(camera);
  if (c.contains("id") && c["id"].is_string() &&
      camera_index(next.config_doc, c["id"].get<std::string>()) != std::string::npos) {
    throw conflict("id", "a camera with id " + c["id"].dump() + " exists");
  }
  json doc = with_camera(next.config_doc, c, std::string::npos);
  const std::string prefix = "cameras[" + std::to_string(doc["cameras"].size() - 1) + "]";
  next.config = impl_->validate_config(doc, prefix);
  next.config_doc = std::move(doc);
  impl_->commit(std::move(next), true, false);
  return redact_camera(c);
}

json Service::put_camera(const std::string& id, const json& camera) {
  std::lock_guard w(impl_->write_mutex);
  if (!camera.is_object()) throw invalid("", "expected a JSON object");
  Accepted next = impl_->accepted_copy();
  const std::size_t index = camera_index(next.config_doc, id);
  if (index == std::string::npos) throw not_found("no camera with id \"" + id + "\"");
  json c = strip_read_only(camera);
  if (c.contains("id") && c["id"] != json(id)) {
    throw invalid("id", "differs from the camera in the path (\"" + id + "\")");
  }
  c["id"] = id;
  json one = json::array({c});
  carry_passwords(one, json::array({next.config_doc["cameras"][index]}));
  c = one[0];
  json doc = with_camera(next.config_doc, c, index);
  next.config = impl_->validate_config(doc, "cameras[" + std::to_string(index) + "]");
  next.config_doc = std::move(doc);
  impl_->commit(std::move(next), true, false);
  return redact_camera(c);
}

void Service::delete_camera(const std::string& id) {
  std::lock_guard w(impl_->write_mutex);
  Accepted next = impl_->accepted_copy();
  const std::size_t index = camera_index(next.config_doc, id);
  if (index == std::string::npos) throw not_found("no camera with id \"" + id + "\"");
  json doc = next.config_doc;
  doc["cameras"].erase(index);
  next.config = impl_->validate_config(doc);
  next.config_doc = std::move(doc);
  impl_->commit(std::move(next), true, false);
}

json Service::put_density(const json& doc) {
  std::lock_guard w(impl_->write_mutex);
  Accepted next = impl_->accepted_copy();
  next.density.replace(doc);
  impl_->commit(std::move(next), false, true);
  return density();
}

json Service::add_gaussian(const json& gaussian) {
  std::lock_guard w(impl_->write_mutex);
  Accepted next = impl_->accepted_copy();
  const json added = component_to_json(next.density.add_gaussian(gaussian), false);
  impl_->commit(std::move(next), false, true);
  return added;
}

void Service::delete_gaussian(const std::string& id) {
  std::lock_guard w(impl_->write_mutex);
  Accepted next = impl_->accepted_copy();
  next.density.remove_gaussian(id);
  impl_->commit(std::move(next), false, true);
}

json Service::add_event(const json& event) {
  std::lock_guard w(impl_->write_mutex);
  Accepted next = impl_->accepted_copy();
  const json added = component_to_json(next.density.add_event(event, unix_ms_now()), true);
  impl_->commit(std::move(next), false, true);
  return added;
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
    doc = json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    throw ConfigError(std::vector<ConfigProblem>{
        {impl_->options.config_path, std::string("malformed JSON: ") + e.what()}});
  }
  const DaemonConfig file_config = parse_config(doc, impl_->options.max_cells);
  std::lock_guard w(impl_->write_mutex);
  Accepted next = impl_->accepted_copy();
  next.config_doc = without_density(doc);
  next.config = file_config;
  next.config_source = fingerprint(next.config_doc);
  const std::string density_source = fingerprint(doc.at("density"));
  const bool density_changed = density_source != next.density_source;
  if (density_changed) {
    next.density = DensityBook(file_config.density);
    next.density_source = density_source;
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
  initial = std::make_shared<const std::string>(
      json({{"type", "state"}, {"state", impl_->snapshot->state}}).dump());
  return id;
}

void Service::unsubscribe(std::uint64_t id) {
  std::lock_guard lock(impl_->snapshot_mutex);
  impl_->subscribers.erase(id);
}

}  // namespace ptzcov::daemon
