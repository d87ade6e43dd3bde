// The library file: byte-identical round trips and clear refusals of damaged files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mav_planner/library_io.hpp"

namespace mav::planner {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

/// The text with its checksum line recomputed (an "edited and re-summed" file).
std::string resum(const std::string& text) {
  const std::size_t pos = text.rfind("checksum ");
  const std::string body = text.substr(0, pos);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(body)));
  return body + "checksum fnv1a64 " + hex + "\n";
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const std::size_t pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

class LibraryFileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { lib_ = new TrajectoryLibrary(build_library(LibraryOptions{})); }
  static void TearDownTestSuite() { delete lib_; }
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/planner_library_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
           "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// load_library's message for `text` written to a file; fails the test if it loads.
  std::string refusal(const std::string& text, const std::string& name) {
    const std::string path = dir_ + "/" + name;
    write(path, text);
    try {
      (void)load_library(path);
    } catch (const LibraryError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
      return e.what();
    }
    ADD_FAILURE() << name << " was accepted";
    return "";
  }

  static TrajectoryLibrary* lib_;
  std::string dir_;
};
TrajectoryLibrary* LibraryFileTest::lib_ = nullptr;

TEST_F(LibraryFileTest, SaveLoadSaveIsByteIdentical) {
  const std::string a = dir_ + "/a.lib", b = dir_ + "/b.lib";
  save_library(a, *lib_);
  const TrajectoryLibrary loaded = load_library(a);
  save_library(b, loaded);
  EXPECT_EQ(read(a), read(b));
  EXPECT_EQ(read(a), library_to_text(build_library(LibraryOptions{})));  // same options, same bytes
  EXPECT_EQ(loaded.mother_indices, lib_->mother_indices);
  EXPECT_EQ(loaded.kappa_max_per_m, lib_->kappa_max_per_m);
  EXPECT_EQ(loaded.min_pairwise_distance_m, lib_->min_pairwise_distance_m);
  ASSERT_EQ(loaded.size(), 78);
  for (int k = 0; k < 78; ++k) {
    EXPECT_EQ(loaded.trajectories[k].curvatures_per_m, lib_->trajectories[k].curvatures_per_m);
    for (std::size_t j = 0; j < 21; ++j) {
      EXPECT_EQ(loaded.trajectories[k].samples[j].x_m, lib_->trajectories[k].samples[j].x_m);
      EXPECT_EQ(loaded.trajectories[k].samples[j].yaw_rad, lib_->trajectories[k].samples[j].yaw_rad);
    }
  }
  // Written via a temporary name: nothing else is left in the folder; overwriting works.
  save_library(a, *lib_);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 2);
  EXPECT_THROW(save_library(dir_ + "/no/such/dir/x.lib", *lib_), LibraryError);
  EXPECT_THROW(save_library(dir_ + "/empty.lib", TrajectoryLibrary{}), LibraryError);
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/empty.lib"));
}

TEST_F(LibraryFileTest, TheFormatIsDocumentedText) {
  const std::string t = library_to_text(*lib_);
  EXPECT_NE(t.find("format mav_planner_library 1\n"), std::string::npos);
  EXPECT_NE(t.find("option budget 78\n"), std::string::npos);
  EXPECT_NE(t.find("trajectory 0 mother 1200 steps 0 0 0 0\nsample 0 0 0 0\nsample 0.25 0.25 0 0\n"), std::string::npos);
  EXPECT_NE(t.find("\nchecksum fnv1a64 "), std::string::npos);
  EXPECT_EQ(fnv1a64(""), 14695981039346656037ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);  // the published FNV-1a 64 test vector
}

TEST_F(LibraryFileTest, RefusesMissingAndEmptyFiles) {
  try {
    (void)load_library(dir_ + "/missing.lib");
    ADD_FAILURE();
  } catch (const LibraryError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.lib: cannot open: no such file"), std::string::npos) << e.what();
  }
  EXPECT_NE(refusal("", "empty.lib").find("file is empty"), std::string::npos);
}

