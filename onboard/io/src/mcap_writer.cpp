// SPDX-License-Identifier: MIT
#include "airdock/io/mcap_writer.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <tuple>

#include "airdock/le_bytes.hpp"

namespace airdock::io::mcap {

namespace {
using Bytes = std::vector<std::uint8_t>;

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();
// Slicing-by-8 (Intel's "slicing-by-8" CRC, Kounavis and Berry 2008): table k gives the CRC of a
// byte followed by k zero bytes, so eight bytes are folded per step with eight lookups. The same
// CRC as the byte-wise table (tested on the check value and against it); a frame's megabyte of
// MCAP is CRC'd twice (chunk and data section), on the loop thread.
constexpr std::array<std::array<std::uint32_t, 256>, 8> make_slice_tables() {
  std::array<std::array<std::uint32_t, 256>, 8> t{};
  t[0] = kCrcTable;
  for (std::size_t k = 1; k < 8; ++k)
    for (std::size_t i = 0; i < 256; ++i)
      t[k][i] = (t[k - 1][i] >> 8) ^ kCrcTable[t[k - 1][i] & 0xFFU];
  return t;
}
constexpr auto kSlices = make_slice_tables();

void u8(Bytes& b, std::uint64_t v) {
  le::put(b, v, 1);
}
void u16(Bytes& b, std::uint64_t v) {
  le::put(b, v, 2);
}
void u32(Bytes& b, std::uint64_t v) {
  le::put(b, v, 4);
}
void u64(Bytes& b, std::uint64_t v) {
  le::put(b, v, 8);
}
void str(Bytes& b, std::string_view s) {
  u32(b, s.size());
  b.insert(b.end(), s.begin(), s.end());
}
void string_map(Bytes& b, const StringMap& m) {
  Bytes e;
  for (const auto& [k, v] : m) {
    str(e, k);
    str(e, v);
  }
  u32(b, e.size());
  b.insert(b.end(), e.begin(), e.end());
}
void record(Bytes& out, Opcode op, const Bytes& body) {
  u8(out, static_cast<std::uint8_t>(op));
  u64(out, body.size());
  out.insert(out.end(), body.begin(), body.end());
}
}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  crc = ~crc;
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    const std::uint32_t lo = crc ^ (static_cast<std::uint32_t>(bytes[i]) |
                                    static_cast<std::uint32_t>(bytes[i + 1]) << 8 |
                                    static_cast<std::uint32_t>(bytes[i + 2]) << 16 |
                                    static_cast<std::uint32_t>(bytes[i + 3]) << 24);
    crc = kSlices[7][lo & 0xFFU] ^ kSlices[6][(lo >> 8) & 0xFFU] ^ kSlices[5][(lo >> 16) & 0xFFU] ^
          kSlices[4][lo >> 24] ^ kSlices[3][bytes[i + 4]] ^ kSlices[2][bytes[i + 5]] ^
          kSlices[1][bytes[i + 6]] ^ kSlices[0][bytes[i + 7]];
  }
  for (; i < bytes.size(); ++i) crc = kCrcTable[(crc ^ bytes[i]) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

const char* to_string(McapError e) {
  switch (e) {
    case McapError::OpenFailed:
      return "cannot create the MCAP file";
    case McapError::WriteFailed:
      return "MCAP write failed";
    case McapError::UnknownChannel:
      return "message on a channel that was not added";
    case McapError::Closed:
      return "MCAP writer already closed";
    case McapError::kCount:
      break;
  }
  return "?";
}

Expected<McapWriter, McapError> McapWriter::open(const std::string& path, const WriterOptions& o) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return unexpected(McapError::OpenFailed);
  McapWriter w;
  w.f_ = f;
  w.opt_ = o;
  w.begin();
  return w;
}

McapWriter McapWriter::in_memory(const WriterOptions& o) {
  McapWriter w;
  w.memory_ = true;
  w.opt_ = o;
  w.begin();
  return w;
}

