#include "mav_mcap/writer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "mav_mcap/compression.hpp"
#include "mav_mcap/crc32.hpp"
#include "mav_mcap/record_encoding.hpp"
#include "posix_file.hpp"

namespace mav::mcap {

namespace {

struct SchemaSlot {
  Schema schema;
  bool written = false;  // already in the data section
};

struct ChannelSlot {
  Channel channel;
  bool written = false;
  std::uint64_t message_count = 0;
  std::vector<MessageIndexEntry> index;  // this chunk's entries; capacity kept across chunks
};

}  // namespace

struct Writer::Impl {
  explicit Impl(WriterOptions o)
      : options(std::move(o)),
        compression((options.validate(), parse_compression_option(options.compression))),
        compressor(compression, options.zstd_level) {}

  WriterOptions options;
  Compression compression;
  ChunkCompressor compressor;
  detail::OutputFile file;
  bool failed = false;  // a write failed; the file ends at the last complete record
  std::string failure;

  std::uint64_t offset = 0;  // bytes written so far = offset of the next record
  Crc32 data_crc;
  WriterStats stats;

  std::vector<SchemaSlot> schemas;    // id = index + 1
  std::vector<ChannelSlot> channels;  // id = index + 1
  std::vector<ChunkIndex> chunk_indexes;
  bool any_message = false;
  std::uint64_t start_time_ns = 0, end_time_ns = 0;

  // The open chunk.
  Bytes chunk;
  Bytes compressed;
  Bytes out;  // small records on their way to the file
  std::vector<std::uint16_t> chunk_channels;  // channels with index entries in this chunk
  std::uint64_t chunk_start_ns = 0, chunk_end_ns = 0;
  bool chunk_has_messages = false;

  void require_open(const char* op) const {
    if (!file.is_open()) throw std::logic_error(std::string("mcap::Writer::") + op + ": no file is open");
    if (failed)
      throw std::runtime_error(std::string("mcap::Writer::") + op + ": '" + file.path() +
                               "' is unusable after an earlier failure (" + failure + ")");
  }

  // Every byte of the file goes through here: offset and data-section CRC stay exact.
  void emit(const std::uint8_t* data, std::size_t size, const char* what, bool in_data_section) {
    try {
      file.write_all(data, size, what);
    } catch (const std::exception& e) {
      failed = true;
      failure = e.what();
      throw;
    }
    if (in_data_section && options.data_section_crc) data_crc.update(data, size);
    offset += size;
    stats.file_bytes = offset;
  }

  void emit_out(const char* what, bool in_data_section) {
    emit(out.data(), out.size(), what, in_data_section);
    out.clear();
  }

  void finish_chunk() {
    if (chunk.empty()) return;
    ChunkHeader h;
    h.message_start_time_ns = chunk_has_messages ? chunk_start_ns : 0;
    h.message_end_time_ns = chunk_has_messages ? chunk_end_ns : 0;
    h.uncompressed_size = chunk.size();
    h.uncompressed_crc = options.chunk_crc ? crc32(chunk) : 0;
    h.compression = std::string(chunk_compression_name(compression));

    const Bytes* payload = &chunk;
    if (compression != Compression::kNone) {
      compressor.compress(chunk, compressed);
      payload = &compressed;
    }
    h.records_size = payload->size();

    ChunkIndex ci;
    ci.message_start_time_ns = h.message_start_time_ns;
    ci.message_end_time_ns = h.message_end_time_ns;
    ci.chunk_start_offset = offset;
    ci.compression = h.compression;
    ci.compressed_size = h.records_size;
    ci.uncompressed_size = h.uncompressed_size;

    out.clear();
    append_chunk_prefix(out, h);
    ci.chunk_length = out.size() + payload->size();
    emit_out("Chunk header", true);
    emit(payload->data(), payload->size(), "Chunk records", true);

    // One Message Index per channel with messages in the chunk, in channel-id order.
    std::sort(chunk_channels.begin(), chunk_channels.end());
    std::uint64_t at = offset;
    for (const std::uint16_t id : chunk_channels) {
      ChannelSlot& slot = channels[id - 1u];
      ci.message_index_offsets[id] = at;
      at += append_message_index(out, id, slot.index);
      slot.index.clear();
    }
    ci.message_index_length = out.size();
    if (!out.empty()) emit_out("MessageIndex records", true);

    chunk_indexes.push_back(std::move(ci));
    ++stats.chunk_count;
    chunk.clear();
    chunk_channels.clear();
    chunk_has_messages = false;
  }

