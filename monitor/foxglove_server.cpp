// The Foxglove WebSocket server (foxglove_server.hpp): Boost.Beast's HTTP parser and WebSocket
// stream on one io_context thread, as the dashboard's server (web_server.cpp).
//
// Who touches what: each session's stream, buffers and the frame being written are the io
// thread's alone. The channels, the set of sessions and, per session, its subscriptions, its
// queue of frames and whether its write loop is idle are guarded by Impl::mu: publish() and
// add_channel() (any thread) queue frames under it and, when the session's write loop is idle,
// post one call to it on the io thread; the loop takes the frames out under it.
#include "foxglove_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

namespace fdi::monitor {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kHttpServerName = "fdi-monitor";
constexpr std::size_t kMaxConnections = 128;           // beyond: accepted and closed at once
constexpr std::size_t kMaxRequestBody = 4096;          // an upgrade request carries none
constexpr std::uint32_t kMaxRequestHeader = 16 * 1024;
constexpr std::size_t kMaxClientMessage = 64 * 1024;   // a subscribe of many channels fits
constexpr auto kRequestTimeout = std::chrono::seconds(10);
constexpr std::size_t kMessageDataHeader = 1 + 4 + 8;  // opcode, subscription id, timestamp
constexpr std::uint8_t kOpMessageData = 0x01;
constexpr int kStatusWarning = 1;
constexpr int kStatusError = 2;

/// "IPV4:PORT" -> endpoint; throws std::runtime_error saying what is wrong.
tcp::endpoint parse_listen(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size())
    throw std::runtime_error("cannot listen on '" + listen + "': expected IPV4:PORT, e.g. 127.0.0.1:8765");
  boost::system::error_code ec;
  const auto address = asio::ip::make_address_v4(listen.substr(0, colon), ec);
  if (ec)
    throw std::runtime_error("cannot listen on '" + listen + "': '" + listen.substr(0, colon) +
                             "' is not an IPv4 address");
  const std::string port_text = listen.substr(colon + 1);
  unsigned long port = 0;
  bool ok = port_text.size() <= 5 && port_text.find_first_not_of("0123456789") == std::string::npos;
  if (ok) {
    port = std::stoul(port_text);
    ok = port <= std::numeric_limits<std::uint16_t>::max();
  }
  if (!ok) throw std::runtime_error("cannot listen on '" + listen + "': '" + port_text + "' is not a port (0-65535)");
  return {address, static_cast<std::uint16_t>(port)};
}

std::string_view to_sv(beast::string_view s) { return {s.data(), s.size()}; }

/// Whether the request's Sec-WebSocket-Protocol fields (comma-separated tokens) offer ours.
bool offers_subprotocol(const http::request<http::string_body>& req) {
  const std::string_view wanted = FoxgloveServer::kSubprotocol;
  const auto range = req.equal_range(http::field::sec_websocket_protocol);
  for (auto it = range.first; it != range.second; ++it) {
    const std::string_view value = to_sv(it->value());
    std::size_t begin = 0;
    while (begin <= value.size()) {
      std::size_t end = value.find(',', begin);
      if (end == std::string_view::npos) end = value.size();
      std::string_view token = value.substr(begin, end - begin);
      while (!token.empty() && (token.front() == ' ' || token.front() == '\t')) token.remove_prefix(1);
      while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
      if (token == wanted) return true;
      begin = end + 1;
    }
  }
  return false;
}

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

/// A uint32 JSON value (ids); nullopt when it is anything else.
std::optional<std::uint32_t> as_u32(const json& obj, const char* key) {
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_number_unsigned()) return std::nullopt;
  const auto v = it->get<std::uint64_t>();
  if (v > std::numeric_limits<std::uint32_t>::max()) return std::nullopt;
  return static_cast<std::uint32_t>(v);
}

std::string status_text(int level, const std::string& message) {
  json j;
  j["op"] = "status";
  j["level"] = level;
  j["message"] = message;
  return dump(j);
}

}  // namespace

