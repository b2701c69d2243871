#include "helicam/job/job_file.hpp"

#include <gtest/gtest.h>

#include <string>

#include "helicam/core/error.hpp"

namespace helicam::job {
namespace {

const std::string kD2 = R"([design]
U = 2
z_E = 40
lambda = 0.7
h_mm = 6
R_f_mm = 30.0
R_a_mm = 45.0
)";

/// The diagnostics parse_job throws for a text that must be rejected.
std::vector<core::Diagnostic> rejected(const std::string& text) {
  try {
    (void)parse_job(text, "job.toml");
  } catch (const core::InvalidInput& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

TEST(JobFile, ReadsTheDesignWithDefaults) {
  const Job job = parse_job(kD2, "d2.toml");
  EXPECT_EQ(job.source, "d2.toml");
  EXPECT_EQ(job.design.U, 2);
  EXPECT_EQ(job.design.z_O, 38);
  EXPECT_DOUBLE_EQ(job.design.lambda, 0.7);
  EXPECT_DOUBLE_EQ(job.design.h_mm, 6.0);  // an integer where a number is expected is fine
  EXPECT_DOUBLE_EQ(job.design.friction_coefficient, 0.1);
  EXPECT_EQ(job.design.hand, drive::FrontHand::Mirrored);
}

TEST(JobFile, ReadsOptionalKeys) {
  const Job job = parse_job(kD2 + "hand = \"literal\"\ntooth_width_deg = 8\nfriction_coefficient = 0.05\n", "j.toml");
  EXPECT_EQ(job.design.hand, drive::FrontHand::Literal);
  EXPECT_EQ(job.design.z_O, 42);
  EXPECT_NEAR(job.design.tooth_width_rad, 8.0 * 3.14159265358979 / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(job.design.friction_coefficient, 0.05);
}

TEST(JobFile, ProblemsNameFileLineKeyValue) {
  const auto ds = rejected("[design]\nU = 2\nz_E = 40\nlambda = 1.25\nh_mm = 6\nR_f_mm = 30\nR_a_mm = 45\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].file, "job.toml");
  EXPECT_EQ(ds[0].key, "design.lambda");
  EXPECT_EQ(ds[0].line, 4);
  EXPECT_EQ(ds[0].column, 10);
  EXPECT_EQ(ds[0].value, "1.25");
  EXPECT_EQ(core::format(ds[0]), "job.toml:4:10: design.lambda = 1.25: must be in the open interval (0, 1)");
}

TEST(JobFile, UnknownKeysAndWrongTypesAreReportedWithTheRest) {
  const auto ds = rejected(R"([design]
U = "two"
z_E = 40
lambda = 0.7
lamda = 0.7
h_mm = -6
R_f_mm = 30
R_a_mm = 45
[tool]
radius_mm = 1
)");
  ASSERT_EQ(ds.size(), 4u);
  std::vector<std::string> keys;
  for (const auto& d : ds) keys.push_back(d.key);
  EXPECT_NE(std::find(keys.begin(), keys.end(), "tool"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "design.lamda"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "design.U"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "design.h_mm"), keys.end());
  // U failed to read: no cascade of "missing U" or "z_E must exceed U".
  for (const auto& d : ds) EXPECT_EQ(d.message.find("missing"), std::string::npos) << core::format(d);
}

TEST(JobFile, SyntaxErrorsCarryTheirPosition) {
  const auto ds = rejected("[design]\nU = 2\nU = 3\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].line, 3);
  EXPECT_NE(ds[0].message.find("not valid TOML"), std::string::npos);
}

TEST(JobFile, EmptyOrMissingDesign) {
  EXPECT_EQ(rejected("").at(0).key, "design");
  EXPECT_EQ(rejected("design = 3\n").at(0).message, "must be a table ([design])");
}

TEST(JobFile, MissingKeysPointAtTheTable) {
  const auto ds = rejected("\n[design]\nU = 2\n");
  ASSERT_EQ(ds.size(), 5u);
  for (const auto& d : ds) {
    EXPECT_EQ(d.line, 2);
    EXPECT_EQ(d.message.rfind("missing", 0), 0u);
  }
}

TEST(JobFile, MissingFileIsAnIoError) {
  EXPECT_THROW((void)read_job_file("/nonexistent/job.toml"), core::IoError);
}

TEST(JobFile, NonUtf8IsRejectedNotCrashed) {
  const auto ds = rejected(std::string("[design]\nU = 2\nname = \"\xff\xfe\"\n"));
  ASSERT_FALSE(ds.empty());
  EXPECT_EQ(ds[0].line, 3);
}

}  // namespace
}  // namespace helicam::job

namespace helicam::job {
namespace {

TEST(JobFile, PartsTable) {
  const Job job = parse_job(kD2 + "[parts]\ngear_crest_truncation_mm = 0.25\ntooth_body_mm = 12\n", "j.toml");
  EXPECT_DOUBLE_EQ(job.parts.gear_crest_truncation_mm, 0.25);
  EXPECT_DOUBLE_EQ(job.parts.tooth_body_mm, 12.0);
  EXPECT_DOUBLE_EQ(job.parts.cam_base_mm, 10.0);
  const auto ds = rejected(kD2 + "[parts]\ngear_crest_truncation_mm = 7\ncam_bas_mm = 3\n");
  ASSERT_EQ(ds.size(), 2u);
  EXPECT_EQ(ds[0].key, "parts.cam_bas_mm");
  EXPECT_EQ(ds[1].key, "parts.gear_crest_truncation_mm");
  EXPECT_EQ(ds[1].line, 9);
  EXPECT_EQ(ds[1].value, "7");
}

}  // namespace
}  // namespace helicam::job