  // Schema and Channel records go into the chunk right before the channel's first message.
  void ensure_channel_written(ChannelSlot& slot) {
    if (slot.written) return;
    const std::uint16_t sid = slot.channel.schema_id;
    if (sid != 0 && !schemas[sid - 1u].written) {
      stats.uncompressed_bytes += append_schema(chunk, schemas[sid - 1u].schema);
      schemas[sid - 1u].written = true;
    }
    stats.uncompressed_bytes += append_channel(chunk, slot.channel);
    slot.written = true;
  }

  void write_summary_and_footer() {
    // DataEnd closes the data section; its CRC covers [0, DataEnd).
    out.clear();
    append_data_end(out, DataEnd{options.data_section_crc ? data_crc.value() : 0u});
    emit_out("DataEnd", false);

    const std::uint64_t summary_start = offset;
    std::vector<SummaryOffset> groups;
    auto group = [&](Opcode op, std::size_t begin) {
      if (out.size() > begin) groups.push_back({static_cast<std::uint8_t>(op), summary_start + begin, out.size() - begin});
    };
    std::size_t begin = out.size();
    for (const auto& s : schemas) append_schema(out, s.schema);
    group(Opcode::kSchema, begin);
    begin = out.size();
    for (const auto& c : channels) append_channel(out, c.channel);
    group(Opcode::kChannel, begin);

    Statistics st;
    st.message_count = stats.message_count;
    st.schema_count = static_cast<std::uint16_t>(schemas.size());
    st.channel_count = static_cast<std::uint32_t>(channels.size());
    st.chunk_count = static_cast<std::uint32_t>(chunk_indexes.size());
    st.message_start_time_ns = any_message ? start_time_ns : 0;
    st.message_end_time_ns = any_message ? end_time_ns : 0;
    for (const auto& c : channels) st.channel_message_counts[c.channel.id] = c.message_count;
    begin = out.size();
    append_statistics(out, st);
    group(Opcode::kStatistics, begin);
    begin = out.size();
    for (const auto& ci : chunk_indexes) append_chunk_index(out, ci);
    group(Opcode::kChunkIndex, begin);

    const std::uint64_t summary_offset_start = summary_start + out.size();
    for (const auto& g : groups) append_summary_offset(out, g);

    // Footer: summary_crc covers the summary, the summary offsets and the footer's own fields
    // before the CRC (spec "Footer").
    Footer f;
    f.summary_start = summary_start;
    f.summary_offset_start = summary_offset_start;
    append_footer(out, f);
    const std::uint32_t crc = crc32(out.data(), out.size() - 4);
    store_le32(out.data() + out.size() - 4, crc);
    RecordBuilder(out).raw(kMagic.data(), kMagic.size());
    emit_out("summary and Footer", false);
  }