class FoxgloveSession;

struct FoxgloveServer::Impl {
  asio::io_context ioc{1};  // first: destroyed last (the sessions' sockets are its)
  tcp::acceptor acceptor{ioc};
  std::string name;
  std::string session_id;
  std::string address;
  std::uint16_t bound_port = 0;
  std::atomic<std::uint64_t> dropped{0};
  bool stopping = false;  // io thread only
  std::thread thread;

  std::mutex mu;
  // --- guarded by mu ---
  std::map<std::uint32_t, json> channels;  // id -> its advertised object
  std::uint32_t next_channel = 1;
  std::set<std::shared_ptr<FoxgloveSession>> sessions;  // every connection, before and after its handshake

  void accept();
  void close_all();
  /// {"op":"serverInfo",...} and, when there are channels, {"op":"advertise",...} of them all (under mu).
  std::shared_ptr<const std::string> server_info_text() const;
  std::shared_ptr<const std::string> advertise_all_text() const;
};

// One client: the HTTP upgrade (our subprotocol or refused), then the protocol.
class FoxgloveSession : public std::enable_shared_from_this<FoxgloveSession> {
 public:
  /// What a frame is: the server's own text (never dropped), a status reply (not queued when the
  /// queue is full) or a message (the oldest dropped when it is full).
  enum class Kind { control, status, data };
  struct Frame {
    Kind kind = Kind::control;
    std::shared_ptr<const std::string> text;                  // control, status
    std::array<std::uint8_t, kMessageDataHeader> header{};    // data
    std::shared_ptr<const std::vector<std::uint8_t>> payload;  // data (shared by the clients)
  };

  FoxgloveSession(FoxgloveServer::Impl& server, tcp::socket&& socket) : server_(server), ws_(std::move(socket)) {}

