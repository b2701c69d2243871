#include "helicam/job/report_json.hpp"

#include <gtest/gtest.h>

#include "helicam/job/job_file.hpp"

namespace helicam::job {
namespace {

TEST(ReportJson, DesignSummaryHasEveryDocumentedField) {
  const Job job = parse_job("[design]\nU = 2\nz_E = 40\nlambda = 0.7\nh_mm = 6\nR_f_mm = 30\nR_a_mm = 45\n", "d2");
  const nlohmann::json j = to_json(drive::summarize(job.design));
  for (const char* key : {"U", "z_E", "z_O", "lambda", "pitches_mm_per_rad", "ratios", "angles_deg",
                          "product_rule_max_rel_error", "meshing", "slot_wall_mm", "jam_margin_deg",
                          "velocity_jump_mm_per_rad"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["z_O"], 38);
  EXPECT_NEAR(j["pitches_mm_per_rad"]["W2"].get<double>(), 6.3662, 1e-4);
  EXPECT_DOUBLE_EQ(j["ratios"]["gear_fixed"].get<double>(), -19.0);
  ASSERT_EQ(j["angles_deg"].size(), 3u);
  EXPECT_NEAR(j["angles_deg"][0]["alpha2"].get<double>(), 13.26, 0.005);
  EXPECT_NEAR(j["angles_deg"][2]["theta1"].get<double>(), 3.47, 0.005);
  EXPECT_LT(j["meshing"]["max_tooth_length_variation_mm"].get<double>(), 1e-9);
  EXPECT_NEAR(j["meshing"]["mean_teeth_on_working_flank"].get<double>(), 26.6, 0.02);
  EXPECT_NEAR(j["slot_wall_mm"]["R_f"].get<double>(), 0.248, 0.0005);
}

}  // namespace
}  // namespace helicam::job
