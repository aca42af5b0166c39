#include "sessions.hpp"

#include <algorithm>
#include <vector>

namespace ptzcov::api {

PeerTable::Key PeerTable::key_of(const boost::asio::ip::address& address) noexcept {
  Key key{};
  if (address.is_v4()) {
    const auto bytes = address.to_v4().to_bytes();
    std::copy(bytes.begin(), bytes.end(), key.begin());
    return key;
  }
  const auto v6 = address.to_v6();
  if (v6.is_v4_mapped())
    return key_of(boost::asio::ip::make_address_v4(boost::asio::ip::v4_mapped, v6));
  const auto bytes = v6.to_bytes();
  std::copy(bytes.begin(), bytes.begin() + 8, key.begin());  // the /64
  key[15] = 1;  // never equal to an IPv4 key, whose last 12 bytes are 0
  return key;
}

bool PeerTable::try_add(const Key& peer, int limit) {
  std::lock_guard lock(mutex_);
  int& open = open_[peer];
  if (open >= limit) {
    if (open == 0) open_.erase(peer);
    return false;
  }
  ++open;
  return true;
}

void PeerTable::remove(const Key& peer) noexcept {
  std::lock_guard lock(mutex_);
  const auto it = open_.find(peer);
  if (it == open_.end()) return;
  if (--it->second <= 0) open_.erase(it);
}

bool SessionRegistry::add(const std::shared_ptr<Session>& session) {
  std::lock_guard lock(mutex_);
  if (stopping_) return false;
  sessions_.emplace(session.get(), session);
  return true;
}

void SessionRegistry::remove(const Session* session) noexcept {
  std::lock_guard lock(mutex_);
  sessions_.erase(session);
  if (sessions_.empty()) empty_.notify_all();
}

bool SessionRegistry::stopping() const {
  std::lock_guard lock(mutex_);
  return stopping_;
}

void SessionRegistry::shutdown_all() {
  std::vector<std::shared_ptr<Session>> live;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (const auto& [key, weak] : sessions_) {
      if (auto s = weak.lock()) live.push_back(std::move(s));
    }
  }
  for (const auto& s : live) s->shutdown();
}

bool SessionRegistry::wait_empty(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return empty_.wait_for(lock, timeout, [this] { return sessions_.empty(); });
}

}  // namespace ptzcov::api
