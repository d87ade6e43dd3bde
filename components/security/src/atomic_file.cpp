#include "atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace mav::security::detail {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what, int err) {
  throw std::runtime_error(file.string() + ": cannot " + what + " (" + std::strerror(err) + ")");
}

}  // namespace

void write_file_atomically(const std::filesystem::path& file, const std::string& content, mode_t mode) {
  std::string tmp_name(".");  // appended: GCC 12 warns falsely (-Wrestrict) on "." + s + "..."
  tmp_name.append(file.filename().string()).append(".tmp-XXXXXX");
  const std::string pattern = (file.parent_path() / tmp_name).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  // mkstemp creates the file 0600: a private key is never readable by others, not even briefly.
  const int fd = ::mkstemp(name.data());
  if (fd < 0) fail(file, "create a temporary file beside it", errno);
  const std::string tmp(name.data());
  auto abandon = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(file, what, err);
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write it");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, mode) != 0) abandon("set its mode");
  if (::fsync(fd) != 0) abandon("flush it");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(file, "close it", err);
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(file, "rename the temporary file onto it", err);
  }
}

bool read_text_file(const std::filesystem::path& file, std::string& content, std::string& error) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    error = "cannot open it";
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  content = s.str();
  return true;
}

}  // namespace mav::security::detail
