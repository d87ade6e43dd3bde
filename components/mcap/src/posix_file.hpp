#pragma once
// Thin POSIX file wrappers whose every failure throws std::system_error naming the file and the
// operation ("mcap: write Chunk to '/tmp/x.mcap': No space left on device"). The writer uses
// write(2) directly (no stdio buffer), so a finished chunk is in the OS page cache as soon as
// write_all returns: a SIGKILL of the recorder cannot lose it.
#include <cstddef>
#include <cstdint>
#include <string>

namespace mav::mcap::detail {

class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Creates or truncates `path`.
  void open(const std::string& path);
  bool is_open() const { return fd_ >= 0; }
  /// Writes all `size` bytes (retrying short writes and EINTR); `what` names the data in errors.
  void write_all(const std::uint8_t* data, std::size_t size, const char* what);
  /// close(2), reporting its error (on NFS a failed close is a lost write).
  void close();
  /// Closes without reporting errors (destructor / error paths).
  void close_quietly();
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

class InputFile {
 public:
  InputFile() = default;
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  void open(const std::string& path);
  bool is_open() const { return fd_ >= 0; }
  void close();
  std::uint64_t size() const { return size_; }
  /// Reads exactly `size` bytes at `offset` (the caller has checked they lie inside the file).
  void read_at(std::uint64_t offset, std::uint8_t* dest, std::size_t size) const;
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string path_;
};

}  // namespace mav::mcap::detail
