#include "staging.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <system_error>

#include <fmt/format.h>

#include "helicam/core/error.hpp"

namespace helicam::job {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kPrefix = ".helicam-staging-";

/// The process that made a staging folder named ".helicam-staging-<pid>-<n>"; 0 for any other name.
long owner_of(const std::string& name) {
  if (name.rfind(kPrefix, 0) != 0) return 0;
  const char* first = name.data() + kPrefix.size();
  const char* last = name.data() + name.size();
  long pid = 0;
  const auto [dash, ec] = std::from_chars(first, last, pid);
  if (ec != std::errc() || dash == last || *dash != '-' || pid <= 1) return 0;
  unsigned n = 0;
  const auto [end, ec2] = std::from_chars(dash + 1, last, n);
  return ec2 == std::errc() && end == last ? pid : 0;
}

/// Whether no process of that id runs any more (on this machine's process namespace).
bool dead(long pid) { return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

}  // namespace

Staging::Staging(const fs::path& out_dir) : out_(out_dir) {
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec || !fs::is_directory(out_)) fail(ec ? ec.message() : "not a directory");
  remove_stale(out_);
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0;; ++attempt) {
    dir_ = out_ / fmt::format("{}{}-{}", kPrefix, static_cast<long>(::getpid()), counter++);
    if (fs::create_directory(dir_, ec)) break;
    if (ec || attempt > 1000) fail(ec ? ec.message() : "no free staging name");
  }
}

Staging::~Staging() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

void Staging::remove_stale(const fs::path& out_dir) {
  std::error_code ec;
  for (fs::directory_iterator it(out_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const long pid = owner_of(it->path().filename().string());
    if (pid != 0 && dead(pid)) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

void Staging::publish() {
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const fs::path target = out_ / entry.path().filename();
    if (entry.is_directory() && fs::is_directory(target)) fs::remove_all(target);
    fs::rename(entry.path(), target);
  }
}

void Staging::fail(const std::string& why) const {
  throw core::InvalidInput(
      {{"", "--out", 0, 0, out_.string(), fmt::format("cannot create or write the output directory: {}", why)}});
}

}  // namespace helicam::job
