// File-order reading: a linear scan of the records from the magic to the Footer. Works on any
// file, including one cut short (no Footer), and is how a crashed recording is recovered.
#include <algorithm>
#include <set>

#include "mav_mcap/crc32.hpp"
#include "reader_state.hpp"

namespace mav::mcap::detail {

namespace {

std::string hex32(std::uint32_t v) {
  static const char* kHex = "0123456789ABCDEF";
  std::string s = "0x";
  for (int i = 7; i >= 0; --i) s += kHex[(v >> (4 * i)) & 0xF];
  return s;
}

class LinearCursor final : public MessageCursor::Impl {
 public:
  explicit LinearCursor(ReaderState& st) : st_(st) { crc_.update(kMagic.data(), kMagic.size()); }

  const MessageView* next() override {
    while (true) {
      while (next_entry_ < chunk_.messages.size()) {
        const auto& e = chunk_.messages[next_entry_++];
        const ByteSpan data = ByteSpan(chunk_.records).subspan(e.data_offset, e.data_size);
        if (resolve_view(st_, e.header, data, chunk_.file_offset, view_, reported_, issues)) return &view_;
      }
      if (done_) return nullptr;
      if (step()) return &view_;
    }
  }

 private:
  // Reads one record at pos_; true when it was a message outside chunks (view_ filled).
  bool step() {
    const std::uint64_t size = st_.file.size();
    if (pos_ >= size) {
      issues.emplace_back(ReadErrorKind::kTruncated, pos_,
                          "the file ends after " + std::to_string(size) +
                              " bytes without DataEnd/Footer records (a recording cut short?)");
      done_ = true;
      return false;
    }
    RecordPrefix p;
    try {
      p = read_record_prefix(st_, pos_);
    } catch (const ReadError& e) {
      issues.push_back(e);
      done_ = true;
      return false;
    }
    content_.resize(static_cast<std::size_t>(p.content_length));
    if (!content_.empty()) st_.file.read_at(p.offset + kRecordPrefixBytes, content_.data(), content_.size());
    const auto op = static_cast<Opcode>(p.opcode);
    if (st_.options.verify_crcs && !after_data_end_ && op != Opcode::kDataEnd) {
      std::uint8_t prefix[kRecordPrefixBytes];
      prefix[0] = p.opcode;
      store_le64(prefix + 1, p.content_length);
      crc_.update(prefix, sizeof(prefix));
      crc_.update(content_);
    }
    if (p.offset == kMagic.size() && op != Opcode::kHeader) {
      issues.emplace_back(ReadErrorKind::kMalformed, p.offset,
                          "expected a Header record (opcode 0x01) after the magic, found " + opcode_name(p.opcode));
    }
    pos_ = p.end();

    try {
      switch (op) {
        case Opcode::kChunk:
          try {
            decode_chunk(st_, p.offset, content_, decompressor_, chunk_);
            next_entry_ = 0;
            ++chunks_read;
            ++chunks_by_compression[compression_label(chunk_.header.compression)];
          } catch (const ReadError& e) {
            issues.push_back(e);  // skip the whole chunk, go on with the next record
          }
          return false;
        case Opcode::kMessage: {
          const MessageHeader h = decode_message_header(content_);
          const ByteSpan data = ByteSpan(content_).subspan(kMessageFixedBytes);
          return resolve_view(st_, h, data, p.offset, view_, reported_, issues);
        }
        case Opcode::kSchema: st_.add_schema(decode_schema(content_)); return false;
        case Opcode::kChannel: st_.add_channel(decode_channel(content_)); return false;
        case Opcode::kDataEnd: {
          const DataEnd d = decode_data_end(content_);
          after_data_end_ = true;
          // Only meaningful while nothing else went wrong: a skipped chunk already explains it.
          if (st_.options.verify_crcs && d.data_section_crc != 0 && issues.empty() && crc_.value() != d.data_section_crc) {
            issues.emplace_back(ReadErrorKind::kCrcMismatch, p.offset,
                                "data section CRC mismatch: DataEnd says " + hex32(d.data_section_crc) + ", bytes [0, " +
                                    std::to_string(p.offset) + ") give " + hex32(crc_.value()));
          }
          return false;
        }
        case Opcode::kFooter: {
          decode_footer(content_);
          done_ = true;
          const std::uint64_t left = size - pos_;
          if (left < kMagic.size()) {
            issues.emplace_back(ReadErrorKind::kTruncated, pos_,
                                "expected the 8-byte trailing MCAP magic, only " + std::to_string(left) + " bytes left");
          } else {
            std::uint8_t m[8];
            st_.file.read_at(pos_, m, sizeof(m));
            if (!std::equal(m, m + 8, kMagic.begin()))
              issues.emplace_back(ReadErrorKind::kBadMagic, pos_, "expected the trailing MCAP magic after the Footer");
          }
          return false;
        }
        default: return false;  // indexes, attachments, metadata, unknown opcodes
      }
    } catch (const DecodeError& e) {
      issues.emplace_back(ReadErrorKind::kMalformed, p.offset, e.what());
      return false;
    }
  }

  ReaderState& st_;
  std::uint64_t pos_ = kMagic.size();
  bool done_ = false;
  bool after_data_end_ = false;
  Crc32 crc_;
  Bytes content_;
  DecodedChunk chunk_;
  std::size_t next_entry_ = 0;
  ChunkDecompressor decompressor_;
  MessageView view_;
  std::set<std::uint16_t> reported_;
};

}  // namespace

std::unique_ptr<MessageCursor::Impl> make_linear_cursor(ReaderState& st) { return std::make_unique<LinearCursor>(st); }

}  // namespace mav::mcap::detail