  // --- io thread ---
  void start() {
    parser_.emplace();
    parser_->body_limit(kMaxRequestBody);
    parser_->header_limit(kMaxRequestHeader);
    beast::get_lowest_layer(ws_).expires_after(kRequestTimeout);
    http::async_read(ws_.next_layer(), buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  void close() {
    closed_ = true;
    beast::error_code ec;
    auto& sock = beast::get_lowest_layer(ws_).socket();
    sock.shutdown(tcp::socket::shutdown_both, ec);
    sock.close(ec);
  }

  // --- under server.mu ---
  /// Queues a frame (once the handshake is done); posts the write loop when it is idle.
  void enqueue_locked(Frame f) {
    if (!ready_) return;
    if (queue_.size() >= FoxgloveServer::kMaxQueuedMessages) {
      if (f.kind == Kind::status) return;  // a client that floods us with bad requests and reads nothing
      if (f.kind == Kind::data) {
        for (auto it = queue_.begin(); it != queue_.end(); ++it) {
          if (it->kind != Kind::data) continue;
          queue_.erase(it);
          server_.dropped.fetch_add(1, std::memory_order_relaxed);
          break;
        }
      }
    }
    queue_.push_back(std::move(f));
    if (idle_) {
      idle_ = false;
      asio::post(server_.ioc, [self = shared_from_this()] { self->write_next(); });
    }
  }

  /// The subscription of this client to a channel, if any.
  std::optional<std::uint32_t> subscription_locked(std::uint32_t channel) const {
    const auto it = by_channel_.find(channel);
    if (it == by_channel_.end() || !ready_) return std::nullopt;
    return it->second;
  }

 private:
  void on_request(beast::error_code ec) {
    if (ec || server_.stopping) return fail();
    req_ = parser_->release();
    if (!websocket::is_upgrade(req_))
      return refuse(http::status::upgrade_required,
                    "a Foxglove WebSocket server: connect with the subprotocol foxglove.websocket.v1\n");
    if (!offers_subprotocol(req_))
      return refuse(http::status::bad_request, "the WebSocket subprotocol foxglove.websocket.v1 is required\n");
    beast::get_lowest_layer(ws_).expires_never();  // the websocket stream's own timeouts from here
    websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
    t.idle_timeout = std::chrono::seconds(20);  // pings a silent client, drops a dead one
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::server, kHttpServerName);
      res.set(http::field::sec_websocket_protocol, FoxgloveServer::kSubprotocol);
    }));
    ws_.read_message_max(kMaxClientMessage);
    ws_.async_accept(req_, [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  void refuse(http::status status, const char* why) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req_.version());
    res->set(http::field::server, kHttpServerName);
    res->set(http::field::content_type, "text/plain; charset=utf-8");
    res->set(http::field::cache_control, "no-store");
    if (status == http::status::upgrade_required) res->set(http::field::upgrade, "websocket");
    res->keep_alive(false);
    res->body() = why;
    res->prepare_payload();
    beast::get_lowest_layer(ws_).expires_after(kRequestTimeout);
    http::async_write(ws_.next_layer(), *res,
                      [self = shared_from_this(), res](beast::error_code, std::size_t) { self->fail(); });
  }

  void on_accept(beast::error_code ec) {
    if (ec || server_.stopping) return fail();
    {
      // under the lock of add_channel(): every channel advertised exactly once, in order
      std::lock_guard<std::mutex> lock(server_.mu);
      ready_ = true;
      idle_ = true;
      enqueue_locked({Kind::control, server_.server_info_text(), {}, nullptr});
      if (!server_.channels.empty()) enqueue_locked({Kind::control, server_.advertise_all_text(), {}, nullptr});
    }
    read();
  }

  void read() {
    ws_.async_read(rbuf_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->fail();
      if (self->ws_.got_text()) self->on_text(beast::buffers_to_string(self->rbuf_.data()));
      // a binary frame (client publishing, service calls): not a capability of ours, ignored
      self->rbuf_.consume(self->rbuf_.size());
      self->read();
    });
  }

  void on_text(const std::string& text) {
    const json m = json::parse(text, nullptr, false);
    std::lock_guard<std::mutex> lock(server_.mu);
    const auto status = [this](int level, const std::string& message) {
      enqueue_locked({Kind::status, std::make_shared<const std::string>(status_text(level, message)), {}, nullptr});
    };
    if (m.is_discarded() || !m.is_object()) return status(kStatusError, "a client message that is not a JSON object");
    const auto op_it = m.find("op");
    if (op_it == m.end() || !op_it->is_string()) return status(kStatusError, "a client message without \"op\"");
    const std::string& op = op_it->get_ref<const std::string&>();
    if (op == "subscribe") {
      const auto subs = m.find("subscriptions");
      if (subs == m.end() || !subs->is_array()) return status(kStatusError, "subscribe without \"subscriptions\"");
      for (const json& s : *subs) {
        const auto id = s.is_object() ? as_u32(s, "id") : std::nullopt;
        const auto channel = s.is_object() ? as_u32(s, "channelId") : std::nullopt;
        if (!id || !channel) {
          status(kStatusError, "a subscription without a uint32 \"id\" and \"channelId\"; ignored");
          continue;
        }
        if (subscriptions_.count(*id)) {
          status(kStatusError, "subscription id " + std::to_string(*id) + " is already used; ignored");
          continue;
        }
        if (!server_.channels.count(*channel)) {
          status(kStatusWarning, "channel " + std::to_string(*channel) + " is not available; subscription ignored");
          continue;
        }
        if (by_channel_.count(*channel)) {
          status(kStatusWarning, "already subscribed to channel " + std::to_string(*channel) + "; ignored");
          continue;
        }
        subscriptions_.emplace(*id, *channel);
        by_channel_.emplace(*channel, *id);
      }
    } else if (op == "unsubscribe") {
      const auto ids = m.find("subscriptionIds");
      if (ids == m.end() || !ids->is_array()) return status(kStatusError, "unsubscribe without \"subscriptionIds\"");
      for (const json& v : *ids) {
        const bool u32 = v.is_number_unsigned() && v.get<std::uint64_t>() <= std::numeric_limits<std::uint32_t>::max();
        const auto it = u32 ? subscriptions_.find(static_cast<std::uint32_t>(v.get<std::uint64_t>())) : subscriptions_.end();
        if (it == subscriptions_.end()) {
          status(kStatusWarning, "no subscription " + dump(v) + "; unsubscribe ignored");
          continue;
        }
        by_channel_.erase(it->second);
        subscriptions_.erase(it);
      }
    }
    // any other op (parameters, services, client channels...): not a capability of ours, ignored
  }

  void write_next() {
    {
      std::lock_guard<std::mutex> lock(server_.mu);
      if (!ready_) return;
      if (queue_.empty()) {
        idle_ = true;
        return;
      }
      inflight_ = std::move(queue_.front());
      queue_.pop_front();
    }
    auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->inflight_ = Frame{};
      if (ec) return self->fail();
      self->write_next();
    };
    if (inflight_.kind == Kind::data) {
      ws_.binary(true);
      const std::array<asio::const_buffer, 2> buffers{asio::buffer(inflight_.header), asio::buffer(*inflight_.payload)};
      ws_.async_write(buffers, std::move(done));
    } else {
      ws_.text(true);
      ws_.async_write(asio::buffer(*inflight_.text), std::move(done));
    }
  }

  void fail() {
    if (!closed_) close();
    std::lock_guard<std::mutex> lock(server_.mu);
    ready_ = false;
    idle_ = false;  // no more posts
    queue_.clear();
    subscriptions_.clear();
    by_channel_.clear();
    server_.sessions.erase(shared_from_this());
  }

  FoxgloveServer::Impl& server_;
  // io thread only
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;  // the HTTP request
  beast::flat_buffer rbuf_;    // the client's messages
  std::optional<http::request_parser<http::string_body>> parser_;
  http::request<http::string_body> req_;
  Frame inflight_;
  bool closed_ = false;
  // under server.mu
  bool ready_ = false;  // the handshake is done and the connection open: frames are queued
  bool idle_ = false;   // no write in flight and none posted
  std::deque<Frame> queue_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel id
  std::map<std::uint32_t, std::uint32_t> by_channel_;     // channel id -> subscription id
};

