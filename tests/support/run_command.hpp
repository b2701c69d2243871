#pragma once
// Runs a program as a user would, capturing its exit status, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace helicam::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `command` through the shell in `directory` (default: the current one).
inline CommandResult run_command(const std::string& command, const std::filesystem::path& directory = {}) {
  static int counter = 0;
  const auto base = std::filesystem::temp_directory_path() /
                    ("helicam-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  const std::string out = base.string() + ".out";
  const std::string err = base.string() + ".err";
  std::string full = command + " >" + out + " 2>" + err;
  if (!directory.empty()) full = "cd '" + directory.string() + "' && " + full;
  const int status = std::system(full.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace helicam::test