McapWriter::McapWriter(McapWriter&& o) noexcept {
  *this = std::move(o);
}

McapWriter& McapWriter::operator=(McapWriter&& o) noexcept {
  if (this == &o) return *this;
  if (f_ != nullptr) {
    (void)close();
    std::fclose(f_);
  }
  f_ = std::exchange(o.f_, nullptr);
  memory_ = o.memory_;
  failed_ = o.failed_;
  closed_ = std::exchange(o.closed_, true);
  opt_ = std::move(o.opt_);
  mem_ = std::move(o.mem_);
  out_ = std::move(o.out_);
  offset_ = o.offset_;
  data_crc_ = o.data_crc_;
  chunk_ = std::move(o.chunk_);
  chunk_index_ = std::move(o.chunk_index_);
  chunk_start_ns_ = o.chunk_start_ns_;
  chunk_end_ns_ = o.chunk_end_ns_;
  chunk_has_messages_ = o.chunk_has_messages_;
  schemas_ = std::move(o.schemas_);
  channels_ = std::move(o.channels_);
  schemas_in_chunk_ = std::move(o.schemas_in_chunk_);
  chunk_indexes_ = std::move(o.chunk_indexes_);
  metadata_index_ = std::move(o.metadata_index_);
  channel_counts_ = std::move(o.channel_counts_);
  message_count_ = o.message_count_;
  first_ns_ = o.first_ns_;
  last_ns_ = o.last_ns_;
  return *this;
}

McapWriter::~McapWriter() {
  if (!closed_) (void)close();
  if (f_ != nullptr) std::fclose(f_);
}

void McapWriter::begin() {
  closed_ = false;
  emit(kMagic);
  Bytes h;
  str(h, opt_.profile);
  str(h, opt_.library);
  emit_record(Opcode::Header, h);
}

void McapWriter::emit(std::span<const std::uint8_t> b) {
  offset_ += b.size();
  Bytes& dst = memory_ ? mem_ : out_;
  dst.insert(dst.end(), b.begin(), b.end());
}

void McapWriter::emit_record(Opcode op, const Bytes& body) {
  Bytes h;  // opcode and length (9 bytes), then the body straight from the caller's buffer
  u8(h, static_cast<std::uint8_t>(op));
  u64(h, body.size());
  emit(h);
  emit(body);
}

Expected<void, McapError> McapWriter::sink_status() const {
  if (failed_) return unexpected(McapError::WriteFailed);
  return {};
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, std::string(name), std::string(encoding), std::string(data)});
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const StringMap& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back(
      {id, schema_id, std::string(topic), std::string(message_encoding), metadata, 0, false});
  return id;
}

namespace {
Bytes schema_body(std::uint16_t id, const std::string& name, const std::string& enc,
                  const std::string& data) {
  Bytes b;
  u16(b, id);
  str(b, name);
  str(b, enc);
  str(b, data);  // bytes: u32 length + data, as a string
  return b;
}
Bytes channel_body(std::uint16_t id, std::uint16_t schema_id, const std::string& topic,
                   const std::string& enc, const StringMap& md) {
  Bytes b;
  u16(b, id);
  u16(b, schema_id);
  str(b, topic);
  str(b, enc);
  string_map(b, md);
  return b;
}
}  // namespace

