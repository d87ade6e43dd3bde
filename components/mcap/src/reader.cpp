#include "mav_mcap/reader.hpp"

#include <algorithm>
#include <cstdio>

#include "mav_mcap/crc32.hpp"
#include "reader_state.hpp"

namespace mav::mcap {

namespace {

std::string hex_bytes(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char buf[4];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof(buf), i ? " %02X" : "%02X", p[i]);
    s += buf;
  }
  return s;
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08X", v);
  return buf;
}

// Reads the Footer at the end and the summary it points to. Any problem leaves the state
// without summary (the cursors then scan linearly) and records why.
void load_footer_and_summary(ReaderState& st) {
  const std::uint64_t size = st.file.size();
  const std::uint64_t min_size = kMagic.size() + kFooterRecordBytes + kMagic.size();
  std::uint8_t tail[kFooterRecordBytes + 8];
  if (size < min_size) {
    st.open_issues.emplace_back(ReadErrorKind::kTruncated, size,
                                "no room for a Footer and trailing magic in " + std::to_string(size) +
                                    " bytes: the file is truncated; messages are read by a linear scan");
    return;
  }
  const std::uint64_t footer_offset = size - sizeof(tail);
  st.file.read_at(footer_offset, tail, sizeof(tail));
  if (!std::equal(kMagic.begin(), kMagic.end(), tail + kFooterRecordBytes)) {
    st.open_issues.emplace_back(ReadErrorKind::kTruncated, size - kMagic.size(),
                                "expected the trailing MCAP magic, found " + hex_bytes(tail + kFooterRecordBytes, 8) +
                                    ": the file is truncated or still being written; messages are read by a linear scan");
    return;
  }
  if (tail[0] != static_cast<std::uint8_t>(Opcode::kFooter) || load_le64(tail + 1) != kFooterContentBytes) {
    st.open_issues.emplace_back(ReadErrorKind::kMalformed, footer_offset,
                                "expected a Footer record (opcode 0x02, length 20) before the trailing magic, found " +
                                    opcode_name(tail[0]) + " of length " + std::to_string(load_le64(tail + 1)));
    return;
  }
  const Footer f = decode_footer(ByteSpan(tail + kRecordPrefixBytes, kFooterContentBytes));
  st.footer = f;
  st.footer_offset = footer_offset;
  if (f.summary_start == 0) return;  // a valid file without summary
  if (f.summary_start < kMagic.size() || f.summary_start > footer_offset ||
      (f.summary_offset_start != 0 && (f.summary_offset_start < f.summary_start || f.summary_offset_start > footer_offset))) {
    st.open_issues.emplace_back(ReadErrorKind::kMalformed, footer_offset,
                                "Footer summary_start " + std::to_string(f.summary_start) + " / summary_offset_start " +
                                    std::to_string(f.summary_offset_start) + " lie outside [8, " +
                                    std::to_string(footer_offset) + "]; summary ignored");
    return;
  }
  const std::uint64_t summary_bytes = footer_offset - f.summary_start;
  if (summary_bytes > st.options.max_record_bytes) {
    st.open_issues.emplace_back(ReadErrorKind::kMalformed, f.summary_start,
                                "summary of " + std::to_string(summary_bytes) + " bytes exceeds max_record_bytes; ignored");
    return;
  }
  Bytes summary(static_cast<std::size_t>(summary_bytes));
  if (!summary.empty()) st.file.read_at(f.summary_start, summary.data(), summary.size());
  if (st.options.verify_crcs && f.summary_crc != 0) {
    Crc32 c;
    c.update(summary);
    c.update(tail, kRecordPrefixBytes + 16);  // the Footer up to summary_crc
    if (c.value() != f.summary_crc) {
      st.open_issues.emplace_back(ReadErrorKind::kCrcMismatch, f.summary_start,
                                  "summary CRC mismatch: Footer says " + hex32(f.summary_crc) + ", bytes [" +
                                      std::to_string(f.summary_start) + ", " + std::to_string(footer_offset + 25) +
                                      ") give " + hex32(c.value()) + "; summary ignored, reading by linear scan");
      return;
    }
  }
  const std::uint64_t records_end = (f.summary_offset_start != 0 ? f.summary_offset_start : footer_offset) - f.summary_start;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::optional<Statistics> stats;
  std::vector<ChunkIndex> chunks;
  std::size_t pos = 0;
  try {
    while (pos < records_end) {
      const std::uint64_t at = f.summary_start + pos;
      if (records_end - pos < kRecordPrefixBytes)
        throw ReadError(ReadErrorKind::kMalformed, at, "summary record prefix runs past the summary section");
      const std::uint8_t op = summary[pos];
      const std::uint64_t len = load_le64(summary.data() + pos + 1);
      if (len > records_end - pos - kRecordPrefixBytes)
        throw ReadError(ReadErrorKind::kMalformed, at,
                        "summary " + opcode_name(op) + " record of " + std::to_string(len) +
                            " bytes runs past the summary section");
      const ByteSpan body(summary.data() + pos + kRecordPrefixBytes, static_cast<std::size_t>(len));
      try {
        switch (static_cast<Opcode>(op)) {
          case Opcode::kSchema: {
            Schema s = decode_schema(body);
            if (s.id != 0) schemas.try_emplace(s.id, std::move(s));
            break;
          }
          case Opcode::kChannel: {
            Channel c = decode_channel(body);
            channels.try_emplace(c.id, std::move(c));
            break;
          }
          case Opcode::kStatistics: stats = decode_statistics(body); break;
          case Opcode::kChunkIndex: {
            ChunkIndex ci = decode_chunk_index(body);
            if (ci.chunk_start_offset < kMagic.size() || ci.chunk_start_offset > footer_offset)
              throw DecodeError("ChunkIndex chunk_start_offset " + std::to_string(ci.chunk_start_offset) +
                                " lies outside the file");
            chunks.push_back(std::move(ci));
            break;
          }
          default: break;
        }
      } catch (const DecodeError& e) {
        throw ReadError(ReadErrorKind::kMalformed, at, std::string("summary: ") + e.what());
      }
      pos += kRecordPrefixBytes + static_cast<std::size_t>(len);
    }
  } catch (const ReadError& e) {
    st.open_issues.push_back(e);
    st.open_issues.emplace_back(ReadErrorKind::kMalformed, f.summary_start, "summary ignored; reading by linear scan");
    return;
  }
  std::sort(chunks.begin(), chunks.end(),
            [](const ChunkIndex& a, const ChunkIndex& b) { return a.chunk_start_offset < b.chunk_start_offset; });
  st.schemas = std::move(schemas);
  st.channels = std::move(channels);
  st.statistics = std::move(stats);
  st.chunk_indexes = std::move(chunks);
  st.has_summary = true;
}

}  // namespace

