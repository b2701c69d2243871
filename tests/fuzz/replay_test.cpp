// Replays the fuzz seed corpus and every input a fuzzer once crashed on through the fuzz targets: each must
// be read (or rejected as bad input) without any other exception; under build-asan also without a sanitizer
// report.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "targets.hpp"

namespace {

namespace fs = std::filesystem;

struct Target {
  const char* name;  ///< folder under corpus/ and regressions/
  std::function<void(std::string_view)> run;
};

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs every file of tests/fuzz/<set>/<target>/; returns how many there were.
int replay(const char* set, const Target& target) {
  const fs::path dir = fs::path(HELICAM_SOURCE_DIR) / "tests/fuzz" / set / target.name;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
    ++files;
    EXPECT_NO_THROW(target.run(bytes_of(entry.path()))) << entry.path();
  }
  return files;
}

const Target kTargets[] = {{"job", helicam::fuzz::job_file},
                           {"machine", helicam::fuzz::machine_file},
                           {"toolpath", helicam::fuzz::toolpath_file}};

TEST(FuzzReplay, SeedCorpus) {
  for (const Target& t : kTargets) EXPECT_GE(replay("corpus", t), 3) << t.name;
}

TEST(FuzzReplay, Regressions) {
  for (const Target& t : kTargets) replay("regressions", t);
}

}  // namespace
