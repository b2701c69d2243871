#include "child_run.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "helicam/core/error.hpp"

extern char** environ;

namespace helicam::cli {

namespace fs = std::filesystem;

namespace {

/// The error lines of a child's log, without the "helicam: error: " prefix.
std::vector<std::string> errors_in(const fs::path& log) {
  std::vector<std::string> errors;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    for (const std::string prefix : {"helicam: error: ", "helicam: critical: "}) {
      if (line.rfind(prefix, 0) == 0) errors.push_back(line.substr(prefix.size()));
    }
  }
  return errors;
}

}  // namespace

job::JobOutcome run_child(const std::string& command, const job::BatchEntry& entry, const fs::path& dir, int threads,
                          const std::atomic<bool>& stop) {
  std::vector<std::string> args = {"helicam", command, entry.job_file.string(), "--out", dir.string(),
                                   "--threads", std::to_string(threads), "-q"};
  for (const job::KeyOverride& o : entry.overrides) {
    args.push_back("--set");
    args.push_back(o.key + "=" + o.value);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const fs::path log = dir / "helicam.log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw core::IoError(fmt::format("cannot start helicam for job {}: {}", entry.id, std::strerror(spawned)));
  }

  int status = 0;
  bool told = false;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) throw core::IoError(fmt::format("waiting for job {}: {}", entry.id, std::strerror(errno)));
    if (stop.load() && !told) {
      kill(pid, SIGINT);
      told = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  job::JobOutcome outcome;
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  outcome.errors = errors_in(log);
  if (outcome.exit_code < 0) outcome.errors.push_back(fmt::format("helicam was killed by signal {}", -outcome.exit_code));
  const fs::path report = dir / "report.json";
  if (fs::exists(report)) {
    std::ifstream in(report);
    nlohmann::json parsed = nlohmann::json::parse(in, nullptr, false);
    if (parsed.is_discarded()) {
      outcome.errors.push_back("its report.json does not parse");
    } else {
      outcome.report = std::move(parsed);
    }
  }
  return outcome;
}

}  // namespace helicam::cli