std::shared_ptr<const std::string> FoxgloveServer::Impl::server_info_text() const {
  json j;
  j["op"] = "serverInfo";
  j["name"] = name;
  j["capabilities"] = json::array();
  j["supportedEncodings"] = json::array({"cdr"});
  j["metadata"] = json::object();
  j["sessionId"] = session_id;
  return std::make_shared<const std::string>(dump(j));
}

std::shared_ptr<const std::string> FoxgloveServer::Impl::advertise_all_text() const {
  json j;
  j["op"] = "advertise";
  j["channels"] = json::array();
  for (const auto& [id, channel] : channels) j["channels"].push_back(channel);
  return std::make_shared<const std::string>(dump(j));
}

void FoxgloveServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (stopping || !acceptor.is_open()) return;
    if (!ec) {
      std::shared_ptr<FoxgloveSession> s;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (sessions.size() < kMaxConnections) {
          s = std::make_shared<FoxgloveSession>(*this, std::move(socket));
          sessions.insert(s);
        }
      }
      if (s) {
        s->start();
      } else {
        beast::error_code ignored;
        socket.close(ignored);
      }
    }
    accept();  // an accept error (EMFILE, ...) never stops the server
  });
}

void FoxgloveServer::Impl::close_all() {
  stopping = true;
  beast::error_code ec;
  acceptor.close(ec);
  std::set<std::shared_ptr<FoxgloveSession>> all;
  {
    std::lock_guard<std::mutex> lock(mu);
    all.swap(sessions);
  }
  for (const auto& s : all) s->close();
}

