#pragma once
// A small MCAP reader (https://mcap.dev/spec) for what fdi-monitor --record writes
// (mcap_writer.hpp): a file read as a stream, from the start, every message in file order, each
// chunk decompressed (zstd or none) and its CRC checked. A file cut short (a recorder killed
// with SIGKILL) is read up to its last whole chunk: complete() then says false. No index is
// needed (the summary is not read).
#include <cstdint>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace fdi::mcap {

/// A file that is not MCAP, a record that does not parse, a chunk whose CRC is wrong or whose
/// compression is unknown: the message names the file and the byte offset.
struct McapError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

/// Throws McapError unless `path` can be read and starts with the MCAP magic (a cheap check
/// before a program sets anything up).
void check_is_mcap(const std::string& path);

class McapReader {
 public:
  /// Reads `path` whole into memory (recordings of a run: megabytes) and checks its magic.
  explicit McapReader(const std::string& path);
  /// The next message in file order; false at the end of the data (or of a file cut short).
  bool next(McapMessage& m);
  /// Every channel and schema seen so far (each is recorded before its first message).
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  /// The footer was reached: the file is whole (only meaningful once next() returned false).
  bool complete() const { return complete_; }

 private:
  /// Parses records from `pos` on until at least one message is queued or the data ends.
  void parse_more();
  /// One record's content; `in_chunk` for the records inside a chunk.
  void record(std::uint8_t opcode, const std::uint8_t* p, std::size_t n, bool in_chunk, std::size_t at);

  std::string path_;
  std::vector<std::uint8_t> file_;
  std::size_t pos_ = 0;
  bool data_end_ = false;  // DataEnd, Footer or the end of a cut file reached
  bool complete_ = false;
  std::deque<McapMessage> pending_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::map<std::uint16_t, McapSchema> schemas_;
};

}  // namespace fdi::mcap
