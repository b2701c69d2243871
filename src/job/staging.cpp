#include "staging.hpp"

#include <system_error>

#include <fmt/format.h>

#include "helicam/core/error.hpp"

namespace helicam::job {

namespace fs = std::filesystem;

Staging::Staging(const fs::path& out_dir) : out_(out_dir) {
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec || !fs::is_directory(out_)) fail(ec ? ec.message() : "not a directory");
  for (int attempt = 0;; ++attempt) {
    dir_ = out_ / fmt::format(".helicam-staging-{}", attempt);
    if (fs::create_directory(dir_, ec)) break;
    if (ec || attempt > 1000) fail(ec ? ec.message() : "no free staging name");
  }
}

Staging::~Staging() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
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
