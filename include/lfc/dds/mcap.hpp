#pragma once
// MCAP (https://mcap.dev/spec) writing and reading, written from the specification: enough for
// `lfc-topic record` (unchunked data section, then a summary section with every Schema and
// Channel and a Statistics record) and `lfc-topic export` (reads unchunked files and chunks
// with no compression; compressed chunks are refused by name).
// All integers little-endian; strings are uint32 length + bytes; CRCs are written as 0 ("not
// available", allowed by the spec).
//
// Not RT-safe (file I/O, allocation): tools only. Errors throw McapError naming the file, the
// byte offset and the reason.

#include <cstdint>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace lfc::dds {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapSchema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;  // "ros2idl"
  std::string data;
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr"
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

class McapWriter {
 public:
  /// Opens `path` for writing and writes the magic and the Header (profile "ros2").
  McapWriter(const std::string& path, const std::string& profile = "ros2");
  ~McapWriter();  // closes if close() was not called (errors then are swallowed)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  McapWriter(McapWriter&&) = delete;
  McapWriter& operator=(McapWriter&&) = delete;

  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  /// DataEnd, summary (schemas, channels, statistics), Footer, magic. Throws on I/O failure.
  void close();
  [[nodiscard]] std::uint64_t message_count() const noexcept { return message_count_; }

 private:
  void record(std::uint8_t op, const std::string& body);
  std::string path_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;
  bool closed_ = false;
  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  std::map<std::uint16_t, std::uint64_t> per_channel_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_ns_ = 0;
  std::uint64_t end_ns_ = 0;
};

struct McapFile {
  std::string profile;
  std::string library;
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::vector<McapMessage> messages;
};

/// Reads a whole file. Throws McapError on bad magic, truncation or malformed records.
McapFile read_mcap(const std::string& path);

}  // namespace lfc::dds
