#include "helicam/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

#include <fmt/format.h>

#include "helicam/core/error.hpp"

namespace helicam::core {

namespace {

std::filesystem::path temporary_sibling(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  return target.parent_path() /
         fmt::format(".{}.{}.{}.tmp", target.filename().string(), static_cast<long>(::getpid()), counter++);
}

[[noreturn]] void fail(const std::filesystem::path& path, const char* what, int err) {
  throw IoError(fmt::format("{}: {}: {}", path.string(), what, std::strerror(err)));
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  if (target_.filename().empty()) throw IoError(fmt::format("{}: not a file name", target_.string()));
  const std::filesystem::path dir = target_.parent_path().empty() ? "." : target_.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw IoError(fmt::format("{}: output directory {} does not exist", target_.string(), dir.string()));
  }
  temp_ = temporary_sibling(target_);
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(target_, "cannot create a file in the output directory", errno);
  ::close(fd);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : target_(std::move(other.target_)), temp_(std::move(other.temp_)), done_(other.done_) {
  other.done_ = true;
}

AtomicFile::~AtomicFile() {
  if (!done_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(target_, "temporary output vanished before commit", errno);
  const int synced = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (synced != 0) fail(target_, "cannot flush output", err);
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail(target_, "cannot move output into place", errno);
  done_ = true;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile file(path);
  const int fd = ::open(file.temp_path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot open output", errno);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail(path, "cannot write output", err);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail(path, "cannot write output", errno);
  file.commit();
}

}  // namespace helicam::core
