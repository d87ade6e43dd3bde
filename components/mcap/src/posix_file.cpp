#include "posix_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace mav::mcap::detail {

namespace {
[[noreturn]] void fail(const std::string& op, const std::string& path) {
  throw std::system_error(errno, std::generic_category(), "mcap: " + op + " '" + path + "'");
}
}  // namespace

OutputFile::~OutputFile() { close_quietly(); }

void OutputFile::open(const std::string& path) {
  close_quietly();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create", path);
  fd_ = fd;
  path_ = path;
}

void OutputFile::write_all(const std::uint8_t* data, std::size_t size, const char* what) {
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(std::string("write ") + what + " to", path_);
    }
    if (n == 0) {
      errno = EIO;
      fail(std::string("write ") + what + " to", path_);
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void OutputFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("close", path_);
}

void OutputFile::close_quietly() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

InputFile::~InputFile() { close(); }

void InputFile::open(const std::string& path) {
  close();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("cannot open", path);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    fail("cannot stat", path);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    errno = EINVAL;
    fail("not a regular file:", path);
  }
  fd_ = fd;
  size_ = static_cast<std::uint64_t>(st.st_size);
  path_ = path;
}

void InputFile::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  size_ = 0;
}

void InputFile::read_at(std::uint64_t offset, std::uint8_t* dest, std::size_t size) const {
  while (size > 0) {
    const ssize_t n = ::pread(fd_, dest, size, static_cast<off_t>(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("read " + std::to_string(size) + " bytes at offset " + std::to_string(offset) + " of", path_);
    }
    if (n == 0) {
      errno = EIO;  // the file shrank under us
      fail("unexpected end of file at offset " + std::to_string(offset) + " reading", path_);
    }
    dest += n;
    offset += static_cast<std::uint64_t>(n);
    size -= static_cast<std::size_t>(n);
  }
}

}  // namespace mav::mcap::detail
