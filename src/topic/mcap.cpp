#include "lfc/dds/mcap.hpp"

#include <cstring>

namespace lfc::dds {
namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kStatistics = 0x0B, kDataEnd = 0x0F,
};

template <class T>
void put(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xffu);
}
void put_str(std::string& b, const std::string& s) {
  put<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}

}  // namespace

McapWriter::McapWriter(const std::string& path, const std::string& profile)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw McapError(path + ": cannot open for writing");
  out_.write(kMagic, sizeof kMagic);
  offset_ = sizeof kMagic;
  std::string h;
  put_str(h, profile);
  put_str(h, "lfc-topic");
  record(kHeader, h);
}

McapWriter::~McapWriter() {
  if (!closed_) {
    try {
      close();
    } catch (...) {
      // Destructors do not throw; close() explicitly to see the error.
    }
  }
}

void McapWriter::record(std::uint8_t op, const std::string& body) {
  std::string r;
  r += static_cast<char>(op);
  put<std::uint64_t>(r, body.size());
  r += body;
  out_.write(r.data(), static_cast<std::streamsize>(r.size()));
  if (!out_) throw McapError(path_ + ": write failed at byte " + std::to_string(offset_));
  offset_ += r.size();
}

namespace {
std::string schema_body(const McapSchema& s) {
  std::string b;
  put<std::uint16_t>(b, s.id);
  put_str(b, s.name);
  put_str(b, s.encoding);
  put_str(b, s.data);  // bytes: uint32 length + data
  return b;
}
std::string channel_body(const McapChannel& c) {
  std::string b;
  put<std::uint16_t>(b, c.id);
  put<std::uint16_t>(b, c.schema_id);
  put_str(b, c.topic);
  put_str(b, c.message_encoding);
  std::string m;
  for (const auto& [k, v] : c.metadata) {
    put_str(m, k);
    put_str(m, v);
  }
  put_str(b, m);  // map: uint32 byte length + entries
  return b;
}
}  // namespace

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  McapSchema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  record(kSchema, schema_body(s));
  schemas_.push_back(s);
  return s.id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  McapChannel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  record(kChannel, channel_body(c));
  channels_.push_back(c);
  return c.id;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                               std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  std::string b;
  put<std::uint16_t>(b, channel_id);
  put<std::uint32_t>(b, sequence);
  put<std::uint64_t>(b, log_time_ns);
  put<std::uint64_t>(b, publish_time_ns);
  b.append(reinterpret_cast<const char*>(data), size);
  record(kMessage, b);
  if (message_count_ == 0 || log_time_ns < start_ns_) start_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_ns_) end_ns_ = log_time_ns;
  ++message_count_;
  ++per_channel_[channel_id];
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  std::string de;
  put<std::uint32_t>(de, 0);  // data_section_crc: not available
  record(kDataEnd, de);
  const std::uint64_t summary_start = offset_;
  for (const auto& s : schemas_) record(kSchema, schema_body(s));
  for (const auto& c : channels_) record(kChannel, channel_body(c));
  std::string st;
  put<std::uint64_t>(st, message_count_);
  put<std::uint16_t>(st, static_cast<std::uint16_t>(schemas_.size()));
  put<std::uint32_t>(st, static_cast<std::uint32_t>(channels_.size()));
  put<std::uint32_t>(st, 0);  // attachments
  put<std::uint32_t>(st, 0);  // metadata
  put<std::uint32_t>(st, 0);  // chunks
  put<std::uint64_t>(st, start_ns_);
  put<std::uint64_t>(st, end_ns_);
  std::string counts;
  for (const auto& [id, n] : per_channel_) {
    put<std::uint16_t>(counts, id);
    put<std::uint64_t>(counts, n);
  }
  put_str(st, counts);
  record(kStatistics, st);
  std::string f;
  put<std::uint64_t>(f, summary_start);
  put<std::uint64_t>(f, 0);  // no summary offset section
  put<std::uint32_t>(f, 0);  // summary_crc: not available
  record(kFooter, f);
  out_.write(kMagic, sizeof kMagic);
  out_.close();
  if (!out_) throw McapError(path_ + ": closing failed");
}

// --- reading ----------------------------------------------------------------------------------

