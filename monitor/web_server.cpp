// The dashboard's server (web_server.hpp): Boost.Beast's HTTP parser and WebSocket stream on
// one io_context thread. Read-only: GET (and HEAD) of the embedded page, /api/status and /ws.
#include "web_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast.hpp>

#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

namespace fdi::monitor {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

constexpr const char* kCsp = "default-src 'self'; connect-src 'self'; img-src 'self' data:";
constexpr const char* kServerName = "fdi-monitor";
constexpr std::size_t kMaxConnections = 256;           // beyond: accepted and closed at once
constexpr std::size_t kMaxRequestBody = 4096;          // GET requests carry none
constexpr std::uint32_t kMaxRequestHeader = 16 * 1024;
constexpr std::size_t kMaxClientMessage = 4096;        // what a WebSocket client may send (ignored)
constexpr auto kHttpTimeout = std::chrono::seconds(30);

/// "IPV4:PORT" -> endpoint; throws std::runtime_error saying what is wrong.
tcp::endpoint parse_listen(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size())
    throw std::runtime_error("cannot listen on '" + listen + "': expected IPV4:PORT, e.g. 127.0.0.1:8080");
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

}  // namespace

std::string listen_problem(const std::string& listen) {
  try {
    parse_listen(listen);
    return "";
  } catch (const std::runtime_error& e) {
    return e.what();
  }
}

class HttpSession;
class WsSession;

struct WebServer::Impl {
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::function<std::string()> status;
  std::function<std::string()> snapshot;
  std::map<std::string, const WebAsset*, std::less<>> assets;
  std::string address;
  std::uint16_t bound_port = 0;
  std::atomic<std::uint64_t> dropped{0};
  bool stopping = false;  // io thread only
  // the open connections (io thread only): closed by the destructor
  std::set<std::shared_ptr<HttpSession>> http_sessions;
  std::set<std::shared_ptr<WsSession>> ws_sessions;
  std::thread thread;

  std::size_t connections() const { return http_sessions.size() + ws_sessions.size(); }
  void accept();
  void close_all();
};

// One WebSocket client: the snapshot, then every broadcast, in order; a bounded queue.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(WebServer::Impl& server, beast::tcp_stream&& stream) : server_(server), ws_(std::move(stream)) {}

  void start(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();  // the websocket stream's own timeouts from here
    websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
    t.idle_timeout = std::chrono::seconds(20);  // pings a silent client, drops a dead one
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::server, kServerName);
      res.set("Content-Security-Policy", kCsp);
    }));
    ws_.read_message_max(kMaxClientMessage);
    ws_.text(true);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void send(std::shared_ptr<const std::string> msg) {
    if (!open_) return;
    if (queue_.size() >= WebServer::kMaxQueuedMessages) {
      queue_.pop_front();
      server_.dropped.fetch_add(1, std::memory_order_relaxed);
    }
    queue_.push_back(std::move(msg));
    if (!inflight_) write_next();
  }

  void close() {
    open_ = false;
    beast::error_code ec;
    auto& sock = beast::get_lowest_layer(ws_).socket();
    sock.shutdown(tcp::socket::shutdown_both, ec);
    sock.close(ec);
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec || server_.stopping) return fail();
    open_ = true;
    std::string first;
    try {
      first = server_.snapshot ? server_.snapshot() : std::string("{\"type\":\"snapshot\"}");
    } catch (const std::exception&) {
      first = "{\"type\":\"snapshot\",\"error\":\"snapshot failed\"}";
    }
    send(std::make_shared<const std::string>(std::move(first)));
    read();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->fail();
      self->buffer_.clear();  // read-only: what a client sends is ignored
      self->read();
    });
  }

  void write_next() {
    if (queue_.empty() || !open_) return;
    inflight_ = std::move(queue_.front());
    queue_.pop_front();
    ws_.async_write(asio::buffer(*inflight_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->inflight_.reset();
      if (ec) return self->fail();
      self->write_next();
    });
  }

  void fail() {
    if (open_) close();
    open_ = false;
    queue_.clear();
    server_.ws_sessions.erase(shared_from_this());
  }

  WebServer::Impl& server_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  std::shared_ptr<const std::string> inflight_;
  bool open_ = false;
};

