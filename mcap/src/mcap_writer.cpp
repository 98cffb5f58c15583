// MCAP writer: see mcap_writer.hpp. Record layouts follow https://mcap.dev/spec (all integers
// little-endian; a record is opcode u8 + content length u64 + content).
#include "fdi/mcap/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace fdi::mcap {
namespace {

// Record opcodes (spec: "Records").
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// The 8 bytes at both ends of the file: 0x89 "MCAP" '0' (major version) "\r\n".
constexpr std::uint8_t kMagic[] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
constexpr int kZstdLevel = 3;              // zstd's default: fast, and about what the official writers use
constexpr std::size_t kRecordPrefix = 9;   // opcode u8 + content length u64
constexpr std::size_t kFooterContent = 20; // summary_start u64 + summary_offset_start u64 + summary_crc u32

// Little-endian serialization, appended to a byte vector it refers to.
class Buffer {
 public:
  explicit Buffer(std::vector<std::uint8_t>& out) : bytes_(out) {}
  std::size_t size() const { return bytes_.size(); }

  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) { le(v, sizeof v); }
  void u32(std::uint32_t v) { le(v, sizeof v); }
  void u64(std::uint64_t v) { le(v, sizeof v); }
  void raw(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
  }
  /// String and Bytes (a schema's data): u32 length + bytes.
  void string(const std::string& s) {
    u32(length32(s.size()));
    raw(s.data(), s.size());
  }

  /// Opens a record: opcode + a length patched by end_record(). Returns the record's position.
  std::size_t begin_record(std::uint8_t opcode) {
    const std::size_t at = bytes_.size();
    u8(opcode);
    u64(0);
    return at;
  }
  void end_record(std::size_t at) { patch(at + 1, bytes_.size() - at - kRecordPrefix, sizeof(std::uint64_t)); }
  /// Opens a Map or Array: a u32 byte length patched by end_prefixed().
  std::size_t begin_prefixed() {
    const std::size_t at = bytes_.size();
    u32(0);
    return at;
  }
  void end_prefixed(std::size_t at) {
    patch(at, length32(bytes_.size() - at - sizeof(std::uint32_t)), sizeof(std::uint32_t));
  }

  static std::uint32_t length32(std::size_t n) {
    if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("mcap: field longer than 4 GiB");
    return static_cast<std::uint32_t>(n);
  }

 private:
  void le(std::uint64_t v, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void patch(std::size_t at, std::uint64_t v, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i) bytes_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }

  std::vector<std::uint8_t>& bytes_;
};

/// zlib's CRC32 (the one MCAP uses) of `size` bytes, continuing `crc` (0 to start).
std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  uLong c = crc;
  constexpr std::size_t kPiece = 1u << 30;  // zlib takes a uInt length: feed it at most 1 GiB at a time
  while (size > 0) {
    const std::size_t n = std::min(size, kPiece);
    c = crc32(c, data, static_cast<uInt>(n));
    data += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(c);
}

void schema_record(Buffer& b, std::uint16_t id, const std::string& name, const std::string& encoding,
                   const std::string& data) {
  const std::size_t r = b.begin_record(kSchema);
  b.u16(id);
  b.string(name);
  b.string(encoding);
  b.string(data);  // Bytes: u32 length + bytes, as a string
  b.end_record(r);
}

void channel_record(Buffer& b, std::uint16_t id, std::uint16_t schema_id, const std::string& topic,
                    const std::string& message_encoding, const std::map<std::string, std::string>& metadata) {
  const std::size_t r = b.begin_record(kChannel);
  b.u16(id);
  b.u16(schema_id);
  b.string(topic);
  b.string(message_encoding);
  const std::size_t m = b.begin_prefixed();
  for (const auto& [key, value] : metadata) {
    b.string(key);
    b.string(value);
  }
  b.end_prefixed(m);
  b.end_record(r);
}

std::runtime_error file_error(const std::string& what, const std::string& path, int err) {
  return std::runtime_error("mcap: " + what + " " + path + ": " + std::strerror(err));
}

}  // namespace

