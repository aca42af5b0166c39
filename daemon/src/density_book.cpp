#include "ptzcov/daemon/density_book.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include "ptzcov/daemon/service_error.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

void require_object(const json& j, const std::string& path) {
  if (!j.is_object()) throw invalid(path, "expected a JSON object");
}

void reject_unknown(const json& j, const std::string& path,
                    std::initializer_list<const char*> known) {
  for (const auto& [key, value] : j.items()) {
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
      std::string list;
      for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
      throw invalid(join(path, key), "unknown field (expected one of: " + list + ")");
    }
  }
}

// A finite number; `ok` says what else it must be.
double number(const json& j, const std::string& path, const std::string& key, bool positive,
              std::optional<double> fallback = std::nullopt) {
  const auto it = j.find(key);
  if (it == j.end()) {
    if (fallback) return *fallback;
    throw invalid(join(path, key), "missing");
  }
  if (!it->is_number()) throw invalid(join(path, key), "expected a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw invalid(join(path, key), "expected a finite number");
  if (positive && !(v > 0.0)) throw invalid(join(path, key), "expected a number > 0");
  if (!positive && v < 0.0) throw invalid(join(path, key), "expected a number >= 0");
  return v;
}

Eigen::Vector3d point(const json& j, const std::string& path, const std::string& key) {
  const auto it = j.find(key);
  const std::string at = join(path, key);
  if (it == j.end()) throw invalid(at, "missing");
  if (!it->is_array() || it->size() != 3) {
    throw invalid(at, "expected [x, y, z] (the site is 3-D)");
  }
  Eigen::Vector3d v;
  for (int d = 0; d < 3; ++d) {
    const json& x = (*it)[static_cast<std::size_t>(d)];
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      throw invalid(at + "[" + std::to_string(d) + "]", "expected a finite number");
    }
    v[d] = x.get<double>();
  }
  return v;
}

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  });
}

DensityComponent parse_gaussian(const json& j, const std::string& path) {
  require_object(j, path);
  reject_unknown(j, path, {"id", "mean", "sigma", "weight"});
  DensityComponent c;
  if (const auto it = j.find("id"); it != j.end()) {
    if (!it->is_string() || !valid_id(it->get<std::string>())) {
      throw invalid(join(path, "id"), "expected 1 to 64 characters of [A-Za-z0-9_.-]");
    }
    c.id = it->get<std::string>();
  }
  c.mean = point(j, path, "mean");
  c.sigma = number(j, path, "sigma", true);
  c.weight = number(j, path, "weight", false);
  return c;
}

}  // namespace

json component_to_json(const DensityComponent& c, bool event) {
  json j = {{"id", c.id}, {"sigma", c.sigma}, {"weight", c.weight}};
  j[event ? "position" : "mean"] = {c.mean.x(), c.mean.y(), c.mean.z()};
  if (event) {
    j["ttl_s"] = c.ttl_s;
    j["expires_at_ms"] = c.expires_at_ms;
  }
  return j;
}

DensityBook::DensityBook(const coverage::Density& density) : base_(density.base) {
  for (const auto& g : density.gaussians) {
    DensityComponent c;
    c.id = fresh_id('g');
    c.mean = Eigen::Vector3d(g.mean[0], g.mean[1], g.mean[2]);
    c.sigma = g.sigma;
    c.weight = g.weight;
    gaussians_.push_back(c);
  }
}

std::string DensityBook::fresh_id(char prefix) {
  std::string id;
  do id = prefix + std::to_string(next_id_++);
  while (id_taken(id));
  return id;
}

bool DensityBook::id_taken(const std::string& id) const {
  const auto has = [&](const std::vector<DensityComponent>& v) {
    return std::any_of(v.begin(), v.end(), [&](const DensityComponent& c) { return c.id == id; });
  };
  return has(gaussians_) || has(events_);
}

void DensityBook::replace(const json& doc) {
  require_object(doc, "");
  // "events" is accepted and ignored so that what GET returns can be edited and PUT back:
  // events are posted and expire on their own, a PUT never replaces them.
  reject_unknown(doc, "", {"base", "gaussians", "events"});
  DensityBook next = *this;
  next.base_ = number(doc, "", "base", false, 0.0);
  next.gaussians_.clear();
  if (const auto it = doc.find("gaussians"); it != doc.end()) {
    if (!it->is_array()) throw invalid("gaussians", "expected an array");
    if (it->size() + events_.size() > kMaxComponents) {
      throw invalid("gaussians", "more than " + std::to_string(kMaxComponents) +
                                     " components (Gaussians plus events)");
    }
    for (std::size_t k = 0; k < it->size(); ++k) {
      const std::string at = "gaussians[" + std::to_string(k) + "]";
      DensityComponent c = parse_gaussian((*it)[k], at);
      if (!c.id.empty() && next.id_taken(c.id)) throw conflict(at + ".id", "duplicate id " + c.id);
      next.gaussians_.push_back(c);
    }
    for (auto& c : next.gaussians_)
      if (c.id.empty()) c.id = next.fresh_id('g');
  }
  *this = std::move(next);
}