TEST_F(LibraryFileTest, RefusesTruncatedFiles) {
  const std::string t = library_to_text(*lib_);
  EXPECT_NE(refusal(t.substr(0, t.size() / 2), "half.lib").find("truncated"), std::string::npos);
  EXPECT_NE(refusal(t.substr(0, t.size() - 1), "no_newline.lib").find("truncated"), std::string::npos);
  // Cut inside the checksum line.
  EXPECT_NE(refusal(t.substr(0, t.size() - 5), "cut_checksum.lib").find("truncated"), std::string::npos);
}

TEST_F(LibraryFileTest, RefusesOtherVersionsAndFiles) {
  const std::string t = library_to_text(*lib_);
  const std::string v2 = refusal(replace_once(t, "mav_planner_library 1", "mav_planner_library 2"), "v2.lib");
  EXPECT_NE(v2.find("unsupported format version 2 (this build reads version 1)"), std::string::npos) << v2;
  const std::string other = refusal("hello\nchecksum fnv1a64 0000000000000000\n", "other.lib");
  EXPECT_NE(other.find("expected 'format mav_planner_library <version>'"), std::string::npos) << other;
}

TEST_F(LibraryFileTest, RefusesNonFiniteNumbers) {
  const std::string t = library_to_text(*lib_);
  const std::string msg = refusal(replace_once(t, "sample 0.25 0.25 0 0\n", "sample 0.25 nan 0 0\n"), "nan.lib");
  EXPECT_NE(msg.find("trajectory 0 sample 1 x_m is not finite (nan)"), std::string::npos) << msg;
  const std::string inf = refusal(resum(replace_once(t, "option speed_mps 1.5", "option speed_mps inf")), "inf.lib");
  EXPECT_NE(inf.find("option speed_mps is not finite"), std::string::npos) << inf;
}

TEST_F(LibraryFileTest, RefusesChecksumMismatch) {
  const std::string t = library_to_text(*lib_);
  const std::string msg = refusal(replace_once(t, "sample 0.25 0.25 0 0\n", "sample 0.25 0.26 0 0\n"), "flip.lib");
  EXPECT_NE(msg.find("checksum mismatch"), std::string::npos) << msg;
  // A damaged checksum line itself.
  std::string bad_sum = t;
  bad_sum[bad_sum.size() - 2] = bad_sum[bad_sum.size() - 2] == '0' ? '1' : '0';
  EXPECT_NE(refusal(bad_sum, "sum.lib").find("checksum mismatch"), std::string::npos);
}

TEST_F(LibraryFileTest, RefusesWrongCountsAndEditedContents) {
  const std::string t = library_to_text(*lib_);
  const std::string count = refusal(resum(replace_once(t, "trajectories 78\n", "trajectories 77\n")), "count.lib");
  EXPECT_NE(count.find("wrong count: trajectories 77, the options give 78"), std::string::npos) << count;

  // The last trajectory's records removed, checksum recomputed: fewer records than the header says.
  const std::size_t last = t.rfind("trajectory 77 ");
  const std::string short_text = resum(t.substr(0, last) + "checksum fnv1a64 0\n");
  const std::string fewer = refusal(short_text, "fewer.lib");
  EXPECT_NE(fewer.find("wrong count: header says 78 trajectories, file has 77"), std::string::npos) << fewer;

  // A sample dropped from trajectory 0.
  const std::string dropped = refusal(resum(replace_once(t, "sample 0.25 0.25 0 0\n", "")), "dropped.lib");
  EXPECT_NE(dropped.find("wrong count"), std::string::npos) << dropped;

  // A number edited and the checksum recomputed: the sample no longer matches its mother index.
  const std::string edited = refusal(resum(replace_once(t, "sample 0.25 0.25 0 0\n", "sample 0.25 0.26 0 0\n")), "edited.lib");
  EXPECT_NE(edited.find("trajectory 0 sample 1 does not match mother index 1200"), std::string::npos) << edited;

  // Options that do not validate.
  const std::string opt = refusal(resum(replace_once(t, "option choices 7", "option choices 6")), "opt.lib");
  EXPECT_NE(opt.find("the options are invalid"), std::string::npos) << opt;

  // Garbage after the checksum line.
  EXPECT_NE(refusal(t + "extra\n", "extra.lib").find("after the checksum line"), std::string::npos);
}

}  // namespace
}  // namespace mav::planner
