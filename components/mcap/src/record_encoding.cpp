#include "mav_mcap/record_encoding.hpp"

#include <cstring>
#include <limits>

namespace mav::mcap {

std::string opcode_name(std::uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kHeader: return "Header";
    case Opcode::kFooter: return "Footer";
    case Opcode::kSchema: return "Schema";
    case Opcode::kChannel: return "Channel";
    case Opcode::kMessage: return "Message";
    case Opcode::kChunk: return "Chunk";
    case Opcode::kMessageIndex: return "MessageIndex";
    case Opcode::kChunkIndex: return "ChunkIndex";
    case Opcode::kAttachment: return "Attachment";
    case Opcode::kAttachmentIndex: return "AttachmentIndex";
    case Opcode::kStatistics: return "Statistics";
    case Opcode::kMetadata: return "Metadata";
    case Opcode::kMetadataIndex: return "MetadataIndex";
    case Opcode::kSummaryOffset: return "SummaryOffset";
    case Opcode::kDataEnd: return "DataEnd";
  }
  static const char* kHex = "0123456789ABCDEF";
  return std::string("opcode 0x") + kHex[opcode >> 4] + kHex[opcode & 0xF];
}

// --- RecordBuilder ------------------------------------------------------------------------------

void RecordBuilder::string(std::string_view s) {
  if (s.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("mcap: a string of " + std::to_string(s.size()) + " bytes exceeds the 4 GiB limit");
  u32(static_cast<std::uint32_t>(s.size()));
  raw(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

void RecordBuilder::raw(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  std::memcpy(grow(size), data, size);
}

std::size_t RecordBuilder::begin_record(Opcode op) {
  u8(static_cast<std::uint8_t>(op));
  u64(0);
  return out_.size();
}

void RecordBuilder::end_record(std::size_t content_start) {
  store_le64(out_.data() + content_start - 8, out_.size() - content_start);
}

namespace {

// Runs `body(builder)` inside a record frame and returns the bytes appended.
template <typename Body>
std::size_t framed(Bytes& out, Opcode op, Body&& body) {
  const std::size_t before = out.size();
  RecordBuilder b(out);
  const std::size_t content = b.begin_record(op);
  body(b);
  b.end_record(content);
  return out.size() - before;
}

void put_u32_length(RecordBuilder& b, std::size_t n, const char* what) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(std::string("mcap: ") + what + " of " + std::to_string(n) + " bytes exceeds the 4 GiB limit");
  b.u32(static_cast<std::uint32_t>(n));
}

}  // namespace

std::size_t append_header(Bytes& out, const Header& h) {
  return framed(out, Opcode::kHeader, [&](RecordBuilder& b) {
    b.string(h.profile);
    b.string(h.library);
  });
}

std::size_t append_footer(Bytes& out, const Footer& f) {
  return framed(out, Opcode::kFooter, [&](RecordBuilder& b) {
    b.u64(f.summary_start);
    b.u64(f.summary_offset_start);
    b.u32(f.summary_crc);
  });
}

std::size_t append_schema(Bytes& out, const Schema& s) {
  return framed(out, Opcode::kSchema, [&](RecordBuilder& b) {
    b.u16(s.id);
    b.string(s.name);
    b.string(s.encoding);
    put_u32_length(b, s.data.size(), "schema data");
    b.raw(s.data.data(), s.data.size());
  });
}

std::size_t append_channel(Bytes& out, const Channel& c) {
  return framed(out, Opcode::kChannel, [&](RecordBuilder& b) {
    b.u16(c.id);
    b.u16(c.schema_id);
    b.string(c.topic);
    b.string(c.message_encoding);
    std::size_t map_bytes = 0;
    for (const auto& [k, v] : c.metadata) map_bytes += 8 + k.size() + v.size();
    put_u32_length(b, map_bytes, "channel metadata");
    for (const auto& [k, v] : c.metadata) {
      b.string(k);
      b.string(v);
    }
  });
}

std::size_t append_message(Bytes& out, const MessageHeader& m, const std::uint8_t* data, std::size_t size) {
  // Hot path: one resize, fixed stores and one memcpy.
  const std::size_t at = out.size();
  const std::size_t total = kRecordPrefixBytes + kMessageFixedBytes + size;
  out.resize(at + total);
  std::uint8_t* p = out.data() + at;
  p[0] = static_cast<std::uint8_t>(Opcode::kMessage);
  store_le64(p + 1, kMessageFixedBytes + size);
  store_le16(p + 9, m.channel_id);
  store_le32(p + 11, m.sequence);
  store_le64(p + 15, m.log_time_ns);
  store_le64(p + 23, m.publish_time_ns);
  if (size > 0) std::memcpy(p + 31, data, size);
  return total;
}

std::size_t append_chunk_prefix(Bytes& out, const ChunkHeader& h) {
  const std::size_t before = out.size();
  RecordBuilder b(out);
  b.u8(static_cast<std::uint8_t>(Opcode::kChunk));
  b.u64(8 + 8 + 8 + 4 + 4 + h.compression.size() + 8 + h.records_size);
  b.u64(h.message_start_time_ns);
  b.u64(h.message_end_time_ns);
  b.u64(h.uncompressed_size);
  b.u32(h.uncompressed_crc);
  b.string(h.compression);
  b.u64(h.records_size);
  return out.size() - before;
}

std::size_t append_message_index(Bytes& out, std::uint16_t channel_id, std::span<const MessageIndexEntry> entries) {
  return framed(out, Opcode::kMessageIndex, [&](RecordBuilder& b) {
    b.u16(channel_id);
    put_u32_length(b, entries.size() * 16, "message index");
    for (const auto& e : entries) {
      b.u64(e.log_time_ns);
      b.u64(e.offset);
    }
  });
}

std::size_t append_chunk_index(Bytes& out, const ChunkIndex& c) {
  return framed(out, Opcode::kChunkIndex, [&](RecordBuilder& b) {
    b.u64(c.message_start_time_ns);
    b.u64(c.message_end_time_ns);
    b.u64(c.chunk_start_offset);
    b.u64(c.chunk_length);
    put_u32_length(b, c.message_index_offsets.size() * 10, "message index offsets");
    for (const auto& [id, off] : c.message_index_offsets) {
      b.u16(id);
      b.u64(off);
    }
    b.u64(c.message_index_length);
    b.string(c.compression);
    b.u64(c.compressed_size);
    b.u64(c.uncompressed_size);
  });
}

std::size_t append_statistics(Bytes& out, const Statistics& s) {
  return framed(out, Opcode::kStatistics, [&](RecordBuilder& b) {
    b.u64(s.message_count);
    b.u16(s.schema_count);
    b.u32(s.channel_count);
    b.u32(s.attachment_count);
    b.u32(s.metadata_count);
    b.u32(s.chunk_count);
    b.u64(s.message_start_time_ns);
    b.u64(s.message_end_time_ns);
    put_u32_length(b, s.channel_message_counts.size() * 10, "channel message counts");
    for (const auto& [id, n] : s.channel_message_counts) {
      b.u16(id);
      b.u64(n);
    }
  });
}

std::size_t append_summary_offset(Bytes& out, const SummaryOffset& s) {
  return framed(out, Opcode::kSummaryOffset, [&](RecordBuilder& b) {
    b.u8(s.group_opcode);
    b.u64(s.group_start);
    b.u64(s.group_length);
  });
}

std::size_t append_data_end(Bytes& out, const DataEnd& d) {
  return framed(out, Opcode::kDataEnd, [&](RecordBuilder& b) { b.u32(d.data_section_crc); });
}

// --- FieldReader --------------------------------------------------------------------------------

void FieldReader::need(std::uint64_t n, const char* field) const {
  if (n > remaining()) {
    throw DecodeError(std::string(record_) + " record: field '" + field + "' needs " + std::to_string(n) +
                      " bytes at content offset " + std::to_string(pos_) + ", only " + std::to_string(remaining()) +
                      " left");
  }
}

std::uint8_t FieldReader::u8(const char* field) {
  need(1, field);
  return data_[pos_++];
}
std::uint16_t FieldReader::u16(const char* field) {
  need(2, field);
  const auto v = load_le16(data_.data() + pos_);
  pos_ += 2;
  return v;
}
std::uint32_t FieldReader::u32(const char* field) {
  need(4, field);
  const auto v = load_le32(data_.data() + pos_);
  pos_ += 4;
  return v;
}
std::uint64_t FieldReader::u64(const char* field) {
  need(8, field);
  const auto v = load_le64(data_.data() + pos_);
  pos_ += 8;
  return v;
}
ByteSpan FieldReader::bytes(std::uint64_t n, const char* field) {
  need(n, field);
  const ByteSpan s = data_.subspan(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return s;
}
ByteSpan FieldReader::prefixed_u32(const char* field) {
  const std::uint32_t n = u32(field);
  return bytes(n, field);
}
std::string FieldReader::string(const char* field) {
  const ByteSpan s = prefixed_u32(field);
  return std::string(reinterpret_cast<const char*>(s.data()), s.size());
}

// --- decoders -----------------------------------------------------------------------------------

Header decode_header(ByteSpan content) {
  FieldReader r(content, "Header");
  Header h;
  h.profile = r.string("profile");
  h.library = r.string("library");
  return h;
}

Footer decode_footer(ByteSpan content) {
  FieldReader r(content, "Footer");
  Footer f;
  f.summary_start = r.u64("summary_start");
  f.summary_offset_start = r.u64("summary_offset_start");
  f.summary_crc = r.u32("summary_crc");
  return f;
}

Schema decode_schema(ByteSpan content) {
  FieldReader r(content, "Schema");
  Schema s;
  s.id = r.u16("id");
  s.name = r.string("name");
  s.encoding = r.string("encoding");
  const ByteSpan d = r.prefixed_u32("data");
  s.data.assign(d.begin(), d.end());
  return s;
}

Channel decode_channel(ByteSpan content) {
  FieldReader r(content, "Channel");
  Channel c;
  c.id = r.u16("id");
  c.schema_id = r.u16("schema_id");
  c.topic = r.string("topic");
  c.message_encoding = r.string("message_encoding");
  FieldReader m(r.prefixed_u32("metadata"), "Channel");
  while (m.remaining() > 0) {
    std::string k = m.string("metadata key");
    std::string v = m.string("metadata value");
    c.metadata.emplace(std::move(k), std::move(v));
  }
  return c;
}

MessageHeader decode_message_header(ByteSpan content) {
  FieldReader r(content, "Message");
  MessageHeader m;
  m.channel_id = r.u16("channel_id");
  m.sequence = r.u32("sequence");
  m.log_time_ns = r.u64("log_time");
  m.publish_time_ns = r.u64("publish_time");
  return m;
}

ChunkHeader decode_chunk_header(ByteSpan content, std::size_t* records_offset) {
  FieldReader r(content, "Chunk");
  ChunkHeader h;
  h.message_start_time_ns = r.u64("message_start_time");
  h.message_end_time_ns = r.u64("message_end_time");
  h.uncompressed_size = r.u64("uncompressed_size");
  h.uncompressed_crc = r.u32("uncompressed_crc");
  h.compression = r.string("compression");
  h.records_size = r.u64("records length");
  if (h.records_size > r.remaining()) {
    throw DecodeError("Chunk record: records field of " + std::to_string(h.records_size) + " bytes, only " +
                      std::to_string(r.remaining()) + " left in the record");
  }
  if (records_offset) *records_offset = r.position();
  return h;
}

std::pair<std::uint16_t, std::vector<MessageIndexEntry>> decode_message_index(ByteSpan content) {
  FieldReader r(content, "MessageIndex");
  const std::uint16_t id = r.u16("channel_id");
  FieldReader a(r.prefixed_u32("records"), "MessageIndex");
  std::vector<MessageIndexEntry> entries;
  entries.reserve(a.remaining() / 16);
  while (a.remaining() > 0) {
    MessageIndexEntry e;
    e.log_time_ns = a.u64("log_time");
    e.offset = a.u64("offset");
    entries.push_back(e);
  }
  return {id, std::move(entries)};
}

ChunkIndex decode_chunk_index(ByteSpan content) {
  FieldReader r(content, "ChunkIndex");
  ChunkIndex c;
  c.message_start_time_ns = r.u64("message_start_time");
  c.message_end_time_ns = r.u64("message_end_time");
  c.chunk_start_offset = r.u64("chunk_start_offset");
  c.chunk_length = r.u64("chunk_length");
  FieldReader m(r.prefixed_u32("message_index_offsets"), "ChunkIndex");
  while (m.remaining() > 0) {
    const std::uint16_t id = m.u16("message_index_offsets channel id");
    c.message_index_offsets[id] = m.u64("message_index_offsets offset");
  }
  c.message_index_length = r.u64("message_index_length");
  c.compression = r.string("compression");
  c.compressed_size = r.u64("compressed_size");
  c.uncompressed_size = r.u64("uncompressed_size");
  return c;
}

Statistics decode_statistics(ByteSpan content) {
  FieldReader r(content, "Statistics");
  Statistics s;
  s.message_count = r.u64("message_count");
  s.schema_count = r.u16("schema_count");
  s.channel_count = r.u32("channel_count");
  s.attachment_count = r.u32("attachment_count");
  s.metadata_count = r.u32("metadata_count");
  s.chunk_count = r.u32("chunk_count");
  s.message_start_time_ns = r.u64("message_start_time");
  s.message_end_time_ns = r.u64("message_end_time");
  FieldReader m(r.prefixed_u32("channel_message_counts"), "Statistics");
  while (m.remaining() > 0) {
    const std::uint16_t id = m.u16("channel_message_counts channel id");
    s.channel_message_counts[id] = m.u64("channel_message_counts count");
  }
  return s;
}

SummaryOffset decode_summary_offset(ByteSpan content) {
  FieldReader r(content, "SummaryOffset");
  SummaryOffset s;
  s.group_opcode = r.u8("group_opcode");
  s.group_start = r.u64("group_start");
  s.group_length = r.u64("group_length");
  return s;
}

DataEnd decode_data_end(ByteSpan content) {
  FieldReader r(content, "DataEnd");
  DataEnd d;
  d.data_section_crc = r.u32("data_section_crc");
  return d;
}

}  // namespace mav::mcap
