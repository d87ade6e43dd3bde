// Reader::info() and its text form (what `ros2 bag info` prints).
#include <cstdio>
#include <sstream>

#include "reader_state.hpp"

namespace mav::mcap {

namespace {

std::string format_bytes(std::uint64_t n) {
  char buf[64];
  if (n < 1024) {
    std::snprintf(buf, sizeof(buf), "%llu B", static_cast<unsigned long long>(n));
  } else if (n < (1ull << 20)) {
    std::snprintf(buf, sizeof(buf), "%.1f KiB", n / 1024.0);
  } else if (n < (1ull << 30)) {
    std::snprintf(buf, sizeof(buf), "%.1f MiB", n / 1048576.0);
  } else {
    std::snprintf(buf, sizeof(buf), "%.2f GiB", n / 1073741824.0);
  }
  return buf;
}

std::string format_seconds(std::uint64_t ns) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%llu.%09llus", static_cast<unsigned long long>(ns / 1000000000ull),
                static_cast<unsigned long long>(ns % 1000000000ull));
  return buf;
}

}  // namespace

FileInfo Reader::info() const {
  const ReaderState& st = *state_;
  FileInfo fi;
  fi.path = st.file.path();
  fi.file_size_bytes = st.file.size();
  fi.profile = st.header.profile;
  fi.library = st.header.library;
  fi.issues = st.open_issues;
  std::map<std::uint16_t, std::uint64_t> counts;

  if (st.has_summary && st.statistics) {
    const Statistics& s = *st.statistics;
    fi.from_summary = true;
    fi.message_count = s.message_count;
    fi.start_time_ns = s.message_start_time_ns;
    fi.end_time_ns = s.message_end_time_ns;
    counts = s.channel_message_counts;
    fi.chunk_count = st.chunk_indexes.empty() ? s.chunk_count : st.chunk_indexes.size();
    for (const auto& ci : st.chunk_indexes) ++fi.chunks_by_compression[detail::compression_label(ci.compression)];
  } else {
    // No statistics to trust: count what a linear scan delivers (complete chunks only).
    MessageCursor c = messages(ReadOrder::kFile);
    bool first = true;
    while (const MessageView* m = c.next()) {
      ++fi.message_count;
      ++counts[m->channel->id];
      if (first || m->log_time_ns < fi.start_time_ns) fi.start_time_ns = m->log_time_ns;
      if (first || m->log_time_ns > fi.end_time_ns) fi.end_time_ns = m->log_time_ns;
      first = false;
    }
    fi.chunk_count = c.chunks_read();
    fi.chunks_by_compression = c.chunks_by_compression();
    fi.issues.insert(fi.issues.end(), c.issues().begin(), c.issues().end());
  }
  fi.duration_ns = fi.end_time_ns >= fi.start_time_ns ? fi.end_time_ns - fi.start_time_ns : 0;

  for (const auto& [id, ch] : st.channels) {
    ChannelInfo ci;
    ci.id = id;
    ci.topic = ch.topic;
    ci.message_encoding = ch.message_encoding;
    if (const auto s = st.schemas.find(ch.schema_id); ch.schema_id != 0 && s != st.schemas.end()) {
      ci.schema_name = s->second.name;
      ci.schema_encoding = s->second.encoding;
    }
    if (const auto n = counts.find(id); n != counts.end()) ci.message_count = n->second;
    fi.channels.push_back(std::move(ci));
  }
  return fi;
}

std::string format_info(const FileInfo& fi) {
  std::ostringstream o;
  o << "Files:             " << fi.path << "\n";
  o << "Bag size:          " << format_bytes(fi.file_size_bytes) << "\n";
  o << "Storage id:        mcap (" << (fi.profile.empty() ? "no profile" : fi.profile) << ", written by "
    << (fi.library.empty() ? "?" : fi.library) << ")\n";
  o << "Duration:          " << format_seconds(fi.duration_ns) << "\n";
  o << "Start:             " << format_seconds(fi.start_time_ns) << " (" << fi.start_time_ns << " ns)\n";
  o << "End:               " << format_seconds(fi.end_time_ns) << " (" << fi.end_time_ns << " ns)\n";
  o << "Messages:          " << fi.message_count << (fi.from_summary ? "" : " (counted by a linear scan)") << "\n";
  o << "Chunks:            " << fi.chunk_count;
  if (!fi.chunks_by_compression.empty()) {
    o << " (";
    bool first = true;
    for (const auto& [name, n] : fi.chunks_by_compression) {
      o << (first ? "" : ", ") << name << ": " << n;
      first = false;
    }
    o << ")";
  }
  o << "\n";
  o << "Topic information: ";
  bool first = true;
  for (const auto& c : fi.channels) {
    if (!first) o << "                   ";
    first = false;
    o << "Topic: " << c.topic << " | Type: " << (c.schema_name.empty() ? "(no schema)" : c.schema_name)
      << " | Count: " << c.message_count << " | Serialization Format: " << c.message_encoding << "\n";
  }
  if (fi.channels.empty()) o << "(none)\n";
  for (const auto& e : fi.issues) o << "Problem:           " << e.what() << "\n";
  return o.str();
}

}  // namespace mav::mcap
