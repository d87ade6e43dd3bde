// The fuzz harnesses without libFuzzer (the normal gcc build, MAV_FUZZ off): runs every file of
// the seed corpus through LLVMFuzzerTestOneInput, then N pseudo-random mutations of them (bit
// and byte flips, boundary values, truncations, insertions of bytes and of text tokens,
// duplicated ranges, splices of two seeds). Seeded, so a run is the same on every machine; a
// crash names the mutation index and saves the input, so it can be replayed and kept as a
// regression seed. This is the short run of every harness that ctest does (label unit); the long
// coverage-guided runs are tests/fuzz/run_fuzzers.sh on the libFuzzer build.
//
//   fuzz_<name> [-mutations=N] [-seed=S] [-max_len=BYTES] [-crash_file=PATH] FILE_OR_DIR...
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

using Bytes = std::vector<std::uint8_t>;

// What the signal handler writes out: the input under test. File-scope because a signal handler
// can reach nothing else; set before each call, read only by the handler.
const std::uint8_t* g_current_data = nullptr;
std::size_t g_current_size = 0;
char g_crash_file[4096] = "fuzz-driver-crash";

extern "C" void on_fatal_signal(int sig) {
  const int fd = ::open(g_crash_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    std::size_t done = 0;
    while (done < g_current_size) {
      const ssize_t n = ::write(fd, g_current_data + done, g_current_size - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
    const char msg[] = "\nfuzz driver: the crashing input is saved as ";
    (void)!::write(2, msg, sizeof(msg) - 1);
    (void)!::write(2, g_crash_file, std::strlen(g_crash_file));
    (void)!::write(2, "\n", 1);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void run_one(const Bytes& input) {
  g_current_data = input.data();
  g_current_size = input.size();
  // A copy of exactly the input's length, as libFuzzer passes it: a read one past the end hits
  // the allocation's end (ASan in a sanitized build), not the next byte of a larger buffer.
  std::unique_ptr<std::uint8_t[]> copy(new std::uint8_t[std::max<std::size_t>(input.size(), 1)]);
  if (!input.empty()) std::memcpy(copy.get(), input.data(), input.size());
  LLVMFuzzerTestOneInput(copy.get(), input.size());
}

Bytes read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Text pieces the formats under test give meaning to (YAML, CSV, IDL, the library file): a
/// mutation that inserts one reaches more than one that inserts random bytes.
const std::vector<std::string_view>& tokens() {
  static const std::vector<std::string_view> t = {
      ":", ": ", "- ", "\n", "\r\n", " ", ",", "[", "]", "{", "}", "'", "\"", "#", "&a ", "*a", "!!str ", "? ",
      "|", ">", "~", "null", "true", "no", "0", "-1", "1e308", "1e309", "-1e309", ".nan", ".inf", "-.inf", "nan",
      "inf", "0x7fffffff", "4294967296", "9223372036854775807", "-9223372036854775808", "1.5", "%YAML:1.0\n",
      "struct ", "module ", "sequence<", ">", ";", "<<: *a", "\t", "\\", "..", "/", "\0"};
  return t;
}

class Mutator {
 public:
  Mutator(std::uint64_t seed, std::size_t max_len) : rng_(seed), max_len_(max_len) {}

  Bytes mutate(const std::vector<Bytes>& corpus) {
    Bytes out = corpus.empty() ? Bytes{} : corpus[pick(corpus.size())];
    const std::size_t ops = 1 + pick(4);
    for (std::size_t i = 0; i < ops; ++i) apply(out, corpus);
    if (out.size() > max_len_) out.resize(max_len_);
    return out;
  }

 private:
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  std::uint8_t byte() { return static_cast<std::uint8_t>(rng_()); }

  void apply(Bytes& b, const std::vector<Bytes>& corpus) {
    static constexpr std::uint8_t kBytes[] = {0, 1, 2, 0x7f, 0x80, 0xff, '0', '9', '-', ':', '\n', ' ', 'e', '.'};
    switch (pick(10)) {
      case 0:  // flip a bit
        if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << pick(8));
        break;
      case 1:  // a random byte
        if (!b.empty()) b[pick(b.size())] = byte();
        break;
      case 2:  // a byte that formats care about
        if (!b.empty()) b[pick(b.size())] = kBytes[pick(sizeof(kBytes))];
        break;
      case 3: {  // erase a range
        if (b.empty()) break;
        const std::size_t at = pick(b.size());
        const std::size_t n = 1 + pick(std::min<std::size_t>(b.size() - at, 16));
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
      }
      case 4: {  // insert random bytes
        const std::size_t at = pick(b.size() + 1);
        Bytes ins(1 + pick(8));
        for (auto& x : ins) x = byte();
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), ins.begin(), ins.end());
        break;
      }
      case 5: {  // insert a token
        const std::string_view t = tokens()[pick(tokens().size())];
        const std::size_t at = pick(b.size() + 1);
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), t.begin(), t.end() + (t.empty() ? 1 : 0));
        break;
      }
      case 6: {  // copy a range elsewhere (repeats structure: nested lists, sequence elements)
        if (b.empty()) break;
        const std::size_t from = pick(b.size());
        const std::size_t n = 1 + pick(std::min<std::size_t>(b.size() - from, 64));
        const Bytes piece(b.begin() + static_cast<std::ptrdiff_t>(from),
                          b.begin() + static_cast<std::ptrdiff_t>(from + n));
        const std::size_t at = pick(b.size() + 1);
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), piece.begin(), piece.end());
        break;
      }
      case 7: {  // splice: our head, another seed's tail
        if (corpus.empty()) break;
        const Bytes& other = corpus[pick(corpus.size())];
        const std::size_t keep = pick(b.size() + 1);
        const std::size_t from = pick(other.size() + 1);
        b.resize(keep);
        b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
      case 8:  // truncate
        b.resize(pick(b.size() + 1));
        break;
      case 9: {  // a boundary integer over 4 bytes (lengths and counts of binary formats)
        static constexpr std::uint32_t kInts[] = {0, 1, 0x7fffffffu, 0x80000000u, 0xffffffffu, 0xfffffffeu,
                                                  0x10000u, 0x100u, 0x1000000u};
        if (b.size() < 4) break;
        const std::uint32_t v = kInts[pick(std::size(kInts))];
        std::memcpy(b.data() + pick(b.size() - 3), &v, 4);
        break;
      }
    }
  }

  std::mt19937_64 rng_;
  std::size_t max_len_;
};

