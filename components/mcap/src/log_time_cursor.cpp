// Log-time order across chunks: a k-way merge. Chunks are taken in order of their earliest
// log_time; a chunk is decoded only when its start time is not later than the next message
// due, so only chunks that overlap in time are in memory at once (one or two for a recording).
#include <algorithm>
#include <numeric>
#include <queue>
#include <set>

#include "reader_state.hpp"

namespace mav::mcap::detail {

namespace {

struct ChunkRef {
  std::uint64_t offset = 0;
  std::uint64_t start_ns = 0;
  bool loose = false;  // a Message record outside chunks (other writers)
};

struct OpenChunk {
  DecodedChunk chunk;
  std::vector<std::uint32_t> order;  // message entries sorted by log_time (stable)
  std::size_t pos = 0;
  std::size_t ref = 0;
  std::uint64_t time() const { return chunk.messages[order[pos]].header.log_time_ns; }
};

struct LaterFirst {
  bool operator()(const OpenChunk* a, const OpenChunk* b) const {
    // Ties go to the chunk stored first, so the order equals a stable sort of the file order.
    if (a->time() != b->time()) return a->time() > b->time();
    return a->chunk.file_offset > b->chunk.file_offset;
  }
};

class LogTimeCursor final : public MessageCursor::Impl {
 public:
  explicit LogTimeCursor(ReaderState& st) : st_(st) {}

  const MessageView* next() override {
    if (!prepared_) prepare();
    while (true) {
      if (retired_) {
        recycle(retired_);
        retired_ = nullptr;
      }
      while (next_ref_ < refs_.size() && (heap_.empty() || refs_[next_ref_].start_ns <= heap_.top()->time()))
        load(next_ref_++);
      if (heap_.empty()) return nullptr;
      OpenChunk* o = heap_.top();
      heap_.pop();
      const auto& e = o->chunk.messages[o->order[o->pos++]];
      const ByteSpan data = ByteSpan(o->chunk.records).subspan(e.data_offset, e.data_size);
      const bool ok = resolve_view(st_, e.header, data, o->chunk.file_offset, view_, reported_, issues);
      if (o->pos < o->order.size())
        heap_.push(o);
      else
        retired_ = o;  // its buffer backs view_ until the next call
      if (ok) return &view_;
    }
  }

 private:
  void prepare() {
    prepared_ = true;
    const bool use_index = st_.has_summary && (!st_.chunk_indexes.empty() ||
                                               (st_.statistics && st_.statistics->message_count == 0));
    if (use_index) {
      for (const auto& ci : st_.chunk_indexes) refs_.push_back({ci.chunk_start_offset, ci.message_start_time_ns, false});
    } else {
      prescan();
    }
    std::stable_sort(refs_.begin(), refs_.end(), [](const ChunkRef& a, const ChunkRef& b) {
      return a.start_ns != b.start_ns ? a.start_ns < b.start_ns : a.offset < b.offset;
    });
  }

  // Without a summary: walk the record prefixes, reading only each chunk's start time (and the
  // Schema/Channel records outside chunks). Stops at the first damage, like the linear scan.
  void prescan() {
    const std::uint64_t size = st_.file.size();
    std::uint64_t pos = kMagic.size();
    bool after_data_end = false;
    while (true) {
      if (pos >= size) {
        issues.emplace_back(ReadErrorKind::kTruncated, pos,
                            "the file ends after " + std::to_string(size) +
                                " bytes without DataEnd/Footer records (a recording cut short?)");
        return;
      }
      RecordPrefix p;
      try {
        p = read_record_prefix(st_, pos);
      } catch (const ReadError& e) {
        issues.push_back(e);
        return;
      }
      const auto op = static_cast<Opcode>(p.opcode);
      try {
        if (after_data_end) {
          // summary records: nothing to collect
        } else if (op == Opcode::kChunk || op == Opcode::kMessage) {
          const std::size_t need = op == Opcode::kChunk ? 8 : static_cast<std::size_t>(kMessageFixedBytes);
          if (p.content_length < need)
            throw DecodeError(opcode_name(p.opcode) + " record of " + std::to_string(p.content_length) +
                              " bytes is too short for its time field");
          std::uint8_t b[kMessageFixedBytes];
          st_.file.read_at(p.offset + kRecordPrefixBytes, b, need);
          const std::uint64_t t = op == Opcode::kChunk ? load_le64(b) : load_le64(b + 6);
          refs_.push_back({p.offset, t, op == Opcode::kMessage});
        } else if (op == Opcode::kSchema || op == Opcode::kChannel) {
          content_.resize(static_cast<std::size_t>(p.content_length));
          if (!content_.empty()) st_.file.read_at(p.offset + kRecordPrefixBytes, content_.data(), content_.size());
          if (op == Opcode::kSchema)
            st_.add_schema(decode_schema(content_));
          else
            st_.add_channel(decode_channel(content_));
        } else if (op == Opcode::kFooter) {
          return;
        } else if (op == Opcode::kDataEnd) {
          after_data_end = true;  // go on to the Footer: a cut summary is reported too
        }
      } catch (const DecodeError& e) {
        issues.emplace_back(ReadErrorKind::kMalformed, p.offset, e.what());
      }
      pos = p.end();
    }
  }

