// mav_files: exact content, nothing but the final file left after a success, the old file and
// nothing else left after a failure, concurrent writers, and a process killed by SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mav_files/atomic_file.hpp"

namespace fs = std::filesystem;
using mav::files::AtomicFileWriter;
using mav::files::AtomicWriteOptions;
using mav::files::write_file_atomically;

namespace {

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mav_files_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Every entry of the test folder, hidden temporaries included.
  std::vector<std::string> entries() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return {names.begin(), names.end()};
  }

  fs::path dir_;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0);
  return st.st_mode & 07777;
}

}  // namespace

TEST_F(AtomicFileTest, WritesTheExactBytesAndLeavesOnlyTheFile) {
  const std::string bytes("line 1\r\n\0binary\xff\x00 end", 22);
  write_file_atomically(dir_ / "model.yaml", bytes);
  EXPECT_EQ(read_all(dir_ / "model.yaml"), bytes);
  EXPECT_EQ(entries(), std::vector<std::string>{"model.yaml"});
}

TEST_F(AtomicFileTest, ReplacesAnExistingFileWhole) {
  write_file_atomically(dir_ / "summary.json", std::string(10000, 'o'));
  write_file_atomically(dir_ / "summary.json", "{\"new\": 1}\n");
  EXPECT_EQ(read_all(dir_ / "summary.json"), "{\"new\": 1}\n");
  write_file_atomically(dir_ / "summary.json", "");
  EXPECT_EQ(fs::file_size(dir_ / "summary.json"), 0u);
  EXPECT_EQ(entries(), std::vector<std::string>{"summary.json"});
}