// One HTTP connection: requests in turn (keep-alive) until it upgrades to /ws or closes.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(WebServer::Impl& server, tcp::socket&& socket) : server_(server), stream_(std::move(socket)) {}

  void start() { read(); }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.socket().close(ec);
  }

 private:
  void read() {
    parser_.emplace();
    parser_->body_limit(kMaxRequestBody);
    parser_->header_limit(kMaxRequestHeader);
    stream_.expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_read(ec);
    });
  }

  void on_read(beast::error_code ec) {
    if (ec || server_.stopping) return done();
    http::request<http::string_body> req = parser_->release();
    const std::string_view target = to_sv(req.target());
    const std::string_view path = target.substr(0, target.find('?'));
    if (websocket::is_upgrade(req)) {
      if (path != "/ws") return respond(error(req, http::status::not_found, "not found\n"));
      if (req.method() != http::verb::get) return respond(error(req, http::status::method_not_allowed, "read-only\n"));
      if (!same_origin(req)) return respond(error(req, http::status::forbidden, "cross-origin WebSocket refused\n"));
      auto ws = std::make_shared<WsSession>(server_, std::move(stream_));
      server_.ws_sessions.insert(ws);
      server_.http_sessions.erase(shared_from_this());
      ws->start(std::move(req));
      return;
    }
    respond(handle(req, path));
  }

  /// A browser's WebSocket carries Origin: it must be this server's own (the page's) origin.
  static bool same_origin(const http::request<http::string_body>& req) {
    const auto origin = req.find(http::field::origin);
    if (origin == req.end()) return true;  // not a browser
    const auto host = req.find(http::field::host);
    if (host == req.end()) return false;
    return to_sv(origin->value()) == "http://" + std::string(to_sv(host->value()));
  }

  http::response<http::string_body> base(const http::request<http::string_body>& req, http::status s,
                                         std::string_view content_type) {
    http::response<http::string_body> res{s, req.version()};
    res.set(http::field::server, kServerName);
    res.set("Content-Security-Policy", kCsp);
    res.set("X-Content-Type-Options", "nosniff");
    res.set("Referrer-Policy", "no-referrer");
    res.set(http::field::content_type, beast::string_view(content_type.data(), content_type.size()));
    res.keep_alive(req.keep_alive());
    return res;
  }

  http::response<http::string_body> error(const http::request<http::string_body>& req, http::status s,
                                          std::string body) {
    auto res = base(req, s, "text/plain; charset=utf-8");
    res.set(http::field::cache_control, "no-store");
    if (s == http::status::method_not_allowed) res.set(http::field::allow, "GET, HEAD");
    res.body() = std::move(body);
    res.prepare_payload();
    return res;
  }

  http::response<http::string_body> handle(const http::request<http::string_body>& req, std::string_view path) {
    const bool head = req.method() == http::verb::head;
    if (req.method() != http::verb::get && !head)
      return error(req, http::status::method_not_allowed, "read-only: GET only\n");
    http::response<http::string_body> res;
    if (path == "/api/status") {
      std::string body;
      try {
        body = server_.status ? server_.status() : std::string("{}");
      } catch (const std::exception& e) {
        return error(req, http::status::internal_server_error, std::string("status failed: ") + e.what() + "\n");
      }
      res = base(req, http::status::ok, "application/json");
      res.set(http::field::cache_control, "no-store");
      res.body() = std::move(body);
    } else if (path == "/ws") {
      res = error(req, http::status::upgrade_required, "a WebSocket endpoint\n");
      res.set(http::field::upgrade, "websocket");
      return res;
    } else {
      const auto it = server_.assets.find(path == "/" ? std::string_view("/index.html") : path);
      if (it == server_.assets.end()) return error(req, http::status::not_found, "not found\n");
      res = base(req, http::status::ok, it->second->content_type);
      res.set(http::field::cache_control, "no-cache");
      res.body() = it->second->body;
    }
    res.prepare_payload();
    if (head) res.body().clear();  // Content-Length stays the GET's
    return res;
  }

  void respond(http::response<http::string_body>&& res) {
    auto sp = std::make_shared<http::response<http::string_body>>(std::move(res));
    const bool head_only = sp->body().empty() && sp->has_content_length();
    stream_.expires_after(kHttpTimeout);
    auto on_write = [self = shared_from_this(), sp](beast::error_code ec, std::size_t) {
      if (ec || sp->need_eof() || self->server_.stopping) return self->done();
      self->read();
    };
    if (head_only) {
      // a HEAD: the header alone, with the Content-Length of the GET
      auto sr = std::make_shared<http::response_serializer<http::string_body>>(*sp);
      http::async_write_header(stream_, *sr, [on_write, sr](beast::error_code ec, std::size_t n) { on_write(ec, n); });
    } else {
      http::async_write(stream_, *sp, on_write);
    }
  }

  void done() {
    close();
    server_.http_sessions.erase(shared_from_this());
  }

  WebServer::Impl& server_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void WebServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (stopping || !acceptor.is_open()) return;
    if (!ec) {
      if (connections() >= kMaxConnections) {
        beast::error_code ignored;
        socket.close(ignored);
      } else {
        auto s = std::make_shared<HttpSession>(*this, std::move(socket));
        http_sessions.insert(s);
        s->start();
      }
    }
    accept();  // an accept error (EMFILE, ...) never stops the server
  });
}

void WebServer::Impl::close_all() {
  stopping = true;
  beast::error_code ec;
  acceptor.close(ec);
  for (const auto& s : ws_sessions) s->close();
  for (const auto& s : http_sessions) s->close();
  ws_sessions.clear();
  http_sessions.clear();
}

WebServer::WebServer(const std::string& listen, std::function<std::string()> status,
                     std::function<std::string()> snapshot)
    : impl_(std::make_shared<Impl>()) {
  const tcp::endpoint ep = parse_listen(listen);
  Impl& im = *impl_;
  im.status = std::move(status);
  im.snapshot = std::move(snapshot);
  for (const WebAsset& a : web_assets()) im.assets.emplace(a.path, &a);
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
        // a handler threw (not expected: they catch what the callbacks throw); keep serving
      }
    }
  });
}

WebServer::~WebServer() {
  Impl& im = *impl_;
  asio::post(im.ioc, [&im] {
    im.close_all();
    im.ioc.stop();  // what is left (aborted handlers) is destroyed with the io_context
  });
  if (im.thread.joinable()) im.thread.join();
}

std::uint16_t WebServer::port() const { return impl_->bound_port; }

std::string WebServer::url() const {
  return "http://" + impl_->address + ":" + std::to_string(impl_->bound_port) + "/";
}

void WebServer::broadcast(std::string json_text) {
  auto msg = std::make_shared<const std::string>(std::move(json_text));
  Impl* im = impl_.get();
  asio::post(im->ioc, [im, msg] {
    if (im->stopping) return;
    for (const auto& s : im->ws_sessions) s->send(msg);
  });
}

std::uint64_t WebServer::dropped_messages() const { return impl_->dropped.load(std::memory_order_relaxed); }

}  // namespace fdi::monitor