FoxgloveServer::FoxgloveServer(const std::string& listen, std::string server_name)
    : impl_(std::make_shared<Impl>()) {
  const tcp::endpoint ep = parse_listen(listen);
  Impl& im = *impl_;
  im.name = std::move(server_name);
  // a new id per start: a client that reconnects sees that the server restarted
  im.session_id = std::to_string(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  beast::error_code ec;
  const auto fail = [&](const char* what) {
    throw std::runtime_error("cannot listen on " + listen + ": " + ec.message() + " (" + what + ")");
  };
  im.acceptor.open(ep.protocol(), ec);
  if (ec) fail("socket");
  im.acceptor.set_option(asio::socket_base::reuse_address(true), ec);  // restart at once on the same port
  if (ec) fail("SO_REUSEADDR");
  im.acceptor.bind(ep, ec);
  if (ec) fail("bind");
  im.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) fail("listen");
  im.address = ep.address().to_string();
  im.bound_port = im.acceptor.local_endpoint(ec).port();
  if (ec) fail("local address");
  im.accept();
  im.thread = std::thread([&im] {
    for (;;) {
      try {
        im.ioc.run();
        return;
      } catch (const std::exception&) {
        // a handler threw (not expected); keep serving
      }
    }
  });
}

FoxgloveServer::~FoxgloveServer() {
  Impl& im = *impl_;
  asio::post(im.ioc, [&im] {
    im.close_all();
    im.ioc.stop();  // what is left (aborted handlers) is destroyed with the io_context
  });
  if (im.thread.joinable()) im.thread.join();
}

std::uint16_t FoxgloveServer::port() const { return impl_->bound_port; }

std::string FoxgloveServer::url() const { return "ws://" + impl_->address + ":" + std::to_string(impl_->bound_port); }

std::uint32_t FoxgloveServer::add_channel(const std::string& topic, const std::string& encoding,
                                          const std::string& schema_name, const std::string& schema,
                                          const std::string& schema_encoding) {
  Impl& im = *impl_;
  std::lock_guard<std::mutex> lock(im.mu);
  const std::uint32_t id = im.next_channel++;
  json c;
  c["id"] = id;
  c["topic"] = topic;
  c["encoding"] = encoding;
  c["schemaName"] = schema_name;
  c["schema"] = schema;
  c["schemaEncoding"] = schema_encoding;
  json a;
  a["op"] = "advertise";
  a["channels"] = json::array({c});
  im.channels.emplace(id, std::move(c));
  const auto text = std::make_shared<const std::string>(dump(a));
  for (const auto& s : im.sessions) s->enqueue_locked({FoxgloveSession::Kind::control, text, {}, nullptr});
  return id;
}

void FoxgloveServer::publish(std::uint32_t channel_id, std::uint64_t log_time_ns, const std::uint8_t* data,
                             std::size_t size) {
  Impl& im = *impl_;
  std::shared_ptr<const std::vector<std::uint8_t>> payload;  // made for the first subscriber, shared
  std::lock_guard<std::mutex> lock(im.mu);
  if (!im.channels.count(channel_id)) return;
  for (const auto& s : im.sessions) {
    const auto sub = s->subscription_locked(channel_id);
    if (!sub) continue;
    if (!payload) payload = std::make_shared<const std::vector<std::uint8_t>>(data, data + size);
    FoxgloveSession::Frame f;
    f.kind = FoxgloveSession::Kind::data;
    f.header[0] = kOpMessageData;
    for (int i = 0; i < 4; ++i) f.header[1 + i] = static_cast<std::uint8_t>(*sub >> (8 * i));
    for (int i = 0; i < 8; ++i) f.header[5 + i] = static_cast<std::uint8_t>(log_time_ns >> (8 * i));
    f.payload = payload;
    s->enqueue_locked(std::move(f));
  }
}

std::uint64_t FoxgloveServer::dropped_messages() const { return impl_->dropped.load(std::memory_order_relaxed); }

}  // namespace fdi::monitor
