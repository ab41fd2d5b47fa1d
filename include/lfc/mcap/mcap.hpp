#pragma once
// lfc::mcap: MCAP files (https://mcap.dev/spec), written from the specification, for
// `lfc-topic record` and lfcd's onboard flight logger alike.
//
// Layout the writer produces (the one rosbag2's MCAP storage writes, indexed readers want):
//   magic, Header(profile, library)
//   data section: Metadata records (outside chunks), then Chunks, each holding the Schema and
//     Channel records first needed in it and its Message records, compressed with zstd (or
//     stored, compression ""), each Chunk followed by one MessageIndex per channel in it;
//     DataEnd(data section CRC-32)
//   summary section: every Schema, every Channel, Statistics, every ChunkIndex, every
//     MetadataIndex; then the summary offset section (one SummaryOffset per group)
//   Footer(summary_start, summary_offset_start, summary CRC-32), magic
// A chunk is closed when its uncompressed records reach Options::chunk_size_bytes, and its
// compressed bytes are flushed to the file then, so a crash loses at most one chunk (and the
// summary: such a file is read by the stream reader only).
// All integers little-endian; strings and byte arrays are uint32 length + bytes.
//
// Not RT-safe (file I/O, allocation): non-RT threads only. Errors throw McapError naming the
// file, the byte offset and the reason (a full disk: "write failed at byte N: No space left").

#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace lfc::mcap {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression : std::uint8_t { kNone, kZstd };
/// "" or "zstd", as the Chunk record names it.
const char* to_string(Compression c) noexcept;

struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;  // "ros2idl"
  std::string data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr"
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

struct Metadata {
  std::string name;
  std::map<std::string, std::string> entries;
};

struct WriterOptions {
  std::string profile = "ros2";
  std::string library = "lfc";
  Compression compression = Compression::kZstd;
  /// Uncompressed bytes after which a chunk is closed (rosbag2's default is 768 KiB).
  std::uint64_t chunk_size_bytes = 768 * 1024;
  int zstd_level = 3;
};

class Writer {
 public:
  /// Opens `path` for writing (truncating it) and writes the magic and the Header.
  Writer(const std::string& path, WriterOptions options = {});
  ~Writer();  // closes if close() was not called (errors then are swallowed)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  Writer(Writer&&) = delete;
  Writer& operator=(Writer&&) = delete;

  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// A Metadata record (in the data section, indexed in the summary).
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& entries);
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  /// Last chunk, DataEnd, summary, summary offsets, Footer, magic. Throws on I/O failure.
  void close();

  [[nodiscard]] std::uint64_t message_count() const noexcept { return message_count_; }
  [[nodiscard]] std::uint32_t chunk_count() const noexcept { return static_cast<std::uint32_t>(chunk_indexes_.size()); }
  /// Bytes in the file plus the open chunk's uncompressed bytes (an upper bound of the size
  /// the file has once the chunk is written).
  [[nodiscard]] std::uint64_t size_bytes() const noexcept { return offset_ + chunk_.size(); }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, message_index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  };
  void write_raw(const std::string& bytes);
  void record(std::uint8_t op, const std::string& body);
  void chunk_record(std::uint8_t op, const std::string& body);
  void flush_chunk();

  std::string path_;
  WriterOptions options_;
  std::FILE* out_ = nullptr;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;  // running CRC-32 of the data section, magic included
  bool in_summary_ = false;
  bool closed_ = false;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<bool> schema_in_chunk_;   // by schema id - 1: written into the open chunk
  std::vector<bool> channel_in_chunk_;  // by channel id
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_indexes_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk: its records, its time range and per-channel (log time, offset) entries.
  std::string chunk_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_message_index_;
  std::map<std::uint16_t, std::uint64_t> per_channel_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_ns_ = 0;
  std::uint64_t end_ns_ = 0;
};

/// What read() found, summary and all.
struct File {
  std::string profile;
  std::string library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  // file order
  std::vector<Metadata> metadata;
  std::uint32_t chunks = 0;
  std::map<std::string, std::uint32_t> chunk_compressions;  // "zstd" -> count
  bool has_summary = false;
};

/// Reads a whole file (chunks stored or zstd-compressed; CRCs checked when not 0). Throws
/// McapError on bad magic, truncation, a bad CRC, an unknown compression or malformed records.
File read(const std::string& path);

/// CRC-32 (ISO-HDLC, the one MCAP uses), continuing from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0) noexcept;

}  // namespace lfc::mcap