  void load(std::size_t ref_index) {
    const ChunkRef& r = refs_[ref_index];
    OpenChunk* o = take();
    o->ref = ref_index;
    o->pos = 0;
    try {
      const RecordPrefix p = read_record_prefix(st_, r.offset);
      const Opcode want = r.loose ? Opcode::kMessage : Opcode::kChunk;
      if (p.opcode != static_cast<std::uint8_t>(want))
        throw ReadError(ReadErrorKind::kMalformed, r.offset,
                        "expected a " + opcode_name(static_cast<std::uint8_t>(want)) + " record (from the index), found " +
                            opcode_name(p.opcode));
      content_.resize(static_cast<std::size_t>(p.content_length));
      if (!content_.empty()) st_.file.read_at(p.offset + kRecordPrefixBytes, content_.data(), content_.size());
      if (r.loose) {
        o->chunk.clear();
        o->chunk.file_offset = r.offset;
        DecodedChunk::Entry e;
        try {
          e.header = decode_message_header(content_);
        } catch (const DecodeError& d) {
          throw ReadError(ReadErrorKind::kMalformed, r.offset, d.what());
        }
        o->chunk.records.assign(content_.begin(), content_.end());
        e.data_offset = kMessageFixedBytes;
        e.data_size = content_.size() - kMessageFixedBytes;
        o->chunk.messages.push_back(e);
      } else {
        decode_chunk(st_, r.offset, content_, decompressor_, o->chunk);
        ++chunks_read;
        ++chunks_by_compression[compression_label(o->chunk.header.compression)];
      }
    } catch (const ReadError& e) {
      issues.push_back(e);
      recycle(o);
      return;
    }
    if (o->chunk.messages.empty()) {
      recycle(o);
      return;
    }
    const auto& msgs = o->chunk.messages;
    o->order.resize(msgs.size());
    std::iota(o->order.begin(), o->order.end(), 0u);
    std::stable_sort(o->order.begin(), o->order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return msgs[a].header.log_time_ns < msgs[b].header.log_time_ns;
    });
    heap_.push(o);
  }

  // Decoded-chunk buffers are pooled: their capacity is reused by the next chunk.
  OpenChunk* take() {
    if (!pool_.empty()) {
      OpenChunk* o = pool_.back();
      pool_.pop_back();
      return o;
    }
    owned_.push_back(std::make_unique<OpenChunk>());
    return owned_.back().get();
  }
  void recycle(OpenChunk* o) {
    o->chunk.clear();
    o->order.clear();
    pool_.push_back(o);
  }

  ReaderState& st_;
  bool prepared_ = false;
  std::vector<ChunkRef> refs_;
  std::size_t next_ref_ = 0;
  std::vector<std::unique_ptr<OpenChunk>> owned_;
  std::vector<OpenChunk*> pool_;
  std::priority_queue<OpenChunk*, std::vector<OpenChunk*>, LaterFirst> heap_;
  OpenChunk* retired_ = nullptr;
  ChunkDecompressor decompressor_;
  Bytes content_;
  MessageView view_;
  std::set<std::uint16_t> reported_;
};

}  // namespace

std::unique_ptr<MessageCursor::Impl> make_log_time_cursor(ReaderState& st) { return std::make_unique<LogTimeCursor>(st); }

}  // namespace mav::mcap::detail
