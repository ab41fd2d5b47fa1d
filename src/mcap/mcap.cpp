#include "lfc/mcap/mcap.hpp"

#include <zstd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace lfc::mcap {
namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kMetadata = 0x0C, kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

template <class T>
void put(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xffu);
}
void put_str(std::string& b, const std::string& s) {
  put<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}
void put_map(std::string& b, const std::map<std::string, std::string>& m) {
  std::string e;
  for (const auto& [k, v] : m) {
    put_str(e, k);
    put_str(e, v);
  }
  put_str(b, e);  // map: uint32 byte length + entries
}
/// A map or an array of (K, V) tuples: uint32 byte length + the pairs.
template <class K, class V, class Pairs>
void put_pairs(std::string& b, const Pairs& pairs) {
  std::string e;
  for (const auto& [k, v] : pairs) {
    put<K>(e, k);
    put<V>(e, v);
  }
  put_str(b, e);
}
std::string framed(std::uint8_t op, const std::string& body) {
  std::string r;
  r.reserve(body.size() + 9);
  r += static_cast<char>(op);
  put<std::uint64_t>(r, body.size());
  r += body;
  return r;
}

std::string schema_body(const Schema& s) {
  std::string b;
  put<std::uint16_t>(b, s.id);
  put_str(b, s.name);
  put_str(b, s.encoding);
  put_str(b, s.data);  // bytes: uint32 length + data
  return b;
}
std::string channel_body(const Channel& c) {
  std::string b;
  put<std::uint16_t>(b, c.id);
  put<std::uint16_t>(b, c.schema_id);
  put_str(b, c.topic);
  put_str(b, c.message_encoding);
  put_map(b, c.metadata);
  return b;
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) noexcept {
  const auto& t = crc_table();
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::uint32_t c = ~crc;
  for (std::size_t i = 0; i < size; ++i) c = t[(c ^ p[i]) & 0xffu] ^ (c >> 8);
  return ~c;
}

const char* to_string(Compression c) noexcept { return c == Compression::kZstd ? "zstd" : ""; }

Writer::Writer(const std::string& path, WriterOptions options) : path_(path), options_(std::move(options)) {
  if (options_.chunk_size_bytes == 0) throw McapError(path + ": chunk size must be positive");
  out_ = std::fopen(path.c_str(), "wb");
  if (out_ == nullptr) throw McapError(path + ": cannot open for writing: " + std::strerror(errno));
  write_raw(std::string(kMagic, sizeof kMagic));
  std::string h;
  put_str(h, options_.profile);
  put_str(h, options_.library);
  record(kHeader, h);
}

Writer::~Writer() {
  if (!closed_) {
    try {
      close();
    } catch (...) {
      // Destructors do not throw; close() explicitly to see the error.
    }
  }
  if (out_ != nullptr) std::fclose(out_);
}

void Writer::write_raw(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), out_) != bytes.size()) {
    throw McapError(path_ + ": write failed at byte " + std::to_string(offset_) + ": " + std::strerror(errno));
  }
  if (!in_summary_) data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
}

void Writer::record(std::uint8_t op, const std::string& body) { write_raw(framed(op, body)); }

void Writer::chunk_record(std::uint8_t op, const std::string& body) { chunk_ += framed(op, body); }

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (closed_) throw McapError(path_ + ": add_schema after close");
  schemas_.push_back({static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data});
  schema_in_chunk_.push_back(false);
  return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (closed_) throw McapError(path_ + ": add_channel after close");
  if (schema_id == 0 || schema_id > schemas_.size()) {
    throw McapError(path_ + ": channel " + topic + " names schema " + std::to_string(schema_id) + ", which was not added");
  }
  channels_.push_back({static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata});
  channel_in_chunk_.push_back(false);
  return channels_.back().id;
}

void Writer::add_metadata(const std::string& name, const std::map<std::string, std::string>& entries) {
  if (closed_) throw McapError(path_ + ": add_metadata after close");
  flush_chunk();  // Metadata records live outside chunks
  std::string b;
  put_str(b, name);
  put_map(b, entries);
  const std::uint64_t at = offset_;
  record(kMetadata, b);
  metadata_indexes_.push_back({at, offset_ - at, name});
}

void Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                           std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  if (closed_) throw McapError(path_ + ": write_message after close");
  if (channel_id >= channels_.size()) {
    throw McapError(path_ + ": message on channel " + std::to_string(channel_id) + ", which was not added");
  }
  const Channel& c = channels_[channel_id];
  // Each chunk carries the Schema and Channel records its messages need: any chunk reads alone.
  if (!schema_in_chunk_[c.schema_id - 1u]) {
    chunk_record(kSchema, schema_body(schemas_[c.schema_id - 1u]));
    schema_in_chunk_[c.schema_id - 1u] = true;
  }
  if (!channel_in_chunk_[channel_id]) {
    chunk_record(kChannel, channel_body(c));
    channel_in_chunk_[channel_id] = true;
  }
  std::string b;
  b.reserve(22 + size);
  put<std::uint16_t>(b, channel_id);
  put<std::uint32_t>(b, sequence);
  put<std::uint64_t>(b, log_time_ns);
  put<std::uint64_t>(b, publish_time_ns);
  b.append(reinterpret_cast<const char*>(data), size);
  chunk_message_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  chunk_record(kMessage, b);
  if (!chunk_has_messages_ || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (!chunk_has_messages_ || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  chunk_has_messages_ = true;
  if (message_count_ == 0 || log_time_ns < start_ns_) start_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_ns_) end_ns_ = log_time_ns;
  ++message_count_;
  ++per_channel_[channel_id];
  if (chunk_.size() >= options_.chunk_size_bytes) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  std::string records;
  if (options_.compression == Compression::kZstd) {
    records.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(records.data(), records.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(n) != 0u) throw McapError(path_ + ": zstd: " + ZSTD_getErrorName(n));
    records.resize(n);
  } else {
    records = chunk_;
  }
  ChunkIndex ci{};
  ci.start_ns = chunk_start_ns_;
  ci.end_ns = chunk_end_ns_;
  ci.compressed = records.size();
  ci.uncompressed = chunk_.size();
  std::string b;
  put<std::uint64_t>(b, chunk_start_ns_);
  put<std::uint64_t>(b, chunk_end_ns_);
  put<std::uint64_t>(b, chunk_.size());
  put<std::uint32_t>(b, crc32(chunk_.data(), chunk_.size()));
  put_str(b, to_string(options_.compression));
  put<std::uint64_t>(b, records.size());
  b += records;
  ci.offset = offset_;
  record(kChunk, b);
  ci.length = offset_ - ci.offset;
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_message_index_) {
    std::string m;
    put<std::uint16_t>(m, channel);
    put_pairs<std::uint64_t, std::uint64_t>(m, entries);  // (log time, offset in the chunk)
    ci.message_index_offsets[channel] = offset_;
    record(kMessageIndex, m);
  }
  ci.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
  chunk_message_index_.clear();
  chunk_has_messages_ = false;
  std::fill(schema_in_chunk_.begin(), schema_in_chunk_.end(), false);
  std::fill(channel_in_chunk_.begin(), channel_in_chunk_.end(), false);
  if (std::fflush(out_) != 0) {
    throw McapError(path_ + ": write failed at byte " + std::to_string(offset_) + ": " + std::strerror(errno));
  }
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  std::string de;
  put<std::uint32_t>(de, data_crc_);
  record(kDataEnd, de);
  in_summary_ = true;

  // The summary: one group per record kind, each group's place kept for the summary offsets.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::string>& bodies) {
    if (bodies.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& body : bodies) summary += framed(op, body);
    groups.emplace_back(op, start, summary_start + summary.size() - start);
  };
  std::vector<std::string> bodies;
  for (const auto& s : schemas_) bodies.push_back(schema_body(s));
  group(kSchema, bodies);
  bodies.clear();
  for (const auto& c : channels_) bodies.push_back(channel_body(c));
  group(kChannel, bodies);
  std::string st;
  put<std::uint64_t>(st, message_count_);
  put<std::uint16_t>(st, static_cast<std::uint16_t>(schemas_.size()));
  put<std::uint32_t>(st, static_cast<std::uint32_t>(channels_.size()));
  put<std::uint32_t>(st, 0);  // attachments
  put<std::uint32_t>(st, static_cast<std::uint32_t>(metadata_indexes_.size()));
  put<std::uint32_t>(st, static_cast<std::uint32_t>(chunk_indexes_.size()));
  put<std::uint64_t>(st, start_ns_);
  put<std::uint64_t>(st, end_ns_);
  put_pairs<std::uint16_t, std::uint64_t>(st, per_channel_);
  group(kStatistics, {st});
  bodies.clear();
  for (const auto& ci : chunk_indexes_) {
    std::string b;
    put<std::uint64_t>(b, ci.start_ns);
    put<std::uint64_t>(b, ci.end_ns);
    put<std::uint64_t>(b, ci.offset);
    put<std::uint64_t>(b, ci.length);
    put_pairs<std::uint16_t, std::uint64_t>(b, ci.message_index_offsets);
    put<std::uint64_t>(b, ci.message_index_length);
    put_str(b, to_string(options_.compression));
    put<std::uint64_t>(b, ci.compressed);
    put<std::uint64_t>(b, ci.uncompressed);
    bodies.push_back(std::move(b));
  }
  group(kChunkIndex, bodies);
  bodies.clear();
  for (const auto& mi : metadata_indexes_) {
    std::string b;
    put<std::uint64_t>(b, mi.offset);
    put<std::uint64_t>(b, mi.length);
    put_str(b, mi.name);
    bodies.push_back(std::move(b));
  }
  group(kMetadataIndex, bodies);
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    std::string b;
    put<std::uint8_t>(b, op);
    put<std::uint64_t>(b, start);
    put<std::uint64_t>(b, length);
    summary += framed(kSummaryOffset, b);
  }
  // Footer: its CRC covers the summary, the summary offsets and the footer up to the CRC.
  std::string f;
  f += static_cast<char>(kFooter);
  put<std::uint64_t>(f, 20);
  put<std::uint64_t>(f, summary_start);
  put<std::uint64_t>(f, summary_offset_start);
  std::uint32_t crc = crc32(summary.data(), summary.size());
  crc = crc32(f.data(), f.size(), crc);
  put<std::uint32_t>(f, crc);
  write_raw(summary + f + std::string(kMagic, sizeof kMagic));
  const int rc = std::fclose(out_);
  out_ = nullptr;
  if (rc != 0) throw McapError(path_ + ": closing failed: " + std::strerror(errno));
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
  std::map<std::string, std::string> map() {
    const auto len = get<std::uint32_t>();
    Cursor m(file_, take(len), len, offset());
    std::map<std::string, std::string> out;
    while (m.left() > 0) {
      std::string k = m.str();
      out[k] = m.str();
    }
    return out;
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

void parse_records(const std::string& file, Cursor& c, File& f, bool top_level, bool& footer_seen) {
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
        Schema s;
        s.id = r.get<std::uint16_t>();
        s.name = r.str();
        s.encoding = r.str();
        s.data = r.str();
        if (s.id != 0) f.schemas[s.id] = s;
        break;
      }
      case kChannel: {
        Channel ch;
        ch.id = r.get<std::uint16_t>();
        ch.schema_id = r.get<std::uint16_t>();
        ch.topic = r.str();
        ch.message_encoding = r.str();
        ch.metadata = r.map();
        f.channels[ch.id] = ch;
        break;
      }
      case kMessage: {
        Message msg;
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
        const auto uncompressed_size = r.get<std::uint64_t>();
        const auto uncompressed_crc = r.get<std::uint32_t>();
        const std::string compression = r.str();
        const auto rlen = r.get<std::uint64_t>();
        const std::uint8_t* records = r.take(static_cast<std::size_t>(rlen));
        std::vector<std::uint8_t> plain;
        if (compression == "zstd") {
          plain.resize(static_cast<std::size_t>(uncompressed_size));
          const std::size_t n = ZSTD_decompress(plain.data(), plain.size(), records, static_cast<std::size_t>(rlen));
          if (ZSTD_isError(n) != 0u || n != plain.size()) r.fail("zstd chunk does not decompress to its " + std::to_string(uncompressed_size) + " bytes");
        } else if (compression.empty()) {
          plain.assign(records, records + rlen);
        } else {
          r.fail("chunk compressed with " + compression + " (only zstd and stored chunks are read)");
        }
        if (uncompressed_crc != 0 && crc32(plain.data(), plain.size()) != uncompressed_crc) r.fail("chunk CRC mismatch");
        Cursor inner(file, plain.data(), plain.size(), 0);
        bool dummy = false;
        parse_records(file, inner, f, false, dummy);
        ++f.chunks;
        ++f.chunk_compressions[compression];
        break;
      }
      case kMetadata: {
        Metadata m;
        m.name = r.str();
        m.entries = r.map();
        f.metadata.push_back(std::move(m));
        break;
      }
      case kFooter:
        footer_seen = true;
        f.has_summary = r.get<std::uint64_t>() != 0;
        break;
      default:
        break;  // indexes, statistics, attachments, DataEnd: the records above say it all
    }
  }
}

}  // namespace

File read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw McapError(path + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 2 * sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw McapError(path + ": not an MCAP file (bad leading magic)");
  }
  if (std::memcmp(bytes.data() + bytes.size() - sizeof kMagic, kMagic, sizeof kMagic) != 0) {
    throw McapError(path + ": truncated MCAP file (no trailing magic; was the recording interrupted?)");
  }
  File f;
  Cursor c(path, bytes.data() + sizeof kMagic, bytes.size() - sizeof kMagic, sizeof kMagic);
  bool footer = false;
  parse_records(path, c, f, true, footer);
  if (!footer) throw McapError(path + ": no Footer record");
  return f;
}

}  // namespace lfc::mcap
