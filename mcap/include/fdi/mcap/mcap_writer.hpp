// A small MCAP file writer (https://mcap.dev/spec), written for fdi-monitor --record: the DDS
// messages it receives, as their CDR bytes, in a file Foxglove Studio, PlotJuggler and
// @mcap/core open. No DDS here: the caller hands in schemas (e.g. the IDL text), channels and
// serialized messages.
//
// Layout of the file written:
//   magic, Header,
//   data section: Chunk, MessageIndex per channel of that chunk, Chunk, MessageIndex..., DataEnd,
//   summary section: Schema*, Channel*, Statistics, ChunkIndex*,
//   summary offsets: one SummaryOffset per non-empty group above,
//   Footer, magic.
// A channel's Schema and Channel records also go into the chunk of its first message, before
// that message, so a stream reader reading from the start always knows them.
//
// Crash safety: every chunk (with its message indexes) reaches the file with one write(2) when
// it closes, so a killed process leaves a file readable (by a stream reader) up to its last
// whole chunk; only close() writes the summary that indexed readers need.
//
// Not thread-safe: the caller serialises all calls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fdi::mcap {

class McapWriter {
 public:
  struct Options {
    std::string compression = "zstd";           // "zstd" (level 3) or "" (chunks stored as they are)
    std::size_t chunk_bytes = 256 * 1024;        // close a chunk when its uncompressed records reach this
    std::int64_t chunk_ns = 1'000'000'000;       // ... or when a message is this much later than its first (<= 0: never)
    std::string library = "fdi-monitor";         // Header.library
    std::string profile = "";                    // Header.profile ("" = none; "ros2" etc. not used here)
  };

  /// Creates (or truncates) `path` and writes the magic and the Header at once. Throws
  /// std::runtime_error naming the path and strerror when the file cannot be created or written,
  /// std::invalid_argument for an unknown compression.
  McapWriter(const std::string& path, Options o);
  /// close() if not closed yet; never throws (an error is lost: call close() to see it).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema (e.g. name "fdi::msg::Health", encoding "omgidl", data the IDL text).
  /// Returns its id: 1, 2, ... (0 means "no schema" in MCAP).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Registers a channel (a topic) of schema `schema_id` (0: no schema) whose messages are
  /// encoded as `message_encoding` (e.g. "cdr"). Returns its id: 1, 2, ...
  /// Throws std::invalid_argument for an unknown schema id.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  /// Appends one message to the open chunk (closing it first when the message is chunk_ns or
  /// more after the chunk's first one, and after it when the chunk reached chunk_bytes).
  /// Throws std::invalid_argument for an unknown channel, std::logic_error after close(),
  /// std::runtime_error (path, strerror) when writing the file failed.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  /// Writes the last chunk, DataEnd, the summary, the summary offsets, the Footer and the magic,
  /// and closes the file. Idempotent. Throws std::runtime_error when writing failed; after a
  /// failed write (e.g. disk full) it writes nothing more and only closes the file, which stays
  /// readable up to its last whole chunk.
  void close();
  /// Messages accepted by write() so far.
  std::uint64_t messages() const { return message_count_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id;
    std::uint16_t schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
    bool written = false;         // its Channel record is in the data section already
    std::uint64_t messages = 0;   // for Statistics.channel_message_counts
  };
  // What the summary's ChunkIndex records need about each chunk written.
  struct ChunkInfo {
    std::uint64_t start_time_ns, end_time_ns;
    std::uint64_t start_offset, length;                   // of the Chunk record in the file
    std::map<std::uint16_t, std::uint64_t> index_offsets;  // channel -> its MessageIndex record's offset
    std::uint64_t index_length;                           // bytes of the MessageIndex records after it
    std::uint64_t compressed_size, uncompressed_size;
  };

  void flush_chunk();
  void write_tail();  // close(): the last chunk, DataEnd, summary, summary offsets, Footer, magic
  void write_file(const std::vector<std::uint8_t>& bytes);
  void check_open() const;

  std::string path_;
  Options options_;
  int fd_ = -1;
  bool closed_ = false;
  bool failed_ = false;               // a write(2) failed: the file ends with a partial record
  std::uint64_t file_offset_ = 0;      // bytes written so far
  std::uint32_t data_crc_ = 0;         // CRC32 of those bytes (for DataEnd)

  std::vector<Schema> schemas_;        // id = index + 1
  std::vector<Channel> channels_;      // id = index + 1
  std::vector<bool> schema_written_;   // its Schema record is in the data section already

  // The open chunk: its uncompressed records, times and per-channel (log time, offset) index.
  std::vector<std::uint8_t> chunk_records_;
  bool chunk_has_messages_ = false;
  std::uint64_t chunk_first_time_ns_ = 0, chunk_start_time_ns_ = 0, chunk_end_time_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;

  std::vector<ChunkInfo> chunks_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ns_ = 0, end_time_ns_ = 0;  // over all messages
};

}  // namespace fdi::mcap
