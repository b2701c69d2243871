#pragma once
// A run's output files are made in a hidden staging folder inside the output directory and moved into place
// together when everything succeeded; otherwise the folder and all it holds are removed. Internal to job.
// The folder is named .helicam-staging-<pid>-<n> after the process that makes it, so that a run killed before
// it could clean up (SIGKILL, power loss) leaves a folder the next run in that directory recognises as stale
// and removes: one whose process no longer exists. Folders of live processes are never touched.

#include <filesystem>
#include <string>

namespace helicam::job {

/// A hidden folder inside the output directory where a run's files are made; removed unless published.
class Staging {
 public:
  /// Creates the output directory when missing and removes stale staging folders of dead runs in it.
  /// Throws core::InvalidInput (key "--out") when it cannot create the directory or its staging folder.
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
  /// Removes the staging folders in `out_dir` whose process is gone.
  static void remove_stale(const std::filesystem::path& out_dir);
  [[noreturn]] void fail(const std::string& why) const;
  std::filesystem::path out_;
  std::filesystem::path dir_;
};

}  // namespace helicam::job
