#include "mav_files/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace mav::files {

namespace fs = std::filesystem;

namespace {

std::string error_text(int err) { return std::error_code(err, std::generic_category()).message(); }

[[noreturn]] void fail(const fs::path& path, const std::string& what, int err) {
  throw std::runtime_error(path.string() + ": cannot " + what + " (" + error_text(err) + ")");
}

/// The n of the next temporary name. Process-wide on purpose: two threads (or two writers in one
/// thread) replacing files in one folder must never pick the same temporary.
unsigned long long next_tmp_number() {
  static std::atomic<unsigned long long> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

fs::path tmp_path_for(const fs::path& path) {
  const fs::path name = path.filename();
  if (name.empty()) throw std::runtime_error("'" + path.string() + "': not a file name (it ends in a '/')");
  std::string tmp(".");  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "." + s + "..."
  tmp.append(name.stem().string())
      .append(".tmp-")
      .append(std::to_string(::getpid()))
      .append("-")
      .append(std::to_string(next_tmp_number()))
      .append(name.extension().string());
  return path.parent_path() / tmp;
}

void commit(const fs::path& tmp, const fs::path& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "rename the temporary file " + tmp.filename().string() + " onto it", err);
  }
}

void write_file_atomically(const fs::path& path, std::string_view bytes, const AtomicWriteOptions& options) {
  // O_EXCL: a temporary left by a killed process of the same pid is never written into; the
  // next number is tried instead.
  fs::path tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    tmp = tmp_path_for(path);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, options.mode ? 0600 : 0666);
    if (fd < 0 && (errno != EEXIST || attempt >= 100)) {
      fail(path, "create the temporary file " + tmp.filename().string() + " beside it", errno);
    }
  }
  const auto abandon = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, what, err);
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write it", errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (options.mode && ::fchmod(fd, *options.mode) != 0) abandon("set its mode", errno);
  if (options.sync && ::fsync(fd) != 0) abandon("flush it to the disk", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "close it", err);
  }
  commit(tmp, path);
}

AtomicFileWriter::AtomicFileWriter(fs::path path) : path_(std::move(path)), tmp_(tmp_path_for(path_)) {}

AtomicFileWriter::~AtomicFileWriter() { discard(); }

AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&& other) noexcept
    : path_(std::move(other.path_)), tmp_(std::move(other.tmp_)), committed_(other.committed_) {
  other.path_.clear();
  other.tmp_.clear();
  other.committed_ = false;
}

AtomicFileWriter& AtomicFileWriter::operator=(AtomicFileWriter&& other) noexcept {
  if (this != &other) {
    discard();
    path_ = std::move(other.path_);
    tmp_ = std::move(other.tmp_);
    committed_ = other.committed_;
    other.path_.clear();
    other.tmp_.clear();
    other.committed_ = false;
  }
  return *this;
}

void AtomicFileWriter::commit() {
  if (path_.empty()) throw std::logic_error("AtomicFileWriter::commit: no file (a default-constructed writer)");
  if (committed_) throw std::logic_error("AtomicFileWriter::commit: " + path_.string() + " was committed already");
  committed_ = true;  // commit() removes the temporary itself when the rename fails
  files::commit(tmp_, path_);
}

void AtomicFileWriter::discard() noexcept {
  if (tmp_.empty() || committed_) return;
  std::error_code ec;
  fs::remove(tmp_, ec);  // nothing there (never written) is fine
}

}  // namespace mav::files
