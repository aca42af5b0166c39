#include "ptzcov/daemon/density_book.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ptzcov/daemon/service_error.hpp"
#include "ptzcov/fields/reader.hpp"

namespace ptzcov::daemon {
namespace {

using nlohmann::json;
namespace f = fields;

// The book's edits answer requests: a refused field is an invalid request naming it.
template <class Edit>
auto as_request(Edit&& edit) {
  try {
    return edit();
  } catch (const f::FieldError& e) {
    throw invalid(e.field(), e.reason());
  }
}

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  });
}

// A Gaussian's shared fields; the caller reads the others and finishes the object.
void read_shape(f::Object& j, std::string_view centre, DensityComponent& c) {
  c.mean = f::vec3(j.at(centre), j.path_of(centre));
  c.sigma = j.positive("sigma");
  c.weight = j.non_negative("weight");
}

DensityComponent parse_gaussian(const json& doc, const std::string& path) {
  f::Object j(doc, path);
  DensityComponent c;
  if (const json* id = j.find("id")) {
    if (!id->is_string() || !valid_id(id->get<std::string>())) {
      throw f::FieldError(j.path_of("id"), "expected 1 to 64 characters of [A-Za-z0-9_.-]");
    }
    c.id = id->get<std::string>();
  }
  read_shape(j, "mean", c);
  j.finish();
  return c;
}

DensityComponent parse_event(const json& doc, const std::string& path, bool persisted) {
  f::Object j(doc, path);
  DensityComponent c;
  read_shape(j, "position", c);
  c.ttl_s = j.positive("ttl_s");
  if (persisted) {
    c.id = j.string("id");
    c.expires_at_ms = f::integer(j.at("expires_at_ms"), j.path_of("expires_at_ms"));
  }
  j.finish();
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

void DensityBook::replace(const json& doc, const DensityLimits& limits) {
  DensityBook next = *this;
  as_request([&] {
    f::Object j(doc, "");
    next.base_ = 0.0;
    j.read_non_negative("base", next.base_);
    limits.check_base(next.base_, "base");
    // "events" and "tags" are accepted and ignored so that what GET returns can be edited and
    // PUT back: events are posted and expire on their own, tags are found by the cameras, and a
    // PUT replaces neither.
    (void)j.find("events");
    (void)j.find("tags");
    next.gaussians_.clear();
    if (const json* list = j.find("gaussians")) {
      f::array(*list, "gaussians");
      if (list->size() + events_.size() > kMaxComponents) {
        throw f::FieldError("gaussians", "more than " + std::to_string(kMaxComponents) +
                                             " components (Gaussians plus events)");
      }
      for (std::size_t k = 0; k < list->size(); ++k) {
        const std::string at = f::index("gaussians", k);
        DensityComponent c = parse_gaussian((*list)[k], at);
        limits.check_gaussian(c.sigma, c.weight, at);
        if (!c.id.empty() && next.id_taken(c.id))
          throw conflict(at + ".id", "duplicate id " + c.id);
        next.gaussians_.push_back(c);
      }
    }
    j.finish();
  });
  for (auto& c : next.gaussians_)
    if (c.id.empty()) c.id = next.fresh_id('g');
  *this = std::move(next);
}

const DensityComponent& DensityBook::add_gaussian(const json& doc, const DensityLimits& limits) {
  DensityComponent c = as_request([&] {
    DensityComponent parsed = parse_gaussian(doc, "");
    limits.check_gaussian(parsed.sigma, parsed.weight, "");
    return parsed;
  });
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

const DensityComponent& DensityBook::add_event(const json& doc, std::int64_t now_ms,
                                               const DensityLimits& limits) {
  DensityComponent c = as_request([&] {
    DensityComponent parsed = parse_event(doc, "", false);
    limits.check_gaussian(parsed.sigma, parsed.weight, "");
    return parsed;
  });
  if (c.ttl_s > kMaxTtlSeconds) throw invalid("ttl_s", "longer than a year");
  if (gaussians_.size() + events_.size() >= kMaxComponents) {
    throw conflict("", "the density already has " + std::to_string(kMaxComponents) + " components");
  }
  c.expires_at_ms = now_ms + static_cast<std::int64_t>(std::ceil(c.ttl_s * 1000.0));
  c.id = fresh_id('e');
  events_.push_back(c);
  return events_.back();
}

void DensityBook::check(const DensityLimits& limits) const {
  as_request([&] {
    limits.check_base(base_, "base");
    for (std::size_t k = 0; k < gaussians_.size(); ++k)
      limits.check_gaussian(gaussians_[k].sigma, gaussians_[k].weight, f::index("gaussians", k));
    for (std::size_t k = 0; k < events_.size(); ++k)
      limits.check_gaussian(events_[k].sigma, events_[k].weight, f::index("events", k));
  });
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
    f::Object j(doc, "density");
    book.base_ = j.non_negative("base");
    const json& gaussians = f::array(j.at("gaussians"), "density.gaussians");
    for (std::size_t k = 0; k < gaussians.size(); ++k) {
      book.gaussians_.push_back(parse_gaussian(gaussians[k], f::index("density.gaussians", k)));
      if (book.gaussians_.back().id.empty())
        throw f::FieldError(f::index("density.gaussians", k) + ".id", "missing");
    }
    const json& events = f::array(j.at("events"), "density.events");
    for (std::size_t k = 0; k < events.size(); ++k)
      book.events_.push_back(parse_event(events[k], f::index("density.events", k), true));
    book.next_id_ = static_cast<std::uint64_t>(f::integer(
        j.at("next_id"), "density.next_id", 1, std::numeric_limits<std::int64_t>::max()));
    j.finish();
    return book;
  } catch (const f::FieldError& e) {
    throw std::invalid_argument(e.what());
  }
}

}  // namespace ptzcov::daemon
