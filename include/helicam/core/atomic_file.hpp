#pragma once
/// \file Crash-safe output: write to a temporary file beside the target, then rename it into place, so a
/// reader sees either the old file, no file, or the complete new one — never a half-written one.

#include <filesystem>
#include <string_view>

namespace helicam::core {

/// One output file in the making. Write to temp_path() (with any writer that takes a file name), then
/// commit(). Destroyed uncommitted, it removes the temporary file and leaves the target untouched.
/// Keep several alive and commit them together at the end to publish a set of outputs only when all succeed.
class AtomicFile {
 public:
  /// Throws IoError when the target's directory does not exist or is not writable.
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  ~AtomicFile();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temp_path() const { return temp_; }
  /// Flushes the temporary file to disk and renames it onto the target. Throws IoError.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool done_ = false;
};

/// Writes bytes to path atomically (AtomicFile + write + commit). Throws IoError.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace helicam::core
