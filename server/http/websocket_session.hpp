#pragma once
// The server side of one upgraded connection (see websocket.hpp): the handshake, a read loop
// handing messages to the route, and a write queue with slots, a byte budget and a write timeout.
// Everything runs on the connection's strand; the public members post to it.

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/http.hpp>

#include "http/websocket.hpp"

namespace porthos::http {

// Starts the handshake for `request` on `socket`; the connection lives as long as it is open.
// `keep_alive` is held until then (the server's count of open connections). Returns the
// connection (for closing it at shutdown).
WebSocketConnectionPtr start_websocket(
    boost::asio::ip::tcp::socket socket,
    boost::beast::http::request<boost::beast::http::string_body> request,
    std::shared_ptr<void> keep_alive, std::string remote, const WebSocketLimits& limits,
    WebSocketAccept accept);

}  // namespace porthos::http