Expected<void, McapError> McapWriter::write_message(std::uint16_t channel_id,
                                                    std::uint64_t log_time_ns,
                                                    std::uint64_t publish_time_ns,
                                                    std::span<const std::uint8_t> data) {
  if (closed_) return unexpected(McapError::Closed);
  if (channel_id >= channels_.size()) return unexpected(McapError::UnknownChannel);
  if (auto s = sink_status(); !s) return s;
  ChannelRec& ch = channels_[channel_id];
  if (!ch.in_chunk) {
    // First use: its schema (once) and its record go into this chunk, before the message.
    if (ch.schema_id != 0 && std::find(schemas_in_chunk_.begin(), schemas_in_chunk_.end(),
                                       ch.schema_id) == schemas_in_chunk_.end()) {
      const SchemaRec& s = schemas_[ch.schema_id - 1U];
      record(chunk_, Opcode::Schema, schema_body(s.id, s.name, s.encoding, s.data));
      schemas_in_chunk_.push_back(ch.schema_id);
    }
    record(chunk_, Opcode::Channel,
           channel_body(ch.id, ch.schema_id, ch.topic, ch.encoding, ch.metadata));
    ch.in_chunk = true;
  }
  if (!chunk_has_messages_) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  if (message_count_ == 0) first_ns_ = last_ns_ = log_time_ns;
  first_ns_ = std::min(first_ns_, log_time_ns);
  last_ns_ = std::max(last_ns_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  // The Message record straight into the chunk (no copy of the data on the way).
  u8(chunk_, static_cast<std::uint8_t>(Opcode::Message));
  u64(chunk_, 22 + data.size());
  u16(chunk_, channel_id);
  u32(chunk_, ch.next_sequence++);
  u64(chunk_, log_time_ns);
  u64(chunk_, publish_time_ns);
  chunk_.insert(chunk_.end(), data.begin(), data.end());
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= opt_.chunk_size) return flush_chunk();
  return {};
}