  void reset_for_new_file() {
    failed = false;
    failure.clear();
    offset = 0;
    data_crc.reset();
    stats = {};
    schemas.clear();
    channels.clear();
    chunk_indexes.clear();
    any_message = false;
    start_time_ns = end_time_ns = 0;
    chunk.clear();
    chunk_channels.clear();
    chunk_has_messages = false;
    if (chunk.capacity() < options.chunk_size_bytes + 64 * 1024)
      chunk.reserve(std::min<std::uint64_t>(options.chunk_size_bytes + 64 * 1024, 64ull << 20));
  }
};

Writer::Writer(WriterOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Writer::~Writer() {
  if (!impl_ || !impl_->file.is_open()) return;
  try {
    close();
  } catch (...) {
    impl_->file.close_quietly();  // a destructor must not throw; close() reports errors
  }
}

void Writer::open(const std::string& path) {
  Impl& w = *impl_;
  if (w.file.is_open()) throw std::logic_error("mcap::Writer::open('" + path + "'): '" + w.file.path() + "' is still open");
  w.reset_for_new_file();
  w.file.open(path);
  w.out.clear();
  RecordBuilder(w.out).raw(kMagic.data(), kMagic.size());
  append_header(w.out, Header{w.options.profile, w.options.library});
  try {
    w.emit_out("magic and Header", true);
  } catch (...) {
    w.file.close_quietly();  // nothing usable was written: not open
    throw;
  }
}

bool Writer::is_open() const { return impl_->file.is_open(); }

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::span<const std::uint8_t> data) {
  Impl& w = *impl_;
  w.require_open("add_schema");
  if (w.schemas.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("mcap::Writer::add_schema: more than 65535 schemas");
  SchemaSlot slot;
  slot.schema.id = static_cast<std::uint16_t>(w.schemas.size() + 1);
  slot.schema.name = std::string(name);
  slot.schema.encoding = std::string(encoding);
  slot.schema.data.assign(data.begin(), data.end());
  w.schemas.push_back(std::move(slot));
  return w.schemas.back().schema.id;
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view text) {
  return add_schema(name, encoding,
                    std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  Impl& w = *impl_;
  w.require_open("add_channel");
  if (schema_id > w.schemas.size())
    throw std::invalid_argument("mcap::Writer::add_channel('" + std::string(topic) + "'): schema id " +
                                std::to_string(schema_id) + " was not returned by add_schema (have " +
                                std::to_string(w.schemas.size()) + " schemas; 0 means none)");
  if (w.channels.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("mcap::Writer::add_channel: more than 65535 channels");
  ChannelSlot slot;
  slot.channel.id = static_cast<std::uint16_t>(w.channels.size() + 1);
  slot.channel.schema_id = schema_id;
  slot.channel.topic = std::string(topic);
  slot.channel.message_encoding = std::string(message_encoding);
  slot.channel.metadata = metadata;
  w.channels.push_back(std::move(slot));
  return w.channels.back().channel.id;
}

void Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                           std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  Impl& w = *impl_;
  w.require_open("write_message");
  if (channel_id == 0 || channel_id > w.channels.size())
    throw std::invalid_argument("mcap::Writer::write_message: channel id " + std::to_string(channel_id) +
                                " was not returned by add_channel (have " + std::to_string(w.channels.size()) +
                                " channels)");
  ChannelSlot& slot = w.channels[channel_id - 1u];
  w.ensure_channel_written(slot);

  const std::uint64_t record_offset = w.chunk.size();
  w.stats.uncompressed_bytes +=
      append_message(w.chunk, MessageHeader{channel_id, sequence, log_time_ns, publish_time_ns}, data.data(), data.size());
  if (slot.index.empty()) w.chunk_channels.push_back(channel_id);
  slot.index.push_back({log_time_ns, record_offset});
  ++slot.message_count;
  ++w.stats.message_count;

  if (!w.chunk_has_messages) {
    w.chunk_start_ns = w.chunk_end_ns = log_time_ns;
    w.chunk_has_messages = true;
  } else {
    w.chunk_start_ns = std::min(w.chunk_start_ns, log_time_ns);
    w.chunk_end_ns = std::max(w.chunk_end_ns, log_time_ns);
  }
  if (!w.any_message) {
    w.start_time_ns = w.end_time_ns = log_time_ns;
    w.any_message = true;
  } else {
    w.start_time_ns = std::min(w.start_time_ns, log_time_ns);
    w.end_time_ns = std::max(w.end_time_ns, log_time_ns);
  }
  if (w.chunk.size() >= w.options.chunk_size_bytes) w.finish_chunk();
}

void Writer::flush_chunk() {
  impl_->require_open("flush_chunk");
  impl_->finish_chunk();
}

void Writer::close() {
  Impl& w = *impl_;
  if (!w.file.is_open()) return;
  if (w.failed) {
    w.file.close_quietly();
    throw std::runtime_error("mcap::Writer::close: '" + w.file.path() + "' was left at its last complete chunk after: " +
                             w.failure);
  }
  try {
    w.finish_chunk();
    w.write_summary_and_footer();
  } catch (...) {
    w.file.close_quietly();
    throw;
  }
  w.file.close();
}

const WriterStats& Writer::stats() const { return impl_->stats; }
const WriterOptions& Writer::options() const { return impl_->options; }
const std::string& Writer::path() const { return impl_->file.path(); }

}  // namespace mav::mcap