McapWriter::McapWriter(const std::string& path, Options o) : path_(path), options_(std::move(o)) {
  if (!options_.compression.empty() && options_.compression != "zstd")
    throw std::invalid_argument("mcap: unknown compression '" + options_.compression + "' (zstd or none)");
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);  // rw-r--r--
  if (fd_ < 0) throw file_error("cannot create", path_, errno);
  std::vector<std::uint8_t> bytes;
  Buffer b(bytes);
  b.raw(kMagic, sizeof kMagic);
  const std::size_t r = b.begin_record(kHeader);
  b.string(options_.profile);
  b.string(options_.library);
  b.end_record(r);
  try {
    write_file(bytes);
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
    // a destructor never throws; the file stays readable up to its last whole chunk
  }
  if (fd_ >= 0) ::close(fd_);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  check_open();
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max()) throw std::length_error("mcap: too many schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, data});
  schema_written_.push_back(false);
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  check_open();
  if (schema_id > schemas_.size()) throw std::invalid_argument("mcap: unknown schema id " + std::to_string(schema_id));
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max()) throw std::length_error("mcap: too many channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  check_open();
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("mcap: unknown channel id " + std::to_string(channel_id));
  // a chunk spans less than chunk_ns of log time from its first message (chunk_ns <= 0: no limit)
  if (chunk_has_messages_ && options_.chunk_ns > 0 && log_time_ns >= chunk_first_time_ns_ &&
      log_time_ns - chunk_first_time_ns_ >= static_cast<std::uint64_t>(options_.chunk_ns))
    flush_chunk();

  Buffer b(chunk_records_);  // appends to the open chunk's records
  Channel& channel = channels_[channel_id - 1];
  if (!channel.written) {
    // the first message of the channel: its schema (once) and itself before it, in this chunk
    if (channel.schema_id != 0 && !schema_written_[channel.schema_id - 1]) {
      const Schema& s = schemas_[channel.schema_id - 1];
      schema_record(b, s.id, s.name, s.encoding, s.data);
      schema_written_[channel.schema_id - 1] = true;
    }
    channel_record(b, channel.id, channel.schema_id, channel.topic, channel.message_encoding, channel.metadata);
    channel.written = true;
  }
  chunk_index_[channel_id].emplace_back(log_time_ns, b.size());  // offset in the uncompressed records
  const std::size_t r = b.begin_record(kMessage);
  b.u16(channel_id);
  b.u32(sequence);
  b.u64(log_time_ns);
  b.u64(publish_time_ns);
  b.raw(data, size);
  b.end_record(r);

  if (!chunk_has_messages_) {
    chunk_has_messages_ = true;
    chunk_first_time_ns_ = chunk_start_time_ns_ = chunk_end_time_ns_ = log_time_ns;
  } else {
    chunk_start_time_ns_ = std::min(chunk_start_time_ns_, log_time_ns);
    chunk_end_time_ns_ = std::max(chunk_end_time_ns_, log_time_ns);
  }
  if (message_count_ == 0) {
    start_time_ns_ = end_time_ns_ = log_time_ns;
  } else {
    start_time_ns_ = std::min(start_time_ns_, log_time_ns);
    end_time_ns_ = std::max(end_time_ns_, log_time_ns);
  }
  ++message_count_;
  ++channel.messages;

  if (chunk_records_.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (!chunk_has_messages_) return;
  const std::uint32_t uncompressed_crc = crc32_update(0, chunk_records_.data(), chunk_records_.size());
  std::vector<std::uint8_t> compressed;
  const std::vector<std::uint8_t>* stored = &chunk_records_;
  if (options_.compression == "zstd") {
    compressed.resize(ZSTD_compressBound(chunk_records_.size()));
    const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_records_.data(),
                                        chunk_records_.size(), kZstdLevel);
    if (ZSTD_isError(n) != 0u) throw std::runtime_error(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
    compressed.resize(n);
    stored = &compressed;
  }

  ChunkInfo info{};
  info.start_time_ns = chunk_start_time_ns_;
  info.end_time_ns = chunk_end_time_ns_;
  info.start_offset = file_offset_;
  info.compressed_size = stored->size();
  info.uncompressed_size = chunk_records_.size();

  std::vector<std::uint8_t> bytes;  // the Chunk record and its MessageIndex records
  Buffer b(bytes);
  const std::size_t r = b.begin_record(kChunk);
  b.u64(chunk_start_time_ns_);
  b.u64(chunk_end_time_ns_);
  b.u64(chunk_records_.size());
  b.u32(uncompressed_crc);
  b.string(options_.compression);
  b.u64(stored->size());
  b.raw(stored->data(), stored->size());
  b.end_record(r);
  info.length = b.size();

  for (const auto& [channel_id, entries] : chunk_index_) {
    info.index_offsets[channel_id] = file_offset_ + b.size();
    const std::size_t m = b.begin_record(kMessageIndex);
    b.u16(channel_id);
    const std::size_t a = b.begin_prefixed();
    for (const auto& [log_time_ns, offset] : entries) {
      b.u64(log_time_ns);
      b.u64(offset);
    }
    b.end_prefixed(a);
    b.end_record(m);
  }
  info.index_length = b.size() - info.length;

  // the chunk is gone from memory even when the write fails: write() must not retry it
  chunk_records_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  write_file(bytes);
  chunks_.push_back(std::move(info));
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;  // even when what follows throws: the file is not written to again
  if (fd_ < 0) return;
  try {
    if (!failed_) write_tail();
  } catch (...) {
    ::close(fd_);  // the error that matters is the one thrown
    fd_ = -1;
    throw;
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0 && !failed_) throw file_error("cannot close", path_, errno);
}

void McapWriter::write_tail() {
  flush_chunk();

  std::vector<std::uint8_t> data_end_bytes;
  Buffer data_end(data_end_bytes);
  const std::size_t d = data_end.begin_record(kDataEnd);
  data_end.u32(data_crc_);  // every byte before this record, leading magic and Header included
  data_end.end_record(d);
  write_file(data_end_bytes);

  // Summary section, grouped by opcode; each group's extent for its SummaryOffset record.
  const std::uint64_t summary_start = file_offset_;
  std::vector<std::uint8_t> summary;
  Buffer s(summary);
  std::vector<std::pair<std::uint8_t, std::pair<std::size_t, std::size_t>>> groups;  // opcode, [begin, end)
  auto group = [&](std::uint8_t opcode, std::size_t begin) {
    if (s.size() > begin) groups.push_back({opcode, {begin, s.size()}});
  };
  std::size_t begin = s.size();
  for (const Schema& x : schemas_) schema_record(s, x.id, x.name, x.encoding, x.data);
  group(kSchema, begin);
  begin = s.size();
  for (const Channel& c : channels_) channel_record(s, c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
  group(kChannel, begin);

  begin = s.size();
  const std::size_t st = s.begin_record(kStatistics);
  s.u64(message_count_);
  s.u16(static_cast<std::uint16_t>(schemas_.size()));  // add_schema keeps it below 65536
  s.u32(static_cast<std::uint32_t>(channels_.size()));
  s.u32(0);  // attachment_count: this writer writes none
  s.u32(0);  // metadata_count: none either
  s.u32(Buffer::length32(chunks_.size()));
  s.u64(start_time_ns_);
  s.u64(end_time_ns_);
  const std::size_t counts = s.begin_prefixed();
  for (const Channel& c : channels_) {
    if (c.messages == 0) continue;
    s.u16(c.id);
    s.u64(c.messages);
  }
  s.end_prefixed(counts);
  s.end_record(st);
  group(kStatistics, begin);

  begin = s.size();
  for (const ChunkInfo& c : chunks_) {
    const std::size_t ci = s.begin_record(kChunkIndex);
    s.u64(c.start_time_ns);
    s.u64(c.end_time_ns);
    s.u64(c.start_offset);
    s.u64(c.length);
    const std::size_t m = s.begin_prefixed();
    for (const auto& [channel_id, offset] : c.index_offsets) {
      s.u16(channel_id);
      s.u64(offset);
    }
    s.end_prefixed(m);
    s.u64(c.index_length);
    s.string(options_.compression);
    s.u64(c.compressed_size);
    s.u64(c.uncompressed_size);
    s.end_record(ci);
  }
  group(kChunkIndex, begin);

  const std::uint64_t summary_offset_start = summary_start + s.size();
  for (const auto& [opcode, extent] : groups) {
    const std::size_t so = s.begin_record(kSummaryOffset);
    s.u8(opcode);
    s.u64(summary_start + extent.first);
    s.u64(extent.second - extent.first);
    s.end_record(so);
  }

  // Footer: its summary_crc covers the summary from summary_start through the footer's own
  // summary_offset_start field (opcode and length included, summary_crc itself excluded).
  s.u8(kFooter);
  s.u64(kFooterContent);
  s.u64(summary_start);
  s.u64(summary_offset_start);
  s.u32(crc32_update(0, summary.data(), summary.size()));
  s.raw(kMagic, sizeof kMagic);
  write_file(summary);
}

void McapWriter::write_file(const std::vector<std::uint8_t>& bytes) {
  if (failed_) throw std::runtime_error("mcap: " + path_ + ": an earlier write failed");
  const std::uint8_t* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      throw file_error("cannot write", path_, errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  data_crc_ = crc32_update(data_crc_, bytes.data(), bytes.size());
  file_offset_ += bytes.size();
}

void McapWriter::check_open() const {
  if (closed_) throw std::logic_error("mcap: " + path_ + " is closed");
  if (failed_) throw std::runtime_error("mcap: " + path_ + ": an earlier write failed");
}

}  // namespace fdi::mcap
