// Without an X display the renderer reports it as an IoError that says how to get one (and does not crash).
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "helicam/core/error.hpp"
#include "helicam/preview/render_png.hpp"
#include "preview_test_support.hpp"

namespace helicam::preview {
namespace {

/// Sets or unsets DISPLAY for one scope.
class DisplayOverride {
 public:
  explicit DisplayOverride(const char* value) {
    if (const char* old = std::getenv("DISPLAY")) saved_ = old;
    if (value == nullptr) ::unsetenv("DISPLAY"); else ::setenv("DISPLAY", value, 1);
  }
  ~DisplayOverride() {
    if (saved_) ::setenv("DISPLAY", saved_->c_str(), 1); else ::unsetenv("DISPLAY");
  }
  DisplayOverride(const DisplayOverride&) = delete;
  DisplayOverride& operator=(const DisplayOverride&) = delete;

 private:
  std::optional<std::string> saved_;
};

JobPreview tiny_job() {
  JobPreview job;
  OperationPreview op;
  op.name = "finish";
  op.toolpath = testing::small_toolpath();
  job.operations.push_back(std::move(op));
  return job;
}

void expect_missing_display(const char* display) {
  const DisplayOverride scoped(display);
  const std::filesystem::path dir = testing::scratch_dir("nodisplay");
  EXPECT_FALSE(display_available());
  try {
    render_png(dir / "x.png", tiny_job());
    ADD_FAILURE() << "render_png rendered without a display";
  } catch (const core::IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("x.png"), std::string::npos) << what;
    EXPECT_NE(what.find("no X display"), std::string::npos) << what;
    EXPECT_NE(what.find("xvfb-run -a -s \"-screen 0 1024x768x24\""), std::string::npos) << what;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST(RenderPng, UnsetDisplayIsAnIoErrorThatNamesXvfbRun) { expect_missing_display(nullptr); }

TEST(RenderPng, DisplayThatDoesNotAnswerIsAnIoError) { expect_missing_display(":97531"); }

TEST(RenderPng, OptionsAreCheckedFirst) {
  RenderOptions o;
  o.width_px = 4;
  o.operation = 3;
  try {
    render_png("x.png", tiny_job(), o);
    ADD_FAILURE() << "bad options accepted";
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(e.diagnostics().size(), 2u);
  }
}

}  // namespace
}  // namespace helicam::preview
