// The HTTP/1.1 session of one accepted connection (plain or TLS): reads requests under the
// size and time limits, hands them to the router off the I/O threads, writes the responses,
// and passes authenticated /api/v1/stream upgrades on to a WebSocket session.
#pragma once

#include <memory>

#include <boost/asio/ip/tcp.hpp>

#include "sessions.hpp"

namespace ptzcov::api {

void run_http_session(std::shared_ptr<SharedState> state, boost::asio::ip::tcp::socket socket,
                      ConnectionSlot slot);

}  // namespace ptzcov::api