const DensityComponent& DensityBook::add_gaussian(const json& doc) {
  DensityComponent c = parse_gaussian(doc, "");
  if (gaussians_.size() + events_.size() >= kMaxComponents) {
    throw conflict("", "the density already has " + std::to_string(kMaxComponents) + " components");
  }
  if (!c.id.empty() && id_taken(c.id)) throw conflict("id", "id " + c.id + " is taken");
  if (c.id.empty()) c.id = fresh_id('g');
  gaussians_.push_back(c);
  return gaussians_.back();
}

void DensityBook::remove_gaussian(const std::string& id) {
  const auto it = std::find_if(gaussians_.begin(), gaussians_.end(),
                               [&](const DensityComponent& c) { return c.id == id; });
  if (it == gaussians_.end()) throw not_found("no Gaussian with id \"" + id + "\"");
  gaussians_.erase(it);
}

const DensityComponent& DensityBook::add_event(const json& doc, std::int64_t now_ms) {
  require_object(doc, "");
  reject_unknown(doc, "", {"position", "sigma", "weight", "ttl_s"});
  DensityComponent c;
  c.mean = point(doc, "", "position");
  c.sigma = number(doc, "", "sigma", true);
  c.weight = number(doc, "", "weight", false);
  c.ttl_s = number(doc, "", "ttl_s", true);
  if (c.ttl_s > kMaxTtlSeconds) throw invalid("ttl_s", "longer than a year");
  if (gaussians_.size() + events_.size() >= kMaxComponents) {
    throw conflict("", "the density already has " + std::to_string(kMaxComponents) + " components");
  }
  c.expires_at_ms = now_ms + static_cast<std::int64_t>(std::ceil(c.ttl_s * 1000.0));
  c.id = fresh_id('e');
  events_.push_back(c);
  return events_.back();
}

bool DensityBook::expire(std::int64_t now_ms) {
  const auto before = events_.size();
  std::erase_if(events_, [&](const DensityComponent& c) { return c.expires_at_ms <= now_ms; });
  return events_.size() != before;
}

std::optional<std::int64_t> DensityBook::next_expiry_ms() const {
  std::optional<std::int64_t> next;
  for (const auto& e : events_)
    if (!next || e.expires_at_ms < *next) next = e.expires_at_ms;
  return next;
}

coverage::Density DensityBook::effective() const {
  coverage::Density d;
  d.base = base_;
  for (const auto* list : {&gaussians_, &events_}) {
    for (const auto& c : *list) {
      coverage::Gaussian g;
      g.mean = c.mean;
      g.sigma = c.sigma;
      g.weight = c.weight;
      d.gaussians.push_back(std::move(g));
    }
  }
  return d;
}

json DensityBook::to_json() const {
  json g = json::array(), e = json::array();
  for (const auto& c : gaussians_) g.push_back(component_to_json(c, false));
  for (const auto& c : events_) e.push_back(component_to_json(c, true));
  return {{"base", base_}, {"gaussians", g}, {"events", e}, {"next_id", next_id_}};
}

DensityBook DensityBook::from_json(const json& doc) {
  try {
    DensityBook book;
    book.base_ = number(doc, "", "base", false);
    for (const auto& g : doc.at("gaussians"))
      book.gaussians_.push_back(parse_gaussian(g, "gaussians"));
    for (const auto& e : doc.at("events")) {
      DensityComponent c;
      c.id = e.at("id").get<std::string>();
      c.mean = point(e, "events", "position");
      c.sigma = number(e, "events", "sigma", true);
      c.weight = number(e, "events", "weight", false);
      c.ttl_s = number(e, "events", "ttl_s", true);
      c.expires_at_ms = e.at("expires_at_ms").get<std::int64_t>();
      book.events_.push_back(c);
    }
    book.next_id_ = doc.at("next_id").get<std::uint64_t>();
    for (const auto& c : book.gaussians_)
      if (c.id.empty()) throw std::invalid_argument("a Gaussian without an id");
    return book;
  } catch (const ServiceError& e) {
    throw std::invalid_argument(std::string("density: ") + e.field() + ": " + e.what());
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("density: ") + e.what());
  }
}

}  // namespace ptzcov::daemon
