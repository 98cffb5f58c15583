#include "fdi/mcap/mcap_reader.hpp"

#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace fdi::mcap {

namespace {
constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
constexpr std::size_t kRecordHeader = 1 + 8;  // opcode, content length
enum Op : std::uint8_t { kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06, kDataEnd = 0x0F };

/// Reads little-endian fields from one record's content; a read past its end throws.
class Fields {
 public:
  Fields(const std::uint8_t* p, std::size_t n, const std::string& where) : p_(p), n_(n), where_(where) {}
  template <class T>
  T uint() {
    need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<T>(v | static_cast<T>(static_cast<T>(p_[at_ + i]) << (8 * i)));
    at_ += sizeof(T);
    return v;
  }
  std::string str() {
    const auto len = uint<std::uint32_t>();
    need(len);
    std::string s(reinterpret_cast<const char*>(p_ + at_), len);
    at_ += len;
    return s;
  }
  std::map<std::string, std::string> string_map() {
    const auto len = uint<std::uint32_t>();
    need(len);
    const std::size_t end = at_ + len;
    std::map<std::string, std::string> m;
    while (at_ < end) {
      std::string k = str();
      m[k] = str();
    }
    return m;
  }
  const std::uint8_t* take(std::size_t len) {
    need(len);
    const std::uint8_t* q = p_ + at_;
    at_ += len;
    return q;
  }
  std::size_t left() const { return n_ - at_; }

 private:
  void need(std::size_t len) const {
    if (len > n_ - at_) throw McapError(where_ + ": a record ends inside one of its fields");
  }
  const std::uint8_t* p_;
  std::size_t n_, at_ = 0;
  const std::string& where_;
};

std::uint64_t le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
}  // namespace

void check_is_mcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw McapError("cannot open " + path + ": " + std::strerror(errno));
  char head[sizeof kMagic] = {};
  in.read(head, sizeof head);
  if (in.gcount() != static_cast<std::streamsize>(sizeof head) || std::memcmp(head, kMagic, sizeof kMagic) != 0)
    throw McapError(path + " is not an MCAP file (no MCAP magic at its start)");
}

McapReader::McapReader(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw McapError("cannot open " + path + ": " + std::strerror(errno));
  file_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (file_.size() < sizeof kMagic || std::memcmp(file_.data(), kMagic, sizeof kMagic) != 0)
    throw McapError(path + " is not an MCAP file (no MCAP magic at its start)");
  pos_ = sizeof kMagic;
}

bool McapReader::next(McapMessage& m) {
  while (pending_.empty() && !data_end_) parse_more();
  if (pending_.empty()) return false;
  m = std::move(pending_.front());
  pending_.pop_front();
  return true;
}

void McapReader::parse_more() {
  if (file_.size() - pos_ < kRecordHeader) {  // cut here (or right after the trailing magic)
    data_end_ = true;
    return;
  }
  const std::uint8_t opcode = file_[pos_];
  const std::uint64_t len = le64(&file_[pos_ + 1]);
  if (len > file_.size() - pos_ - kRecordHeader) {  // a record cut short: what came before is all there is
    data_end_ = true;
    return;
  }
  const std::size_t at = pos_;
  pos_ += kRecordHeader + static_cast<std::size_t>(len);
  if (opcode == kDataEnd || opcode == kFooter) {  // the writer closed the file (the summary follows DataEnd)
    data_end_ = true;
    complete_ = true;
    return;
  }
  record(opcode, &file_[at + kRecordHeader], static_cast<std::size_t>(len), false, at);
}

void McapReader::record(std::uint8_t opcode, const std::uint8_t* p, std::size_t n, bool in_chunk, std::size_t at) {
  const std::string where = path_ + " at byte " + std::to_string(at) + (in_chunk ? " (in a chunk)" : "");
  Fields f(p, n, where);
  switch (opcode) {
    case kSchema: {
      McapSchema s;
      s.id = f.uint<std::uint16_t>();
      s.name = f.str();
      s.encoding = f.str();
      const auto len = f.uint<std::uint32_t>();
      const std::uint8_t* d = f.take(len);
      s.data.assign(reinterpret_cast<const char*>(d), len);
      schemas_[s.id] = std::move(s);
      break;
    }
    case kChannel: {
      McapChannel c;
      c.id = f.uint<std::uint16_t>();
      c.schema_id = f.uint<std::uint16_t>();
      c.topic = f.str();
      c.message_encoding = f.str();
      c.metadata = f.string_map();
      channels_[c.id] = std::move(c);
      break;
    }
    case kMessage: {
      McapMessage m;
      m.channel_id = f.uint<std::uint16_t>();
      m.sequence = f.uint<std::uint32_t>();
      m.log_time_ns = f.uint<std::uint64_t>();
      m.publish_time_ns = f.uint<std::uint64_t>();
      const std::size_t len = f.left();
      const std::uint8_t* d = f.take(len);
      m.data.assign(d, d + len);
      if (!channels_.count(m.channel_id)) throw McapError(where + ": a message of channel " + std::to_string(m.channel_id) + " before its Channel record");
      pending_.push_back(std::move(m));
      break;
    }
    case kChunk: {
      if (in_chunk) throw McapError(where + ": a chunk inside a chunk");
      f.uint<std::uint64_t>();  // message start time
      f.uint<std::uint64_t>();  // message end time
      const auto uncompressed_size = f.uint<std::uint64_t>();
      const auto crc = f.uint<std::uint32_t>();
      const std::string compression = f.str();
      const auto len = f.uint<std::uint64_t>();
      const std::uint8_t* records = f.take(static_cast<std::size_t>(len));
      std::vector<std::uint8_t> plain;
      if (compression.empty()) {
        plain.assign(records, records + len);
      } else if (compression == "zstd") {
        plain.resize(static_cast<std::size_t>(uncompressed_size));
        const std::size_t got = ZSTD_decompress(plain.data(), plain.size(), records, static_cast<std::size_t>(len));
        if (ZSTD_isError(got) || got != plain.size())
          throw McapError(where + ": a zstd chunk that does not decompress (" + (ZSTD_isError(got) ? ZSTD_getErrorName(got) : "wrong size") + ")");
      } else {
        throw McapError(where + ": chunk compression '" + compression + "' is not read here (zstd or none)");
      }
      if (crc != 0 && crc32(0L, plain.data(), static_cast<uInt>(plain.size())) != crc) throw McapError(where + ": a chunk whose CRC is wrong");
      for (std::size_t q = 0; q < plain.size();) {
        if (plain.size() - q < kRecordHeader) throw McapError(where + ": a chunk ends inside a record");
        const std::uint64_t rlen = le64(&plain[q + 1]);
        if (rlen > plain.size() - q - kRecordHeader) throw McapError(where + ": a chunk ends inside a record");
        record(plain[q], &plain[q + kRecordHeader], static_cast<std::size_t>(rlen), true, at);
        q += kRecordHeader + static_cast<std::size_t>(rlen);
      }
      break;
    }
    default: break;  // Header, message indexes, attachments, metadata: nothing a replay needs
  }
}

}  // namespace fdi::mcap