Expected<void, McapError> McapWriter::write_message(std::uint16_t channel_id,
                                                    std::uint64_t log_time_ns,
                                                    std::string_view data) {
  return write_message(channel_id, log_time_ns, log_time_ns,
                       std::span<const std::uint8_t>(
                           reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
}

Expected<void, McapError> McapWriter::flush_chunk() {
  if (!chunk_.empty()) {
    // Chunk: start, end, uncompressed size, uncompressed CRC, compression "", records (u64 len).
    // Its fields, then the records from chunk_ itself (not copied into a record first).
    Bytes c;
    u64(c, chunk_has_messages_ ? chunk_start_ns_ : 0);
    u64(c, chunk_has_messages_ ? chunk_end_ns_ : 0);
    u64(c, chunk_.size());
    u32(c, crc32(chunk_));
    str(c, "");
    u64(c, chunk_.size());
    ChunkIndexRec ix{chunk_has_messages_ ? chunk_start_ns_ : 0,
                     chunk_has_messages_ ? chunk_end_ns_ : 0,
                     offset_,
                     0,
                     {},
                     0,
                     chunk_.size()};
    const std::uint64_t before = offset_;
    Bytes h;
    u8(h, static_cast<std::uint8_t>(Opcode::Chunk));
    u64(h, c.size() + chunk_.size());
    emit(h);
    emit(c);
    emit(chunk_);
    ix.length = offset_ - before;
    // One MessageIndex per channel with messages in the chunk: (log time, offset in the chunk's
    // records), in the order written.
    const std::uint64_t index_start = offset_;
    for (const auto& [ch, entries] : chunk_index_) {
      Bytes mi;
      u16(mi, ch);
      u32(mi, entries.size() * 16);
      for (const auto& [t, off] : entries) {
        u64(mi, t);
        u64(mi, off);
      }
      ix.index_offsets[ch] = offset_;
      emit_record(Opcode::MessageIndex, mi);
    }
    ix.index_length = offset_ - index_start;
    chunk_indexes_.push_back(std::move(ix));
    chunk_.clear();
    chunk_index_.clear();
    chunk_has_messages_ = false;
  }
  if (!memory_ && !out_.empty()) {
    data_crc_ = crc32(out_, data_crc_);
    if (std::fwrite(out_.data(), 1, out_.size(), f_) != out_.size()) failed_ = true;
    out_.clear();
  }
  return sink_status();
}

Expected<void, McapError> McapWriter::write_metadata(const std::string& name, const StringMap& m) {
  if (closed_) return unexpected(McapError::Closed);
  if (auto s = flush_chunk(); !s) return s;  // Metadata lives outside chunks
  Bytes b;
  str(b, name);
  string_map(b, m);
  const std::uint64_t at = offset_;
  emit_record(Opcode::Metadata, b);
  metadata_index_.push_back({name, {at, offset_ - at}});
  return {};
}

Expected<void, McapError> McapWriter::close() {
  if (closed_) return unexpected(McapError::Closed);
  auto flushed = flush_chunk();
  closed_ = true;
  if (!flushed) return flushed;
  // The data section's CRC covers every byte before the DataEnd record.
  if (memory_) data_crc_ = crc32(mem_);
  Bytes de;
  u32(de, data_crc_);
  emit_record(Opcode::DataEnd, de);

  // Summary: groups of records of one opcode; a SummaryOffset record per group.
  const std::uint64_t summary_start = offset_;
  Bytes summary;
  std::vector<std::tuple<Opcode, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](Opcode op, auto&& each) {
    const std::uint64_t start = summary_start + summary.size();
    each();
    const std::uint64_t len = summary_start + summary.size() - start;
    if (len > 0) groups.emplace_back(op, start, len);
  };
  group(Opcode::Schema, [&] {
    for (const auto& s : schemas_)
      record(summary, Opcode::Schema, schema_body(s.id, s.name, s.encoding, s.data));
  });
  group(Opcode::Channel, [&] {
    for (const auto& c : channels_)
      record(summary, Opcode::Channel,
             channel_body(c.id, c.schema_id, c.topic, c.encoding, c.metadata));
  });
  group(Opcode::Statistics, [&] {
    Bytes s;
    u64(s, message_count_);
    u16(s, schemas_.size());
    u32(s, channels_.size());
    u32(s, 0);  // attachments
    u32(s, metadata_index_.size());
    u32(s, chunk_indexes_.size());
    u64(s, first_ns_);
    u64(s, last_ns_);
    Bytes counts;
    for (const auto& [ch, n] : channel_counts_) {
      u16(counts, ch);
      u64(counts, n);
    }
    u32(s, counts.size());
    s.insert(s.end(), counts.begin(), counts.end());
    record(summary, Opcode::Statistics, s);
  });
  group(Opcode::ChunkIndex, [&] {
    for (const auto& ix : chunk_indexes_) {
      Bytes b;
      u64(b, ix.start_ns);
      u64(b, ix.end_ns);
      u64(b, ix.offset);
      u64(b, ix.length);
      u32(b, ix.index_offsets.size() * 10);
      for (const auto& [ch, off] : ix.index_offsets) {
        u16(b, ch);
        u64(b, off);
      }
      u64(b, ix.index_length);
      str(b, "");
      u64(b, ix.size);  // compressed size == uncompressed size: no compression
      u64(b, ix.size);
      record(summary, Opcode::ChunkIndex, b);
    }
  });
  group(Opcode::MetadataIndex, [&] {
    for (const auto& [name, where] : metadata_index_) {
      Bytes b;
      u64(b, where.first);
      u64(b, where.second);
      str(b, name);
      record(summary, Opcode::MetadataIndex, b);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, start, len] : groups) {
    Bytes b;
    u8(b, static_cast<std::uint8_t>(op));
    u64(b, start);
    u64(b, len);
    record(summary, Opcode::SummaryOffset, b);
  }
  // Footer: the summary CRC covers the summary and the footer up to (not including) its CRC:
  // opcode, length, summary_start, summary_offset_start.
  Bytes footer;
  u8(footer, static_cast<std::uint8_t>(Opcode::Footer));
  u64(footer, 20);
  u64(footer, summary_start);
  u64(footer, summary_offset_start);
  std::uint32_t crc = crc32(summary);
  crc = crc32(footer, crc);
  u32(footer, crc);
  emit(summary);
  emit(footer);
  emit(kMagic);
  if (!memory_) {
    if (std::fwrite(out_.data(), 1, out_.size(), f_) != out_.size() || std::fflush(f_) != 0)
      failed_ = true;
    out_.clear();
  }
  return sink_status();
}

}  // namespace airdock::io::mcap
