// SPDX-License-Identifier: MIT
// MCAP writer (written from the MCAP format specification, mcap.dev/spec, version 0x30 "0"):
//   magic, Header, [Metadata], Chunks (uncompressed) each followed by its MessageIndex records,
//   DataEnd (CRC-32 of every byte before it), then the summary: every Schema and Channel again,
//   Statistics, a ChunkIndex per chunk, a MetadataIndex per Metadata record, the SummaryOffset
//   group records, the Footer (summary start, summary offset start, summary CRC-32), magic.
// So a stream reader sees every Schema/Channel before the first Message that uses it (they are
// written into the chunk in which they are first used) and an indexed reader opens the file from
// its footer. Chunks are not compressed ("" compression): Debian has liblz4/libzstd, but readers
// then need their decoders too; a chunk is closed at `chunk_size` bytes of records.
// Numbers are little-endian; strings are u32 length + UTF-8 bytes; maps are u32 byte length +
// entries (the spec's encodings). Times are nanoseconds (log_time/publish_time: whatever clock
// the caller uses; airdock logs CLOCK_MONOTONIC ns and records the link to UTC in Metadata).
// Contract: add_schema/add_channel return ids (schema ids from 1, channel ids from 0); a message
// on an unknown channel, a metadata record after close, or a write after a failed write is an
// error (McapError), never a corrupt file. Messages should come in log-time order (chunk and
// statistics times are min/max, so out-of-order messages are still indexed correctly).
// The sink is a FILE* (open()) or memory (in_memory(), bytes()); the writer owns the FILE*.
// Memory: the current chunk plus the summary tables. One thread.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "airdock/expected.hpp"

namespace airdock::io::mcap {

// CRC-32 (ISO-HDLC: reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF), the one
// MCAP uses. Pass a previous result as `crc` to continue. crc32("123456789") == 0xCBF43926.
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

enum class McapError : std::uint8_t { OpenFailed, WriteFailed, UnknownChannel, Closed, kCount };
const char* to_string(McapError e);

enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

using StringMap = std::map<std::string, std::string>;  // sorted: the file is deterministic

struct WriterOptions {
  std::string profile;  // "" (none) or e.g. "ros2"; airdock writes JSON channels, no profile
  std::string library = "airdock mcap_writer";
  std::size_t chunk_size = 1 << 20;  // bytes of records in a chunk before it is closed
};

class McapWriter {
 public:
  static Expected<McapWriter, McapError> open(const std::string& path, const WriterOptions& o);
  static McapWriter in_memory(const WriterOptions& o);
  McapWriter() = default;
  McapWriter(McapWriter&& o) noexcept;
  McapWriter& operator=(McapWriter&& o) noexcept;
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  ~McapWriter();  // closes (writes the summary) if close() was not called

  // A schema (e.g. name "foxglove.PoseInFrame", encoding "jsonschema", data = the JSON schema).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  // A channel; schema_id 0 means schemaless. message_encoding e.g. "json".
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding, const StringMap& metadata = {});
  Expected<void, McapError> write_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                                          std::uint64_t publish_time_ns,
                                          std::span<const std::uint8_t> data);
  Expected<void, McapError> write_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                                          std::string_view data);
  // A Metadata record (outside chunks), indexed in the summary.
  Expected<void, McapError> write_metadata(const std::string& name, const StringMap& m);
  // Closes the last chunk and writes DataEnd, the summary, the footer and the closing magic.
  Expected<void, McapError> close();

  const std::vector<std::uint8_t>& bytes() const { return mem_; }  // in_memory() only
  std::uint64_t message_count() const { return message_count_; }
  std::uint32_t chunk_count() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }

 private:
  struct SchemaRec {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRec {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    StringMap metadata;
    std::uint32_t next_sequence = 0;
    bool in_chunk = false;  // its record is in the current chunk (or an earlier one)
  };
  struct ChunkIndexRec {
    std::uint64_t start_ns, end_ns, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, size;
  };
  void begin();
  void emit(std::span<const std::uint8_t> b);  // to the sink, counted and CRC'd
  void emit_record(Opcode op, const std::vector<std::uint8_t>& body);
  Expected<void, McapError> flush_chunk();
  Expected<void, McapError> sink_status() const;

  std::FILE* f_ = nullptr;
  bool memory_ = false;
  bool failed_ = false;
  bool closed_ = true;
  WriterOptions opt_;
  std::vector<std::uint8_t> mem_;
  std::vector<std::uint8_t> out_;  // pending bytes for the FILE* (written at each chunk)
  std::uint64_t offset_ = 0;       // bytes emitted so far
  std::uint32_t data_crc_ = 0;     // over the data section so far
  // The current chunk.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  // Summary tables.
  std::vector<SchemaRec> schemas_;
  std::vector<ChannelRec> channels_;
  std::vector<std::uint16_t> schemas_in_chunk_;
  std::vector<ChunkIndexRec> chunk_indexes_;
  std::vector<std::pair<std::string, std::pair<std::uint64_t, std::uint64_t>>> metadata_index_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_ns_ = 0, last_ns_ = 0;
};

}  // namespace airdock::io::mcap
