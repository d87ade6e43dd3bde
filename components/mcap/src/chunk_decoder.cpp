// Shared by both cursors: bounds-checked record prefixes and whole-chunk decoding.
#include <cstdio>

#include "mav_mcap/crc32.hpp"
#include "reader_state.hpp"

namespace mav::mcap::detail {

namespace {
std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08X", v);
  return buf;
}
}  // namespace

std::string compression_label(const std::string& c) { return c.empty() ? "none" : c; }

RecordPrefix read_record_prefix(const ReaderState& st, std::uint64_t offset) {
  const std::uint64_t size = st.file.size();
  const std::uint64_t left = offset <= size ? size - offset : 0;
  if (left < kRecordPrefixBytes) {
    throw ReadError(ReadErrorKind::kTruncated, offset,
                    "expected a 9-byte record prefix (opcode + length), only " + std::to_string(left) +
                        " bytes left: the file is cut inside a record");
  }
  std::uint8_t buf[kRecordPrefixBytes];
  st.file.read_at(offset, buf, sizeof(buf));
  RecordPrefix p;
  p.opcode = buf[0];
  p.offset = offset;
  p.content_length = load_le64(buf + 1);
  const std::uint64_t content_left = left - kRecordPrefixBytes;
  if (p.content_length > content_left) {
    throw ReadError(ReadErrorKind::kTruncated, offset,
                    opcode_name(p.opcode) + " record of " + std::to_string(p.content_length) +
                        " bytes runs past the end of the file (" + std::to_string(content_left) + " bytes left)");
  }
  if (p.content_length > st.options.max_record_bytes) {
    throw ReadError(ReadErrorKind::kMalformed, offset,
                    opcode_name(p.opcode) + " record of " + std::to_string(p.content_length) +
                        " bytes exceeds max_record_bytes = " + std::to_string(st.options.max_record_bytes));
  }
  return p;
}

void decode_chunk(ReaderState& st, std::uint64_t file_offset, ByteSpan content, ChunkDecompressor& decompressor,
                  DecodedChunk& out) {
  out.clear();
  out.file_offset = file_offset;
  auto fail = [&](ReadErrorKind kind, const std::string& what) {
    out.clear();
    throw ReadError(kind, file_offset, what);
  };

  std::size_t records_offset = 0;
  try {
    out.header = decode_chunk_header(content, &records_offset);
  } catch (const DecodeError& e) {
    fail(ReadErrorKind::kMalformed, e.what());
  }
  const ChunkHeader& h = out.header;
  if (!ChunkDecompressor::supports(h.compression))
    fail(ReadErrorKind::kUnsupported, "Chunk compression '" + h.compression + "' is not supported (\"\", zstd, lz4)");
  if (h.uncompressed_size > st.options.max_record_bytes)
    fail(ReadErrorKind::kMalformed, "Chunk uncompressed_size " + std::to_string(h.uncompressed_size) +
                                        " exceeds max_record_bytes = " + std::to_string(st.options.max_record_bytes));
  try {
    decompressor.decompress(h.compression, content.subspan(records_offset, static_cast<std::size_t>(h.records_size)),
                            h.uncompressed_size, out.records);
  } catch (const DecodeError& e) {
    fail(ReadErrorKind::kMalformed, "Chunk (" + compression_label(h.compression) + ") does not decompress: " + e.what());
  }
  if (st.options.verify_crcs && h.uncompressed_crc != 0) {
    const std::uint32_t got = crc32(out.records);
    if (got != h.uncompressed_crc)
      fail(ReadErrorKind::kCrcMismatch, "Chunk CRC mismatch: uncompressed_crc says " + hex32(h.uncompressed_crc) + ", its " +
                                            std::to_string(out.records.size()) + " decompressed bytes give " + hex32(got));
  }

  // The records inside: Schema and Channel are registered, Message located; others skipped.
  const ByteSpan recs(out.records);
  std::size_t pos = 0;
  while (pos < recs.size()) {
    const std::size_t left = recs.size() - pos;
    if (left < kRecordPrefixBytes)
      fail(ReadErrorKind::kMalformed, "Chunk: inner record at uncompressed offset " + std::to_string(pos) +
                                          " needs a 9-byte prefix, only " + std::to_string(left) + " bytes left");
    const std::uint8_t op = recs[pos];
    const std::uint64_t len = load_le64(recs.data() + pos + 1);
    if (len > left - kRecordPrefixBytes)
      fail(ReadErrorKind::kMalformed, "Chunk: inner " + opcode_name(op) + " record at uncompressed offset " +
                                          std::to_string(pos) + " of " + std::to_string(len) + " bytes runs past the chunk end (" +
                                          std::to_string(left - kRecordPrefixBytes) + " bytes left)");
    const ByteSpan body = recs.subspan(pos + kRecordPrefixBytes, static_cast<std::size_t>(len));
    try {
      switch (static_cast<Opcode>(op)) {
        case Opcode::kSchema: st.add_schema(decode_schema(body)); break;
        case Opcode::kChannel: st.add_channel(decode_channel(body)); break;
        case Opcode::kMessage: {
          DecodedChunk::Entry e;
          e.header = decode_message_header(body);
          e.data_offset = pos + kRecordPrefixBytes + kMessageFixedBytes;
          e.data_size = static_cast<std::size_t>(len - kMessageFixedBytes);
          out.messages.push_back(e);
          break;
        }
        default: break;
      }
    } catch (const DecodeError& e) {
      fail(ReadErrorKind::kMalformed, "Chunk: inner record at uncompressed offset " + std::to_string(pos) + ": " + e.what());
    }
    pos += kRecordPrefixBytes + static_cast<std::size_t>(len);
  }
}

bool resolve_view(const ReaderState& st, const MessageHeader& h, ByteSpan data, std::uint64_t chunk_offset,
                  MessageView& view, std::set<std::uint16_t>& reported, std::vector<ReadError>& issues) {
  const auto ch = st.channels.find(h.channel_id);
  if (ch == st.channels.end()) {
    if (reported.insert(h.channel_id).second)
      issues.emplace_back(ReadErrorKind::kMalformed, chunk_offset,
                          "message on channel " + std::to_string(h.channel_id) +
                              " that no Channel record defines (its messages are skipped)");
    return false;
  }
  view.channel = &ch->second;
  view.schema = nullptr;
  if (ch->second.schema_id != 0) {
    const auto sc = st.schemas.find(ch->second.schema_id);
    if (sc != st.schemas.end()) {
      view.schema = &sc->second;
    } else if (reported.insert(h.channel_id).second) {
      issues.emplace_back(ReadErrorKind::kMalformed, chunk_offset,
                          "channel " + std::to_string(h.channel_id) + " ('" + ch->second.topic + "') names schema " +
                              std::to_string(ch->second.schema_id) + " that no Schema record defines");
    }
  }
  view.sequence = h.sequence;
  view.log_time_ns = h.log_time_ns;
  view.publish_time_ns = h.publish_time_ns;
  view.data = data;
  view.chunk_offset = chunk_offset;
  return true;
}

}  // namespace mav::mcap::detail