// --- MessageCursor ------------------------------------------------------------------------------

MessageCursor::MessageCursor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MessageCursor::~MessageCursor() = default;
MessageCursor::MessageCursor(MessageCursor&&) noexcept = default;
MessageCursor& MessageCursor::operator=(MessageCursor&&) noexcept = default;
const MessageView* MessageCursor::next() { return impl_->next(); }
const std::vector<ReadError>& MessageCursor::issues() const { return impl_->issues; }
std::uint64_t MessageCursor::chunks_read() const { return impl_->chunks_read; }
const std::map<std::string, std::uint64_t>& MessageCursor::chunks_by_compression() const {
  return impl_->chunks_by_compression;
}

void ReadReport::throw_if_error() const {
  if (!issues.empty()) throw issues.front();
}

// --- Reader -------------------------------------------------------------------------------------

Reader::Reader(ReaderOptions options) : state_(std::make_unique<ReaderState>()) { state_->options = options; }
Reader::~Reader() = default;

void Reader::open(const std::string& path) {
  const ReaderOptions options = state_->options;
  state_ = std::make_unique<ReaderState>();
  state_->options = options;
  ReaderState& st = *state_;
  st.file.open(path);
  const std::uint64_t size = st.file.size();
  std::uint8_t magic[8] = {};
  const std::size_t have = static_cast<std::size_t>(std::min<std::uint64_t>(size, 8));
  if (have > 0) st.file.read_at(0, magic, have);
  if (!std::equal(magic, magic + have, kMagic.begin())) {
    throw ReadError(ReadErrorKind::kBadMagic, 0,
                    "expected MCAP magic 89 4D 43 41 50 30 0D 0A, found " + hex_bytes(magic, have) + " in '" + path + "'");
  }
  if (have < 8) {
    throw ReadError(ReadErrorKind::kTruncated, 0,
                    "'" + path + "' has " + std::to_string(size) + " bytes, less than the 8-byte MCAP magic");
  }
  try {
    const detail::RecordPrefix p = detail::read_record_prefix(st, kMagic.size());
    if (p.opcode != static_cast<std::uint8_t>(Opcode::kHeader))
      throw ReadError(ReadErrorKind::kMalformed, p.offset,
                      "expected a Header record (opcode 0x01) after the magic, found " + opcode_name(p.opcode));
    Bytes content(static_cast<std::size_t>(p.content_length));
    if (!content.empty()) st.file.read_at(p.offset + kRecordPrefixBytes, content.data(), content.size());
    try {
      st.header = decode_header(content);
    } catch (const DecodeError& e) {
      throw ReadError(ReadErrorKind::kMalformed, p.offset, e.what());
    }
  } catch (const ReadError& e) {
    st.open_issues.push_back(e);
  }
  load_footer_and_summary(st);
}

void Reader::close() { state_->file.close(); }
const std::string& Reader::path() const { return state_->file.path(); }
std::uint64_t Reader::file_size() const { return state_->file.size(); }
const Header& Reader::header() const { return state_->header; }
bool Reader::has_summary() const { return state_->has_summary; }
const std::vector<ReadError>& Reader::open_issues() const { return state_->open_issues; }
const std::map<std::uint16_t, Schema>& Reader::schemas() const { return state_->schemas; }
const std::map<std::uint16_t, Channel>& Reader::channels() const { return state_->channels; }
const std::optional<Statistics>& Reader::statistics() const { return state_->statistics; }
const std::vector<ChunkIndex>& Reader::chunk_indexes() const { return state_->chunk_indexes; }

MessageCursor Reader::messages(ReadOrder order) const {
  if (!state_->file.is_open()) throw std::logic_error("mcap::Reader::messages: no file is open");
  ReaderState& st = *state_;
  return MessageCursor(order == ReadOrder::kLogTime ? detail::make_log_time_cursor(st) : detail::make_linear_cursor(st));
}

ReadReport Reader::read_all(const std::function<void(const MessageView&)>& fn, ReadOrder order) const {
  MessageCursor c = messages(order);
  ReadReport r;
  while (const MessageView* m = c.next()) {
    fn(*m);
    ++r.messages;
  }
  r.issues = c.issues();
  return r;
}

}  // namespace mav::mcap
