#include "helicam/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "helicam/core/error.hpp"

namespace helicam::core {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / (std::string("helicam-atomic-") + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(AtomicFile, WritesAndReplaces) {
  const fs::path dir = fresh_dir("write");
  write_file_atomically(dir / "a.txt", "first");
  write_file_atomically(dir / "a.txt", "second");
  EXPECT_EQ(read(dir / "a.txt"), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temporaries left
}

TEST(AtomicFile, UncommittedLeavesNothing) {
  const fs::path dir = fresh_dir("abandon");
  write_file_atomically(dir / "keep.txt", "old");
  {
    AtomicFile f(dir / "keep.txt");
    std::ofstream(f.temp_path()) << "half";
  }
  EXPECT_EQ(read(dir / "keep.txt"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, MissingDirectoryIsAnIoErrorNamingThePath) {
  try {
    write_file_atomically("/nonexistent/dir/out.txt", "x");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir"), std::string::npos);
  }
}

}  // namespace
}  // namespace helicam::core
