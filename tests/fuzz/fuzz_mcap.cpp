// Harness: the MCAP reader (mav_mcap) on a fuzzed file, as `mav bag info` and `mav replay` read
// one. The first byte sets the reader options (bit 0: verify CRCs); the rest is the file. open()
// may throw ReadError (not an MCAP file) and nothing else; after it, every cursor delivers
// messages until it ends and reports damage as issues, never by throwing. A record limit of
// 1 MiB (instead of the default 1 GiB) keeps a damaged length field from costing a large
// allocation per input; the check that enforces the limit is the same.
#include <string>

#include "fuzz_support.hpp"
#include "mav_mcap/reader.hpp"

namespace {

void drain(const mav::mcap::Reader& reader, mav::mcap::ReadOrder order) {
  mav::mcap::MessageCursor cursor = reader.messages(order);
  std::uint64_t bytes = 0;
  while (const mav::mcap::MessageView* m = cursor.next()) {
    if (m->channel == nullptr) mav::fuzz::finding("message without a channel");
    bytes += m->data.size();
    if (!m->data.empty()) bytes += m->data.front() + m->data.back();  // touch the bytes the view points at
  }
  (void)cursor.issues();
  (void)cursor.chunks_read();
  (void)bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mav::fuzz::Input in{data, size};
  const std::uint8_t selector = in.take_byte();
  mav::mcap::ReaderOptions options;
  options.verify_crcs = (selector & 1) != 0;
  options.max_record_bytes = 1u << 20;
  mav::mcap::Reader reader(options);
  try {
    reader.open(mav::fuzz::write_scratch_file("fuzz.mcap", in.data, in.size));
  } catch (const mav::mcap::ReadError&) {
    return 0;
  }
  (void)reader.has_summary();
  (void)reader.channels();
  drain(reader, mav::mcap::ReadOrder::kFile);
  drain(reader, mav::mcap::ReadOrder::kLogTime);
  (void)mav::mcap::format_info(reader.info());
  (void)reader.read_all([](const mav::mcap::MessageView&) {}, mav::mcap::ReadOrder::kLogTime);
  return 0;
}
