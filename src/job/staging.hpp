#pragma once
// A run's output files are made in a hidden staging folder inside the output directory and moved into place
// together when everything succeeded; otherwise the folder and all it holds are removed. Internal to job.

#include <filesystem>
#include <string>

namespace helicam::job {

/// A hidden folder inside the output directory where a run's files are made; removed unless published.
class Staging {
 public:
  /// Creates the output directory when missing. Throws core::InvalidInput (key "--out") when it cannot.
  explicit Staging(const std::filesystem::path& out_dir);
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  ~Staging();
  /// Where a file of this name is made.
  std::filesystem::path file(const std::string& name) const { return dir_ / name; }
  /// The staging folder itself (for writers that make several files in a folder).
  const std::filesystem::path& dir() const { return dir_; }
  /// Moves every staged file and folder into the output directory (each rename atomic; a folder of the same
  /// name from an earlier run is replaced).
  void publish();

 private:
  [[noreturn]] void fail(const std::string& why) const;
  std::filesystem::path out_;
  std::filesystem::path dir_;
};

}  // namespace helicam::job
