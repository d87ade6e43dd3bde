#include "mav_planner/library_io.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "mav_files/atomic_file.hpp"

namespace mav::planner {

namespace {

constexpr std::string_view kMagic = "mav_planner_library";
constexpr std::array<const char*, 8> kOptionKeys = {"speed_mps", "max_bank_rad", "max_yaw_rate_radps", "segments",
                                                    "choices",   "length_m",     "spacing_m",          "budget"};
/// How far a stored sample may be from its recomputation (m or rad): only rounding of the
/// shortest round-trip form, which is exact, so anything above this is an edited file.
constexpr double kSampleTolerance = 1e-9;

void append_number(std::string& out, double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

void append_int(std::string& out, long long v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

std::string hex64(std::uint64_t v) {
  std::array<char, 17> buf{};
  std::snprintf(buf.data(), buf.size(), "%016llx", static_cast<unsigned long long>(v));
  return std::string(buf.data(), 16);
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i <= line.size()) {
    const std::size_t j = line.find(' ', i);
    const std::size_t end = j == std::string_view::npos ? line.size() : j;
    words.push_back(line.substr(i, end - i));
    if (j == std::string_view::npos) break;
    i = j + 1;
  }
  return words;
}

/// Sequential reader over the lines before the checksum line, with messages naming the line.
class Parser {
 public:
  Parser(std::string_view body, const std::string& name) : name_(name) {
    std::size_t i = 0;
    while (i < body.size()) {
      const std::size_t j = body.find('\n', i);
      if (j == std::string_view::npos) {  // body always ends with '\n' (the checksum line follows)
        lines_.push_back(body.substr(i));
        break;
      }
      lines_.push_back(body.substr(i, j - i));
      i = j + 1;
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw LibraryError(name_, "line " + std::to_string(line_no()) + ": " + what);
  }
  std::size_t line_no() const { return next_ == 0 ? 1 : next_; }  // 1-based number of the last line taken
  bool at_end() const { return next_ >= lines_.size(); }
  /// First word of the next line ("" at the end).
  std::string_view peek_tag() const {
    if (at_end()) return {};
    const std::string_view l = lines_[next_];
    return l.substr(0, l.find(' '));
  }
  std::size_t lines() const { return lines_.size(); }
  void skip_comments() {
    while (!at_end() && !lines_[next_].empty() && lines_[next_][0] == '#') ++next_;
  }

  /// The next line's words; the first must be `tag`. `what` says what was expected, for messages.
  std::vector<std::string_view> take(std::string_view tag, const std::string& what) {
    if (at_end()) {
      throw LibraryError(name_, "wrong count or truncated: expected " + what + " after line " +
                                    std::to_string(lines_.size()) + ", found the checksum line");
    }
    ++next_;
    std::vector<std::string_view> w = split_words(lines_[next_ - 1]);
    if (w.empty() || w[0] != tag) {
      fail("expected " + what + ", found '" + std::string(lines_[next_ - 1].substr(0, 60)) + "'");
    }
    return w;
  }

  void expect_words(const std::vector<std::string_view>& w, std::size_t n, const std::string& what) const {
    if (w.size() != n) {
      fail("'" + what + "' record has " + std::to_string(w.size()) + " fields, expected " + std::to_string(n));
    }
  }

  double number(std::string_view word, const std::string& field) const {
    double v = 0.0;
    const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
    if (r.ec != std::errc() || r.ptr != word.data() + word.size()) {
      fail(field + ": malformed number '" + std::string(word) + "'");
    }
    if (!std::isfinite(v)) fail(field + " is not finite (" + std::string(word) + ")");
    return v;
  }

  long long integer(std::string_view word, const std::string& field) const {
    long long v = 0;
    const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
    if (r.ec != std::errc() || r.ptr != word.data() + word.size()) {
      fail(field + ": malformed integer '" + std::string(word) + "'");
    }
    return v;
  }

 private:
  const std::string& name_;
  std::vector<std::string_view> lines_;
  std::size_t next_ = 0;
};

}  // namespace

LibraryError::LibraryError(std::string file, const std::string& message)
    : std::runtime_error(file + ": " + message), file_(std::move(file)) {}

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string library_to_text(const TrajectoryLibrary& lib) {
  const LibraryOptions& o = lib.options;
  std::string t;
  t.reserve(64 + lib.trajectories.size() * (o.samples_per_trajectory() + 1) * 80);
  t += "# mav planner trajectory library (seed Sec. V-A): format in components/planner/include/mav_planner/library_io.hpp\n";
  t += "format ";
  t += kMagic;
  t += ' ';
  append_int(t, kLibraryFormatVersion);
  t += '\n';
  const std::array<double, 8> values = {o.speed_mps, o.max_bank_rad, o.max_yaw_rate_radps, double(o.segments),
                                        double(o.choices), o.length_m, o.spacing_m, double(o.budget)};
  for (std::size_t i = 0; i < kOptionKeys.size(); ++i) {
    t += "option ";
    t += kOptionKeys[i];
    t += ' ';
    append_number(t, values[i]);
    t += '\n';
  }
  t += "kappa_max_per_m ";
  append_number(t, lib.kappa_max_per_m);
  t += "\nmother_size ";
  append_int(t, lib.mother_size);
  t += "\ntrajectories ";
  append_int(t, static_cast<long long>(lib.trajectories.size()));
  t += "\nsamples_per_trajectory ";
  append_int(t, lib.trajectories.empty() ? 0 : static_cast<long long>(lib.trajectories[0].samples.size()));
  t += '\n';
  for (std::size_t k = 0; k < lib.trajectories.size(); ++k) {
    const LibraryTrajectory& tr = lib.trajectories[k];
    t += "trajectory ";
    append_int(t, static_cast<long long>(k));
    t += " mother ";
    append_int(t, tr.mother_index);
    t += " steps";
    for (int s : tr.curvature_steps) {
      t += ' ';
      append_int(t, s);
    }
    t += '\n';
    for (const TrajectorySample& s : tr.samples) {
      t += "sample ";
      append_number(t, s.s_m);
      t += ' ';
      append_number(t, s.x_m);
      t += ' ';
      append_number(t, s.y_m);
      t += ' ';
      append_number(t, s.yaw_rad);
      t += '\n';
    }
  }
  t += "checksum fnv1a64 " + hex64(fnv1a64(t)) + "\n";
  return t;
}

TrajectoryLibrary library_from_text(const std::string& text, const std::string& name) {
  if (text.empty()) throw LibraryError(name, "file is empty");

  // The checksum line is the last line; without it the file was cut short.
  const std::string_view all(text);
  std::size_t check_pos = std::string_view::npos;
  if (all.starts_with("checksum ")) check_pos = 0;
  const std::size_t nl = all.rfind("\nchecksum ");
  if (nl != std::string_view::npos) check_pos = nl + 1;
  if (check_pos == std::string_view::npos) {
    const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    throw LibraryError(name, "truncated: no 'checksum' line at the end (file ends after " + std::to_string(lines) +
                                 " complete lines, " + std::to_string(text.size()) + " bytes)");
  }
  const std::string_view body = all.substr(0, check_pos);
  std::string_view check_line = all.substr(check_pos);
  if (!check_line.ends_with('\n')) throw LibraryError(name, "truncated: the checksum line has no line end");
  check_line.remove_suffix(1);
  if (check_line.find('\n') != std::string_view::npos) {
    throw LibraryError(name, "unexpected content after the checksum line");
  }

  Parser p(body, name);
  p.skip_comments();
  if (p.at_end()) throw LibraryError(name, "no 'format' line: not a mav_planner library file");
  {
    const auto w = p.take("format", "'format " + std::string(kMagic) + " <version>'");
    p.expect_words(w, 3, "format");
    if (w[1] != kMagic) p.fail("not a mav_planner library file (format '" + std::string(w[1]) + "')");
    const long long version = p.integer(w[2], "format version");
    if (version != kLibraryFormatVersion) {
      p.fail("unsupported format version " + std::to_string(version) + " (this build reads version " +
             std::to_string(kLibraryFormatVersion) + ")");
    }
  }

  TrajectoryLibrary lib;
  std::array<double, 8> values{};
  for (std::size_t i = 0; i < kOptionKeys.size(); ++i) {
    const auto w = p.take("option", "'option " + std::string(kOptionKeys[i]) + " <value>'");
    p.expect_words(w, 3, "option");
    if (w[1] != kOptionKeys[i]) {
      p.fail("expected option '" + std::string(kOptionKeys[i]) + "', found '" + std::string(w[1]) + "'");
    }
    values[i] = p.number(w[2], std::string("option ") + kOptionKeys[i]);
  }
  auto as_int = [&](std::size_t i) {
    const double v = values[i];
    if (v != std::round(v) || std::abs(v) > 1e9) {
      p.fail(std::string("option ") + kOptionKeys[i] + " must be an integer, got " + config::format_number(v));
    }
    return static_cast<int>(v);
  };
  LibraryOptions& o = lib.options;
  o.speed_mps = values[0];
  o.max_bank_rad = values[1];
  o.max_yaw_rate_radps = values[2];
  o.segments = as_int(3);
  o.choices = as_int(4);
  o.length_m = values[5];
  o.spacing_m = values[6];
  o.budget = as_int(7);
  try {
    o.validate();
  } catch (const config::ConfigError& e) {
    p.fail(std::string("the options are invalid: ") + e.what());
  }

  {
    const auto w = p.take("kappa_max_per_m", "'kappa_max_per_m <value>'");
    p.expect_words(w, 2, "kappa_max_per_m");
    lib.kappa_max_per_m = p.number(w[1], "kappa_max_per_m");
    const double expect = o.kappa_max_per_m();
    if (std::abs(lib.kappa_max_per_m - expect) > 1e-12 * std::max(1.0, expect)) {
      p.fail("kappa_max_per_m " + config::format_number(lib.kappa_max_per_m) + " does not follow from the options (" +
             config::format_number(expect) + ")");
    }
  }
  auto count_record = [&](const char* tag, long long expect) {
    const auto w = p.take(tag, std::string("'") + tag + " <n>'");
    p.expect_words(w, 2, tag);
    const long long v = p.integer(w[1], tag);
    if (v != expect) {
      p.fail(std::string("wrong count: ") + tag + " " + std::to_string(v) + ", the options give " + std::to_string(expect));
    }
    return v;
  };
  lib.mother_size = static_cast<int>(count_record("mother_size", o.mother_size()));
  const long long n_traj = count_record("trajectories", o.budget);
  const long long n_samples = count_record("samples_per_trajectory", o.samples_per_trajectory());

  std::set<int> seen;
  for (long long k = 0; k < n_traj; ++k) {
    const std::string what = "trajectory " + std::to_string(k);
    if (p.at_end()) {
      throw LibraryError(name, "wrong count: header says " + std::to_string(n_traj) + " trajectories, file has " +
                                   std::to_string(k));
    }
    if (k > 0 && p.peek_tag() == "sample") {
      throw LibraryError(name, "line " + std::to_string(p.line_no() + 1) + ": wrong count: trajectory " +
                                   std::to_string(k - 1) + " has more than the header's " + std::to_string(n_samples) +
                                   " samples");
    }
    const auto w = p.take("trajectory", "'trajectory " + std::to_string(k) + " mother <m> steps ...'");
    p.expect_words(w, 5 + static_cast<std::size_t>(o.segments), "trajectory");
    if (p.integer(w[1], what) != k) p.fail("trajectory records out of order: expected number " + std::to_string(k));
    if (w[2] != "mother" || w[4] != "steps") p.fail("malformed trajectory record");
    LibraryTrajectory t;
    const long long m = p.integer(w[3], what + " mother index");
    if (m < 0 || m >= lib.mother_size) {
      p.fail(what + ": mother index " + std::to_string(m) + " outside [0, " + std::to_string(lib.mother_size) + ")");
    }
    if (!seen.insert(static_cast<int>(m)).second) p.fail(what + ": mother index " + std::to_string(m) + " repeated");
    t.mother_index = static_cast<int>(m);
    for (int s = 0; s < o.segments; ++s) t.curvature_steps.push_back(static_cast<int>(p.integer(w[5 + s], what + " step")));
    for (long long j = 0; j < n_samples; ++j) {
      if (p.peek_tag() != "sample") {
        throw LibraryError(name, "line " + std::to_string(p.line_no() + 1) + ": wrong count: " + what + " has " +
                                     std::to_string(j) + " samples, header says " + std::to_string(n_samples));
      }
      const auto ws = p.take("sample", "'sample <s_m> <x_m> <y_m> <yaw_rad>' (" + what + ", sample " + std::to_string(j) + ")");
      p.expect_words(ws, 5, "sample");
      const std::string field = what + " sample " + std::to_string(j);
      t.samples.push_back({p.number(ws[1], field + " s_m"), p.number(ws[2], field + " x_m"),
                           p.number(ws[3], field + " y_m"), p.number(ws[4], field + " yaw_rad")});
    }
    lib.mother_indices.push_back(t.mother_index);
    lib.trajectories.push_back(std::move(t));
  }
  if (!p.at_end()) {
    (void)p.take("checksum", "the checksum line after the last trajectory (wrong count: more records than the header says)");
  }

  const std::string stored(check_line);
  const std::string expect_line = "checksum fnv1a64 " + hex64(fnv1a64(body));
  if (stored != expect_line) {
    throw LibraryError(name, "checksum mismatch: file says '" + stored.substr(0, 60) + "', its contents give '" +
                                 expect_line + "' (corrupt or edited file)");
  }

  // A consistent checksum over inconsistent numbers (hand-edited and re-summed): every
  // trajectory must be its mother index's.
  for (std::size_t k = 0; k < lib.trajectories.size(); ++k) {
    LibraryTrajectory& t = lib.trajectories[k];
    const LibraryTrajectory ref = make_mother_trajectory(o, t.mother_index);
    if (t.curvature_steps != ref.curvature_steps) {
      throw LibraryError(name, "trajectory " + std::to_string(k) + ": steps do not match mother index " +
                                   std::to_string(t.mother_index));
    }
    for (std::size_t j = 0; j < t.samples.size(); ++j) {
      const TrajectorySample& a = t.samples[j];
      const TrajectorySample& b = ref.samples[j];
      if (std::abs(a.s_m - b.s_m) > kSampleTolerance || std::abs(a.x_m - b.x_m) > kSampleTolerance ||
          std::abs(a.y_m - b.y_m) > kSampleTolerance || std::abs(a.yaw_rad - b.yaw_rad) > kSampleTolerance) {
        throw LibraryError(name, "trajectory " + std::to_string(k) + " sample " + std::to_string(j) +
                                     " does not match mother index " + std::to_string(t.mother_index));
      }
    }
    t.curvatures_per_m = ref.curvatures_per_m;
  }
  lib.update_derived();
  return lib;
}

void save_library(const std::string& path, const TrajectoryLibrary& library) {
  // Refuse to write what load_library would refuse to read.
  const int expect_samples = library.options.samples_per_trajectory();
  bool consistent = library.size() == library.options.budget &&
                    library.mother_indices.size() == library.trajectories.size();
  for (const LibraryTrajectory& t : library.trajectories) {
    consistent = consistent && static_cast<int>(t.samples.size()) == expect_samples &&
                 static_cast<int>(t.curvature_steps.size()) == library.options.segments;
  }
  if (!consistent) {
    throw LibraryError(path, "refusing to write an inconsistent library (" + std::to_string(library.size()) +
                                 " trajectories, options say " + std::to_string(library.options.budget) + ")");
  }
  const std::string text = library_to_text(library);
  try {
    files::write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {
    throw LibraryError(path, std::string("cannot write: ") + e.what());
  }
}

TrajectoryLibrary load_library(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw LibraryError(path, "cannot open: no such file");
  if (std::filesystem::is_directory(path, ec)) throw LibraryError(path, "cannot open: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LibraryError(path, "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw LibraryError(path, "read error");
  return library_from_text(ss.str(), path);
}

}  // namespace mav::planner