bool flag(std::string_view arg, std::string_view name, std::string& value) {
  if (arg.size() <= name.size() + 2 || arg.substr(0, 1) != "-" || arg.substr(1, name.size()) != name ||
      arg[name.size() + 1] != '=')
    return false;
  value = std::string(arg.substr(name.size() + 2));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  std::size_t mutations = 2000, max_len = 1 << 16;
  std::uint64_t seed = 1;
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    std::string v;
    try {
      if (flag(a, "mutations", v)) {
        mutations = std::stoull(v);
      } else if (flag(a, "seed", v)) {
        seed = std::stoull(v);
      } else if (flag(a, "max_len", v)) {
        max_len = std::stoull(v);
      } else if (flag(a, "crash_file", v)) {
        std::snprintf(g_crash_file, sizeof(g_crash_file), "%s", v.c_str());
      } else if (!a.empty() && a[0] == '-') {
        std::fprintf(stderr, "%s: unknown option %s (-mutations=N -seed=S -max_len=BYTES -crash_file=PATH)\n", argv[0],
                     argv[i]);
        return 2;
      } else {
        inputs.emplace_back(a);
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "%s: option %s needs a non-negative integer\n", argv[0], argv[i]);
      return 2;
    }
  }

  // Sorted, so the mutation sequence of a seed does not depend on directory order.
  std::vector<std::filesystem::path> files;
  for (const auto& p : inputs) {
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (std::filesystem::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "%s: no such file or directory: %s\n", argv[0], p.c_str());
      return 2;
    }
  }
  std::sort(files.begin(), files.end());

  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(sig, on_fatal_signal);

  std::vector<Bytes> corpus;
  for (const auto& f : files) {
    corpus.push_back(read_file(f));
    std::fprintf(stderr, "%s: seed %s (%zu bytes)\n", argv[0], f.c_str(), corpus.back().size());
    run_one(corpus.back());
  }
  run_one({});  // the empty input

  Mutator mutator(seed, max_len);
  const bool verbose = std::getenv("MAV_FUZZ_VERBOSE") != nullptr;  // names each mutation before it runs
  for (std::size_t i = 0; i < mutations; ++i) {
    const Bytes input = mutator.mutate(corpus);
    if (verbose) std::fprintf(stderr, "mutation %zu (%zu bytes)\n", i, input.size());
    run_one(input);
  }
  std::printf("%s: %zu seeds, %zu mutations (seed %llu): no crash\n", argv[0], corpus.size(), mutations,
              static_cast<unsigned long long>(seed));
  return 0;
}
