// The /api/v1/stream WebSocket session: the Service's initial state, then every message it
// publishes, in order; a client that falls more than ws_max_queue messages behind is dropped.
#pragma once

#include <memory>
#include <string>

#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/ssl/ssl_stream.hpp>

#include "sessions.hpp"

namespace ptzcov::api {

using UpgradeRequest = boost::beast::http::request<boost::beast::http::string_body>;

// Takes over an HTTP session's authenticated upgrade request; `protocol` is echoed in
// Sec-WebSocket-Protocol when not empty.
void run_websocket_session(std::shared_ptr<SharedState> state, boost::beast::tcp_stream stream,
                           UpgradeRequest request, std::string protocol, ConnectionSlot slot);
void run_websocket_session(std::shared_ptr<SharedState> state,
                           boost::beast::ssl_stream<boost::beast::tcp_stream> stream,
                           UpgradeRequest request, std::string protocol, ConnectionSlot slot);

}  // namespace ptzcov::api
