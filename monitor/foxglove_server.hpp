#pragma once
// fdi-monitor --foxglove ADDR:PORT: a Foxglove WebSocket server (protocol foxglove.websocket.v1,
// https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md) so that Foxglove Studio plots
// the live vehicle. The data model is the recordings' (recorder.hpp): one channel per (DDS topic,
// group), topic "<dds topic>/<group id>", schema the IDL text (encoding "omgidl") named by the
// type, messages the samples' CDR with their encapsulation header (encoding "cdr").
//
// What it speaks (the server side of the spec, read-only: no capability declared):
//   - the WebSocket handshake must offer the subprotocol "foxglove.websocket.v1" (any path);
//     a client that does not, or a plain HTTP request, gets an HTTP error and is closed;
//   - on connect: "serverInfo", then one "advertise" of every channel so far; a channel added
//     later is advertised to every client at once;
//   - client "subscribe" / "unsubscribe" (a "status" warning for an unknown channel or
//     subscription, an error for a reused subscription id or a text that is not JSON); any
//     other op and every client binary frame are ignored;
//   - each published message goes to every client subscribed to its channel as a binary
//     "Message Data" frame: 0x01, uint32 LE subscription id, uint64 LE timestamp (ns), payload.
//
// Threading: one io thread of its own. add_channel() and publish() may be called from any thread;
// publish() never waits on a client: each client has a bounded queue (kMaxQueuedMessages), beyond
// which its oldest message is dropped (counted by dropped_messages()). The destructor stops the io
// thread and closes every connection.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace fdi::monitor {

class FoxgloveServer {
 public:
  /// Messages queued for one client at most; beyond, its oldest message is dropped (counted).
  /// (The server's own text frames, serverInfo / advertise / status, are never dropped.)
  static constexpr std::size_t kMaxQueuedMessages = 1000;
  /// The subprotocol a client must offer.
  static constexpr const char* kSubprotocol = "foxglove.websocket.v1";

  /// listen: "IPV4:PORT" (port 0: any free one); server_name: serverInfo's "name". Throws
  /// std::runtime_error when the address does not parse or cannot be bound
  /// ("cannot listen on 127.0.0.1:80: Permission denied (bind)").
  FoxgloveServer(const std::string& listen, std::string server_name);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  std::uint16_t port() const;  ///< the bound port
  std::string url() const;     ///< "ws://ADDR:PORT"

  /// A channel, advertised to every client now and to each new one; returns its id (1, 2, ...).
  /// Thread-safe. encoding: the messages' ("cdr"); schema_encoding: the schema's ("omgidl").
  std::uint32_t add_channel(const std::string& topic, const std::string& encoding, const std::string& schema_name,
                            const std::string& schema, const std::string& schema_encoding);

  /// One message on a channel to every client subscribed to it (a binary "Message Data" frame
  /// stamped log_time_ns). Thread-safe; never blocks on a client. An unknown channel id: nothing.
  void publish(std::uint32_t channel_id, std::uint64_t log_time_ns, const std::uint8_t* data, std::size_t size);

  /// Messages dropped so far because a client's queue was full (all clients together).
  std::uint64_t dropped_messages() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace fdi::monitor
