#pragma once
// Files replaced whole (issue 9, "nothing lost"): every finished file the project writes (models,
// trajectory libraries, maps, reports, PNGs, CSVs, checkpoints, security documents) goes to a
// temporary name in the target's own folder and is renamed over the final name. rename(2) within
// one file system is atomic, so a reader sees the old file or the new one, never a half-written
// one, and a process killed mid-write (SIGTERM, SIGKILL, a crash) leaves the old file as it was;
// at most a hidden temporary (".<stem>.tmp-<pid>-<n><ext>") remains beside it.
//
// Not for files appended to while a run goes on (flight.log, MCAP recordings): those are
// flushed and closed on SIGTERM/SIGINT instead.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string_view>

namespace mav::files {

struct AtomicWriteOptions {
  /// Permission bits the file gets, exactly (not masked by the umask). The temporary is 0600
  /// until then, so a private key is never readable by others, not even briefly. Empty (the
  /// default): 0666 less the umask, as for any new file.
  std::optional<mode_t> mode;
  /// fsync the data before the rename, so the file also survives a power cut (credentials).
  /// Off by default: without it a crash of the process alone still never loses a renamed file.
  bool sync = false;
};

/// Writes `bytes` to `path` through a temporary beside it and a rename. On any failure the
/// temporary is removed, `path` is left as it was, and std::runtime_error names `path`, the step
/// that failed and the system's error text (e.g. "No such file or directory").
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes,
                           const AtomicWriteOptions& options = {});

/// A fresh temporary name for `path`: same folder (so the rename stays on one file system),
/// hidden, unique per process and call (pid and a counter), and ending in `path`'s extension so
/// writers that choose the format by the name (cv::imwrite) write the right one:
/// "out/top_down.png" -> "out/.top_down.tmp-4711-3.png". The file is not created.
/// Throws std::runtime_error when `path` has no file name ("out/").
std::filesystem::path tmp_path_for(const std::filesystem::path& path);

/// Renames the finished temporary `tmp` over `path`. On failure removes `tmp` and throws
/// std::runtime_error naming `path` and the system's error text; `path` is left as it was.
void commit(const std::filesystem::path& tmp, const std::filesystem::path& path);

/// For writers that need a file name of their own (cv::imwrite, OcTree::writeBinary, a stream
/// written row by row): write to tmp_path(), then commit(). A writer destroyed without commit()
/// (an exception, a failed write) removes its temporary, leaving `path` as it was.
///
///   files::AtomicFileWriter file(png_path);
///   if (!cv::imwrite(file.tmp_path().string(), image)) throw ...;
///   file.commit();
class AtomicFileWriter {
 public:
  /// Empty: no path, nothing to commit or remove (a member filled in later by assignment).
  AtomicFileWriter() = default;
  /// Picks the temporary name (tmp_path_for); creates nothing.
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();
  AtomicFileWriter(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter& operator=(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& tmp_path() const { return tmp_; }
  /// Renames tmp_path() over path() (see files::commit). Throws std::logic_error when empty or
  /// committed already, std::runtime_error when the rename fails (no temporary written, say).
  void commit();
  bool committed() const { return committed_; }

 private:
  void discard() noexcept;

  std::filesystem::path path_;
  std::filesystem::path tmp_;
  bool committed_ = false;
};

}  // namespace mav::files