TEST_F(AtomicFileTest, AMissingFolderThrowsNamingThePathAndTheSystemError) {
  const fs::path target = dir_ / "missing" / "report.html";
  try {
    write_file_atomically(target, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(target.string()), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFileTest, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  const fs::path target = dir_ / "mean.bt";
  write_file_atomically(target, "old map");
  // A write that fails half-way even as root: the file size limit (EFBIG instead of SIGXFSZ).
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  ASSERT_EQ(::sigaction(SIGXFSZ, &ignore, &previous), 0);
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit small = saved;
  small.rlim_cur = 16;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string what;
  try {
    write_file_atomically(target, std::string(4096, 'n'));
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &saved), 0);
  ASSERT_EQ(::sigaction(SIGXFSZ, &previous, nullptr), 0);
  EXPECT_NE(what.find(target.string()), std::string::npos) << what;
  EXPECT_NE(what.find("File too large"), std::string::npos) << what;
  EXPECT_EQ(read_all(target), "old map");
  EXPECT_EQ(entries(), std::vector<std::string>{"mean.bt"});
}

TEST_F(AtomicFileTest, AnExistingFolderInTheWayIsAnErrorAndLeavesNoTemporary) {
  fs::create_directories(dir_ / "trajectories.lib" / "inside");
  EXPECT_THROW(write_file_atomically(dir_ / "trajectories.lib", "x"), std::runtime_error);
  EXPECT_EQ(entries(), std::vector<std::string>{"trajectories.lib"});
  EXPECT_TRUE(fs::is_directory(dir_ / "trajectories.lib" / "inside"));
}

TEST_F(AtomicFileTest, TheModeIsExactWhateverTheUmask) {
  const mode_t old_umask = ::umask(077);
  AtomicWriteOptions o;
  o.mode = 0640;
  o.sync = true;
  write_file_atomically(dir_ / "governance.p7s", "signed", o);
  ::umask(022);
  write_file_atomically(dir_ / "plain.txt", "text");
  ::umask(old_umask);
  EXPECT_EQ(mode_of(dir_ / "governance.p7s"), 0640u);
  EXPECT_EQ(mode_of(dir_ / "plain.txt"), 0644u);  // 0666 less the umask, as for std::ofstream
  EXPECT_EQ(read_all(dir_ / "governance.p7s"), "signed");
}

TEST_F(AtomicFileTest, TemporaryNamesStayInTheFolderKeepTheExtensionAndDiffer) {
  const fs::path a = mav::files::tmp_path_for("/data/run/top_down.png");
  const fs::path b = mav::files::tmp_path_for("/data/run/top_down.png");
  EXPECT_EQ(a.parent_path(), fs::path("/data/run"));
  EXPECT_EQ(a.extension(), ".png");  // cv::imwrite picks the encoder by it
  const std::string prefix = ".top_down.tmp-" + std::to_string(::getpid()) + "-";
  EXPECT_EQ(a.filename().string().rfind(prefix, 0), 0u) << a;
  EXPECT_NE(a, b);
  EXPECT_EQ(mav::files::tmp_path_for("state").parent_path(), fs::path());
  EXPECT_EQ(mav::files::tmp_path_for("state").filename().string().rfind(".state.tmp-", 0), 0u);
  EXPECT_THROW(mav::files::tmp_path_for("out/"), std::runtime_error);
}

TEST_F(AtomicFileTest, AWriterCommitsWhatWasWrittenToItsTemporary) {
  const fs::path target = dir_ / "path.csv";
  AtomicFileWriter file(target);
  EXPECT_EQ(file.path(), target);
  EXPECT_EQ(file.tmp_path().parent_path(), dir_);
  {
    std::ofstream out(file.tmp_path());
    out << "t_s,x_m\n0.0,1.5\n";
  }
  EXPECT_FALSE(fs::exists(target));  // nothing under the final name before the commit
  file.commit();
  EXPECT_TRUE(file.committed());
  EXPECT_EQ(read_all(target), "t_s,x_m\n0.0,1.5\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"path.csv"});
  EXPECT_THROW(file.commit(), std::logic_error);
}

TEST_F(AtomicFileTest, AWriterNotCommittedRemovesItsTemporaryAndLeavesTheOldFile) {
  const fs::path target = dir_ / "checkpoint";
  write_file_atomically(target, "old");
  {
    AtomicFileWriter file(target);
    std::ofstream(file.tmp_path()) << "half";
  }
  EXPECT_EQ(read_all(target), "old");
  EXPECT_EQ(entries(), std::vector<std::string>{"checkpoint"});
}

TEST_F(AtomicFileTest, CommittingANeverWrittenTemporaryThrowsAndLeavesTheOldFile) {
  const fs::path target = dir_ / "frame_00.png";
  write_file_atomically(target, "old png");
  AtomicFileWriter file(target);
  try {
    file.commit();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_all(target), "old png");
  EXPECT_EQ(entries(), std::vector<std::string>{"frame_00.png"});
}

TEST_F(AtomicFileTest, AMovedWriterHandsOverItsTemporary) {
  const fs::path target = dir_ / "rgb.txt";
  AtomicFileWriter empty;
  EXPECT_THROW(empty.commit(), std::logic_error);
  AtomicFileWriter first(target);
  std::ofstream(first.tmp_path()) << "moved";
  AtomicFileWriter second(std::move(first));
  empty = std::move(second);
  empty.commit();
  EXPECT_EQ(read_all(target), "moved");
  EXPECT_EQ(entries(), std::vector<std::string>{"rgb.txt"});
}

TEST_F(AtomicFileTest, ConcurrentWritersNeverShowHalfAFile) {
  // Four writers replace one file with 256 KiB of their own letter while a reader reads it: every
  // read is one whole version, and only the file is left at the end.
  const fs::path target = dir_ / "shared.bin";
  constexpr std::size_t kBytes = 256 * 1024;
  constexpr int kWriters = 4, kWritesEach = 40;
  write_file_atomically(target, std::string(kBytes, 'a'));
  std::atomic<int> writers_left{kWriters};
  std::atomic<int> failures{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&, w] {
      const std::string content(kBytes, static_cast<char>('a' + w));
      for (int i = 0; i < kWritesEach; ++i) {
        try {
          write_file_atomically(target, content);
        } catch (const std::exception&) {
          ++failures;
        }
      }
      --writers_left;
    });
  }
  int reads = 0, torn = 0;
  while (writers_left > 0 || reads == 0) {
    const std::string got = read_all(target);
    ++reads;
    const bool whole = got.size() == kBytes && got.find_first_not_of(got.front()) == std::string::npos &&
                       got.front() >= 'a' && got.front() < 'a' + kWriters;
    if (!whole) ++torn;
  }
  for (auto& t : writers) t.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
  EXPECT_EQ(entries(), std::vector<std::string>{"shared.bin"});
}

TEST_F(AtomicFileTest, AProcessKilledBySigtermLeavesACompleteFile) {
  // A child replaces a 1 MiB file over and over; SIGTERM (default action) ends it wherever it
  // is. The final name holds one whole version; at most the child's hidden temporary is beside it.
  const fs::path target = dir_ / "library.txt";
  constexpr std::size_t kBytes = 1 << 20;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    for (unsigned i = 0;; ++i) {
      try {
        write_file_atomically(target, std::string(kBytes, i % 2 ? 'b' : 'a'));
      } catch (...) {
        ::_exit(3);
      }
    }
  }
  // Until the child has replaced the file a few times (a wait, not a timing assertion).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::set<char> seen;
  while (seen.size() < 2 && std::chrono::steady_clock::now() < give_up) {
    const std::string got = read_all(target);
    if (!got.empty()) seen.insert(got.front());
  }
  ASSERT_EQ(::kill(child, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  const std::string got = read_all(target);
  ASSERT_EQ(got.size(), kBytes);
  EXPECT_EQ(got.find_first_not_of(got.front()), std::string::npos);
  const std::string leftover_prefix = ".library.tmp-" + std::to_string(child) + "-";
  for (const std::string& name : entries()) {
    if (name != "library.txt") {
      EXPECT_EQ(name.rfind(leftover_prefix, 0), 0u) << name;
    }
  }
  EXPECT_LE(entries().size(), 2u);
}
