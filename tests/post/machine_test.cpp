#include "helicam/post/machine.hpp"

#include <gtest/gtest.h>

#include "helicam/core/error.hpp"
#include "support.hpp"

namespace helicam::post {
namespace {

using test::shipped;

std::string valid_text() {
  std::ifstream in(machine_file(test::machines_dir(), "linuxcnc-xyzac-trt"));
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<core::Diagnostic> problems_of(const std::string& text) {
  try {
    parse_machine(text, "bad.toml");
  } catch (const core::InvalidInput& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "no error";
  return {};
}

const core::Diagnostic* find_key(const std::vector<core::Diagnostic>& ds, const std::string& key) {
  for (const auto& d : ds) {
    if (d.key == key) return &d;
  }
  return nullptr;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(Machine, EveryShippedMachineReads) {
  for (const auto& name : test::shipped_names()) {
    const Machine m = shipped(name);
    EXPECT_EQ(m.name, name);
    EXPECT_FALSE(m.dialect.extension.empty());
    EXPECT_GT(m.line_of("machine.name"), 0);
  }
  const Machine trt = shipped("linuxcnc-xyzac-trt");
  ASSERT_EQ(trt.rotary.size(), 2u);
  EXPECT_EQ(trt.rotary[0].letter, 'A');
  EXPECT_NEAR(trt.rotary[0].max_rad, 100.0 * test::kDeg, 1e-12);
  EXPECT_EQ(trt.interpolation, Interpolation::Joint);
  EXPECT_EQ(shipped("fanuc-xyzac-tcp").interpolation, Interpolation::Tcp);
  EXPECT_EQ(shipped("linuxcnc-xyzc").rotary.size(), 1u);
}

TEST(Machine, MissingFileIsAnIoErrorNamingTheFile) {
  try {
    read_machine("/nonexistent/dir/nosuch-machine.toml");
    FAIL();
  } catch (const core::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nosuch-machine.toml"), std::string::npos);
  }
}

TEST(Machine, UnknownKeyIsLocated) {
  const auto ds = problems_of(replaced(valid_text(), "safe_z_mm = 120.0", "safe_z_mm = 120.0\nsafe_zz = 3"));
  const auto* d = find_key(ds, "machine.safe_zz");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->file, "bad.toml");
  EXPECT_GT(d->line, 0);
  EXPECT_NE(d->message.find("unknown key"), std::string::npos);
}

TEST(Machine, WrongTypeIsLocated) {
  const auto ds = problems_of(replaced(valid_text(), "min_mm = -250.0", "min_mm = \"low\""));
  const auto* d = find_key(ds, "axes.X.min_mm");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->value, "\"low\"");
  EXPECT_NE(d->message.find("number"), std::string::npos);
}

TEST(Machine, ZeroRotaryDirectionIsRejected) {
  const auto ds = problems_of(replaced(valid_text(), "direction = [1.0, 0.0, 0.0]", "direction = [0.0, 0.0, 0.0]"));
  const auto* d = find_key(ds, "rotary.A.direction");
  ASSERT_NE(d, nullptr);
  EXPECT_NE(d->message.find("zero"), std::string::npos);
  EXPECT_GT(d->line, 0);
}

TEST(Machine, LimitsMinNotBelowMaxAndMissingKeysAllReportedTogether) {
  std::string text = replaced(valid_text(), "min_deg = -100.0", "min_deg = 100.0");
  text = replaced(text, "interpolation = \"joint\"\n", "");
  text = replaced(text, "sign = 1\n", "sign = 2\n");
  const auto ds = problems_of(text);
  EXPECT_NE(find_key(ds, "rotary.A.min_deg"), nullptr);
  EXPECT_NE(find_key(ds, "machine.interpolation"), nullptr);
  EXPECT_NE(find_key(ds, "rotary.A.sign"), nullptr);
  EXPECT_GE(ds.size(), 3u);
}

TEST(Machine, BrokenTomlNamesTheLine) {
  const auto ds = problems_of("[machine\nname = 1\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].line, 1);
}

}  // namespace
}  // namespace helicam::post