namespace {

class Cursor {
 public:
  Cursor(const std::string& file, const std::uint8_t* p, std::size_t n, std::uint64_t base)
      : file_(file), p_(p), n_(n), base_(base) {}
  template <class T>
  T get() {
    need(sizeof(T));
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(p_[pos_ + i]) << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string str() {
    const auto len = get<std::uint32_t>();
    need(len);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  const std::uint8_t* take(std::size_t len) {
    need(len);
    const std::uint8_t* q = p_ + pos_;
    pos_ += len;
    return q;
  }
  [[nodiscard]] std::size_t left() const { return n_ - pos_; }
  [[nodiscard]] std::uint64_t offset() const { return base_ + pos_; }
  [[noreturn]] void fail(const std::string& why) const {
    throw McapError(file_ + ": byte " + std::to_string(offset()) + ": " + why);
  }

 private:
  void need(std::size_t k) const {
    if (n_ - pos_ < k) fail("truncated record (" + std::to_string(k) + " bytes needed, " + std::to_string(n_ - pos_) + " left)");
  }
  const std::string& file_;
  const std::uint8_t* p_;
  std::size_t n_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
};

void parse_records(const std::string& file, Cursor& c, McapFile& f, bool top_level, bool& footer_seen) {
  while (c.left() > 0) {
    if (top_level && c.left() == sizeof kMagic) return;  // trailing magic
    const auto op = c.get<std::uint8_t>();
    const auto len = c.get<std::uint64_t>();
    if (len > c.left()) c.fail("record 0x" + std::to_string(op) + " claims " + std::to_string(len) + " bytes");
    const std::uint64_t at = c.offset();
    Cursor r(file, c.take(static_cast<std::size_t>(len)), static_cast<std::size_t>(len), at);
    switch (op) {
      case kHeader:
        f.profile = r.str();
        f.library = r.str();
        break;
      case kSchema: {
        McapSchema s;
        s.id = r.get<std::uint16_t>();
        s.name = r.str();
        s.encoding = r.str();
        s.data = r.str();
        if (s.id != 0) f.schemas[s.id] = s;
        break;
      }
      case kChannel: {
        McapChannel ch;
        ch.id = r.get<std::uint16_t>();
        ch.schema_id = r.get<std::uint16_t>();
        ch.topic = r.str();
        ch.message_encoding = r.str();
        const auto mlen = r.get<std::uint32_t>();
        Cursor m(file, r.take(mlen), mlen, r.offset());
        while (m.left() > 0) {
          std::string k = m.str();
          ch.metadata[k] = m.str();
        }
        f.channels[ch.id] = ch;
        break;
      }
      case kMessage: {
        McapMessage msg;
        msg.channel_id = r.get<std::uint16_t>();
        msg.sequence = r.get<std::uint32_t>();
        msg.log_time_ns = r.get<std::uint64_t>();
        msg.publish_time_ns = r.get<std::uint64_t>();
        const std::size_t n = r.left();
        const std::uint8_t* d = r.take(n);
        msg.data.assign(d, d + n);
        if (f.channels.count(msg.channel_id) == 0) r.fail("message on channel " + std::to_string(msg.channel_id) + " before its Channel record");
        f.messages.push_back(std::move(msg));
        break;
      }
      case kChunk: {
        r.get<std::uint64_t>();  // start time
        r.get<std::uint64_t>();  // end time
        r.get<std::uint64_t>();  // uncompressed size
        r.get<std::uint32_t>();  // uncompressed crc
        const std::string compression = r.str();
        const auto rlen = r.get<std::uint64_t>();
        if (!compression.empty()) r.fail("chunk compressed with " + compression + " (only uncompressed chunks are read)");
        Cursor inner(file, r.take(static_cast<std::size_t>(rlen)), static_cast<std::size_t>(rlen), r.offset());
        bool dummy = false;
        parse_records(file, inner, f, false, dummy);
        break;
      }
      case kFooter:
        footer_seen = true;
        break;
      default:
        break;  // indexes, statistics, attachments, metadata, DataEnd: not needed here
    }
  }
}

}  // namespace

McapFile read_mcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw McapError(path + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 2 * sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw McapError(path + ": not an MCAP file (bad leading magic)");
  }
  if (std::memcmp(bytes.data() + bytes.size() - sizeof kMagic, kMagic, sizeof kMagic) != 0) {
    throw McapError(path + ": truncated MCAP file (no trailing magic; was the recording interrupted?)");
  }
  McapFile f;
  Cursor c(path, bytes.data() + sizeof kMagic, bytes.size() - sizeof kMagic, sizeof kMagic);
  bool footer = false;
  parse_records(path, c, f, true, footer);
  if (!footer) throw McapError(path + ": no Footer record");
  return f;
}

}  // namespace lfc::dds
