#include "helicam/job/job_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <string>

#include "helicam/core/error.hpp"
#include "helicam/core/units.hpp"
#include "helicam/job/setup_sheet.hpp"
#include "helicam/job/tool_table.hpp"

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

TEST(JobFile, MissingFileIsInvalidInputNamingIt) {
  try {
    (void)read_job_file("/nonexistent/job.toml");
    FAIL() << "no exception";
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(core::format(e.diagnostics().at(0)), "/nonexistent/job.toml: no such job file");
  }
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

namespace helicam::job {
namespace {

const std::string kTools = R"(
[[tool]]
name = "ball1"
radius_mm = 1.0
taper_angle_deg = 2
holder = [{length_mm = 30, radius_bottom_mm = 10, radius_top_mm = 12}]

[[operation]]
name = "cam_finish"
part = "wave_generator"
tool = "ball1"
strategy = "radial"
ordering = "oneway"
flanks = "working"
scallop_mm = 0.003
axis = "lead_tilt"
lead_deg = 3
feed_mm_per_min = 800
)";

TEST(JobFile, ToolsAndOperations) {
  const Job job = parse_job(kD2 + kTools, "j.toml");
  ASSERT_EQ(job.tools.size(), 1u);
  EXPECT_EQ(job.tools[0].name, "ball1");
  EXPECT_NEAR(job.tools[0].tool.taper_angle_rad, 2.0 * core::pi / 180.0, 1e-15);
  ASSERT_EQ(job.tools[0].tool.holder.size(), 1u);
  EXPECT_DOUBLE_EQ(job.tools[0].tool.holder[0].radius_top_mm, 12.0);
  ASSERT_EQ(job.operations.size(), 1u);
  const Operation& op = job.operations[0];
  EXPECT_EQ(op.part, surface::PartKind::WaveGenerator);
  EXPECT_EQ(op.plan.strategy, toolpath::Strategy::Radial);
  EXPECT_EQ(op.plan.ordering, toolpath::Ordering::OneWay);
  EXPECT_EQ(op.plan.flanks, toolpath::FlankSelection::Working);
  EXPECT_DOUBLE_EQ(op.plan.scallop_mm, 0.003);
  EXPECT_EQ(op.axis, AxisChoice::LeadTilt);
  ASSERT_TRUE(std::holds_alternative<toolpath::LeadTilt>(op.plan.axis));
  EXPECT_NEAR(std::get<toolpath::LeadTilt>(op.plan.axis).lead_rad, 3.0 * core::pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(op.feed_mm_per_min, 800.0);
  EXPECT_EQ(&job.tool_of(op), &job.tools[0].tool);
}

TEST(JobFile, BadToolsAndOperationsNameTheKey) {
  const std::string text = kD2 + R"(
[[tool]]
name = "ball1"
radius_mm = -1.0

[[operation]]
name = "op"
part = "gear"
tool = "ball2"
strategy = "spiral"
chord_tolerance_mm = 0
)";
  const auto ds = rejected(text);
  std::vector<std::string> keys;
  for (const auto& d : ds) keys.push_back(d.key);
  for (const char* key : {"tool[0].radius_mm", "operation[0].part", "operation[0].tool", "operation[0].strategy"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
  }
  for (const auto& d : ds) EXPECT_GT(d.line, 0) << core::format(d);
}

TEST(JobFile, PlannerChecksAreLocatedInTheOperation) {
  const std::string text = kD2 + "[[tool]]\nname = \"t\"\nradius_mm = 1\n[[operation]]\nname = \"o\"\n"
                                 "part = \"end_face_gear\"\ntool = \"t\"\nchord_tolerance_mm = 0\n";
  const auto ds = rejected(text);
  ASSERT_FALSE(ds.empty());
  EXPECT_EQ(ds[0].key, "operation[0].chord_tolerance_mm");
  EXPECT_EQ(ds[0].line, 15);
}

}  // namespace
}  // namespace helicam::job

namespace helicam::job {
namespace {

TEST(JobFile, ToolTooLargeForTheRootsIsRejectedBeforePlanning) {
  const std::string text = kD2 + "[[tool]]\nname = \"big\"\nradius_mm = 5\n[[operation]]\nname = \"o\"\n"
                                 "part = \"end_face_gear\"\ntool = \"big\"\n";
  const auto ds = rejected(text);
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].key, "operation[0].tool");
  EXPECT_EQ(ds[0].line, 14);
  EXPECT_NE(ds[0].message.find("cannot cut 80 of the selected flanks"), std::string::npos) << ds[0].message;
  EXPECT_NE(ds[0].message.find("allowed: radius_mm <"), std::string::npos) << ds[0].message;
}

}  // namespace
}  // namespace helicam::job

namespace helicam::job {
namespace {

/// A [[tool]] named "t" of radius 3 mm with the extra lines `keys`, after the design.
std::string tool_job(const std::string& keys) {
  return kD2 + "[[tool]]\nname = \"t\"\nradius_mm = 3.0\n" + keys;
}

/// The only diagnostic of a job that must be rejected.
core::Diagnostic only_problem(const std::string& text) {
  const auto ds = rejected(text);
  if (ds.size() != 1u) {
    std::string all;
    for (const auto& d : ds) all += core::format(d) + "\n";
    ADD_FAILURE() << ds.size() << " problems:\n" << all;
    return ds.empty() ? core::Diagnostic{} : ds.front();
  }
  return ds.front();
}

TEST(JobFile, ToolShapes) {
  const Job ball = parse_job(tool_job(""), "j.toml");
  EXPECT_EQ(ball.tools[0].tool.shape, toolpath::ToolShape::Ball);  // the default
  EXPECT_EQ(ball.tools[0].tool.corner_radius_mm, 0.0);
  EXPECT_EQ(parse_job(tool_job("shape = \"ball\"\n"), "j.toml").tools[0].tool.shape, toolpath::ToolShape::Ball);
  const Job flat = parse_job(tool_job("shape = \"flat\"\n"), "j.toml");
  EXPECT_EQ(flat.tools[0].tool.shape, toolpath::ToolShape::Flat);
  EXPECT_EQ(toolpath::corner_radius_of(flat.tools[0].tool), 0.0);
  const Job bull = parse_job(tool_job("shape = \"bull\"\ncorner_radius_mm = 0.5\n"), "j.toml");
  EXPECT_EQ(bull.tools[0].tool.shape, toolpath::ToolShape::Bull);
  EXPECT_EQ(bull.tools[0].tool.corner_radius_mm, 0.5);
  // --set reaches the new keys too.
  const Job set = parse_job(tool_job(""), "j.toml",
                            {{"tool.t.shape", "bull", "--set"}, {"tool.t.corner_radius_mm", "1.25", "--set"}});
  EXPECT_EQ(set.tools[0].tool.shape, toolpath::ToolShape::Bull);
  EXPECT_EQ(set.tools[0].tool.corner_radius_mm, 1.25);
}

TEST(JobFile, BadToolShapesNameTheKeyAndValue) {
  struct Case {
    std::string keys;
    std::string key;
    int line;
    std::string value;
    std::vector<std::string> says;
  };
  // The [[tool]] table starts at line 8; its extra keys from line 11.
  const std::vector<Case> cases = {
      {"shape = \"round\"\n", "tool[0].shape", 11, "\"round\"", {"\"ball\", \"flat\", \"bull\""}},
      {"shape = 1\n", "tool[0].shape", 11, "1", {"\"ball\", \"flat\", \"bull\""}},
      {"shape = \"bull\"\n", "tool[0].corner_radius_mm", 8, "", {"missing", "corner radius of a bull nose"}},
      {"shape = \"flat\"\ncorner_radius_mm = 0.5\n", "tool[0].corner_radius_mm", 12, "0.5",
       {"applies only with shape = \"bull\"", "flat end's corner radius is 0"}},
      {"corner_radius_mm = 0.5\n", "tool[0].corner_radius_mm", 11, "0.5",
       {"applies only with shape = \"bull\"", "ball end's corner radius is its radius_mm"}},
      {"shape = \"bull\"\ncorner_radius_mm = 3.0\n", "tool[0].corner_radius_mm", 12, "3.0", {"< radius_mm = 3"}},
      {"shape = \"bull\"\ncorner_radius_mm = 4\n", "tool[0].corner_radius_mm", 12, "4", {"< radius_mm = 3"}},
      {"shape = \"bull\"\ncorner_radius_mm = 0\n", "tool[0].corner_radius_mm", 12, "0", {"> 0"}},
      {"shape = \"bull\"\ncorner_radius_mm = 1e308\n", "tool[0].corner_radius_mm", 12, "1e308", {"at most 1000 mm"}},
      {"shape = \"bull\"\ncorner_radius_mm = nan\n", "tool[0].corner_radius_mm", 12, "nan", {"finite"}},
      {"shape = \"bull\"\ncorner_radius_mm = \"1\"\n", "tool[0].corner_radius_mm", 12, "\"1\"", {"must be a number"}},
      {"shape = \"flat\"\ntaper_angle_deg = 5\n", "tool[0].taper_angle_deg", 12, "5",
       {"only a ball end mill can be tapered"}},
      {"shape = \"bull\"\ncorner_radius_mm = 1\nflute_length_mm = 0.5\n", "tool[0].flute_length_mm", 13, "0.5",
       {"corner_radius_mm = 1"}},
  };
  for (const Case& c : cases) {
    const core::Diagnostic d = only_problem(tool_job(c.keys));
    EXPECT_EQ(d.file, "job.toml") << c.keys;
    EXPECT_EQ(d.key, c.key) << c.keys;
    EXPECT_EQ(d.line, c.line) << c.keys;
    EXPECT_EQ(d.value, c.value) << c.keys;
    for (const std::string& s : c.says) EXPECT_NE(d.message.find(s), std::string::npos) << s << "\n" << d.message;
  }
}

TEST(JobFile, OperationsRefuseAToolThatIsNotABall) {
  for (const std::string& shape : {std::string("shape = \"flat\"\n"), std::string("shape = \"bull\"\ncorner_radius_mm = 1\n")}) {
    const std::string name = shape.find("flat") != std::string::npos ? "flat" : "bull";
    const core::Diagnostic d = only_problem(tool_job(shape) + "[[operation]]\nname = \"o\"\npart = \"end_face_gear\"\n"
                                                              "tool = \"t\"\ngouge_tolerance_mm = 0.001\n");
    EXPECT_EQ(d.key, "operation[0].tool");
    EXPECT_EQ(d.value, "\"t\"");
    EXPECT_GT(d.line, 0);
    for (const std::string& s : {"tool \"t\" has shape = \"" + name + "\"", std::string("ball contacts"),
                                 std::string("allowed: a [[tool]] with shape = \"ball\", or kind = \"rough\"")}) {
      EXPECT_NE(d.message.find(s), std::string::npos) << s << "\n" << d.message;
    }
  }
}

const std::string kCamBlank = "[[stock]]\npart = \"wave_generator\"\nkind = \"annulus\"\nr_inner_mm = 28\n"
                              "r_outer_mm = 47\nz_min_mm = -10\nz_max_mm = 7\n";

/// A roughing of the cam with tool "t" and the extra lines `keys`.
std::string rough_job(const std::string& tool_keys, const std::string& keys, bool blank = true) {
  return tool_job(tool_keys) + "[[operation]]\nname = \"r\"\nkind = \"rough\"\npart = \"wave_generator\"\n"
                               "tool = \"t\"\n" + keys + (blank ? kCamBlank : "");
}

TEST(JobFile, RoughingOperationsTakeAnyEndAndTheirOwnKeys) {
  const Job job = parse_job(rough_job("shape = \"flat\"\n", "stepdown_mm = 1.5\nstepover_mm = 2\n"
                                                              "stock_to_leave_mm = 0.3\nentry_clearance_mm = 2\n"
                                                              "chord_tolerance_mm = 0.002\nmax_plunge_mm = 0.3\n"),
                            "j.toml");
  ASSERT_EQ(job.operations.size(), 1u);
  const Operation& op = job.operations[0];
  EXPECT_EQ(op.kind, OperationKind::Rough);
  EXPECT_EQ(op.rough.stepdown_mm, 1.5);
  EXPECT_EQ(op.rough.stepover_mm, 2.0);
  EXPECT_EQ(op.rough.stock_to_leave_mm, 0.3);
  EXPECT_EQ(op.rough.entry_clearance_mm, 2.0);
  EXPECT_EQ(op.rough.chord_tolerance_mm, 0.002);
  EXPECT_EQ(op.check.stock_to_leave_mm, 0.3);  // checked against the target
  EXPECT_EQ(op.max_plunge_mm, 0.3);
  EXPECT_EQ(op.check.gouge_tolerance_mm, kDefaultRoughGougeTolerance_mm);
  EXPECT_EQ(op.machine.name, "linuxcnc-xyzc");  // the tool along the part axis: the 4-axis machine
  EXPECT_EQ(op.simulation.cell_mm, kDefaultRoughCell_mm);
  const Job defaults = parse_job(rough_job("shape = \"bull\"\ncorner_radius_mm = 1\n", ""), "j.toml");
  EXPECT_EQ(defaults.operations[0].rough.chord_tolerance_mm, kDefaultRoughChordTolerance_mm);
  EXPECT_EQ(defaults.operations[0].rough.stepdown_mm, toolpath::RoughOptions{}.stepdown_mm);
  EXPECT_EQ(parse_job(kD2 + kTools, "j.toml").operations[0].kind, OperationKind::Finish);  // the default kind
}

std::string semi_job(const std::string& tool_keys, const std::string& keys) {
  return tool_job(tool_keys) + "[[operation]]\nname = \"s\"\nkind = \"semi_finish\"\npart = \"wave_generator\"\n"
                               "tool = \"t\"\n" + keys;
}

TEST(JobFile, SemiFinishingTakesTheFinishingKeysAndItsStockToLeave) {
  const Job job = parse_job(semi_job("", "stock_to_leave_mm = 0.08\nscallop_mm = 0.015\nr_min_mm = 35\n"), "j.toml");
  ASSERT_EQ(job.operations.size(), 1u);
  const Operation& op = job.operations[0];
  EXPECT_EQ(op.kind, OperationKind::SemiFinish);
  EXPECT_EQ(operation_kind_name(op.kind), "semi_finish");
  EXPECT_EQ(op.check.stock_to_leave_mm, 0.08);  // planned and checked against the design offset by it
  EXPECT_EQ(op.plan.scallop_mm, 0.015);
  EXPECT_EQ(op.plan.r_min_mm, 35.0);
  const Job defaults = parse_job(semi_job("", ""), "j.toml");
  const Operation& d = defaults.operations[0];
  EXPECT_EQ(d.check.stock_to_leave_mm, kDefaultSemiStock_mm);
  EXPECT_EQ(d.plan.scallop_mm, kDefaultSemiScallop_mm);
  EXPECT_EQ(d.plan.chord_tolerance_mm, kDefaultSemiChordTolerance_mm);
  EXPECT_EQ(d.check.gouge_tolerance_mm, kDefaultSemiGougeTolerance_mm);
  EXPECT_EQ(d.post_tolerance_mm, 0.5 * kDefaultSemiGougeTolerance_mm);
  EXPECT_EQ(d.simulation.cell_mm, kDefaultRoughCell_mm);  // measured against its target, as a roughing
  // A finishing leaves no stock.
  EXPECT_EQ(parse_job(kD2 + kTools, "j.toml").operations[0].check.stock_to_leave_mm, 0.0);
}

TEST(JobFile, AToothEndIsRoughedFromItsSectorBlankWithItsRampAndSideClearance) {
  const std::string blank = "[[stock]]\npart = \"tooth_rear_end\"\nkind = \"annulus\"\nr_inner_mm = 29\n"
                            "r_outer_mm = 46\nz_min_mm = -30\nz_max_mm = 1\n";
  const std::string op = "[[operation]]\nname = \"r\"\nkind = \"rough\"\npart = \"tooth_rear_end\"\ntool = \"t\"\n";
  const Job job = parse_job(tool_job("shape = \"flat\"\n") + op + "ramp_angle_deg = 5\nside_clearance_mm = 1.5\n" + blank,
                            "j.toml");
  ASSERT_EQ(job.operations.size(), 1u);
  EXPECT_EQ(job.operations[0].part, surface::PartKind::ToothRearEnd);
  EXPECT_DOUBLE_EQ(job.operations[0].rough.ramp_angle_rad, core::deg_to_rad(5.0));
  EXPECT_EQ(job.operations[0].rough.side_clearance_mm, 1.5);
  ASSERT_NE(job.stock_of(surface::PartKind::ToothRearEnd), nullptr);
  const Job defaults = parse_job(tool_job("shape = \"flat\"\n") + op + blank, "j.toml");
  EXPECT_EQ(defaults.operations[0].rough.ramp_angle_rad, toolpath::RoughOptions{}.ramp_angle_rad);
  EXPECT_EQ(defaults.operations[0].rough.side_clearance_mm, toolpath::RoughOptions{}.side_clearance_mm);
  // Out of range: the file, line, key, value and what is allowed; the roughing still needs its tooth end's blank.
  struct Case {
    std::string keys;
    std::string key;
    std::string value;
    std::string says;
  };
  for (const Case& c : {Case{"ramp_angle_deg = 60\n", "operation[0].ramp_angle_deg", "60", "from 0.01 to 45 deg"},
                        Case{"side_clearance_mm = 0\n", "operation[0].side_clearance_mm", "0", "from 1e-06 to 1000 mm"}}) {
    const std::vector<core::Diagnostic> ds = rejected(tool_job("shape = \"flat\"\n") + op + c.keys + blank);
    const auto it = std::find_if(ds.begin(), ds.end(), [&](const core::Diagnostic& d) { return d.key == c.key; });
    ASSERT_NE(it, ds.end()) << c.key;
    EXPECT_EQ(it->file, "job.toml");
    EXPECT_GT(it->line, 0);
    EXPECT_EQ(it->value, c.value);
    EXPECT_NE(it->message.find(c.says), std::string::npos) << it->message;
  }
  const std::vector<core::Diagnostic> none = rejected(tool_job("shape = \"flat\"\n") + op);
  ASSERT_FALSE(none.empty());
  EXPECT_EQ(none.front().key, "operation[0].part");
  EXPECT_NE(none.front().message.find("add a [[stock]] with part = \"tooth_rear_end\""), std::string::npos);
}

TEST(JobFile, RoughingAndFinishingKeysAreRefusedOnTheOtherKindAndARoughingNeedsItsBlank) {
  struct Case {
    std::string text;
    std::string key;
    std::string says;
  };
  const std::vector<Case> cases = {
      {rough_job("", "scallop_mm = 0.002\n"), "operation[0].scallop_mm", "applies only with kind = \"finish\""},
      {rough_job("", "axis = \"auto\"\n"), "operation[0].axis", "applies only with kind = \"finish\""},
      {rough_job("", "verify_allowance_mm = 0.1\n"), "operation[0].verify_allowance_mm",
       "applies only with kind = \"finish\""},
      {rough_job("", "stepdown_mm = 0\n"), "operation[0].stepdown_mm", "from 1e-06 to 10000 mm"},
      {rough_job("", "stepover_fraction = 1.5\n"), "operation[0].stepover_fraction", "from 1e-06 to 1 "},
      {rough_job("", "stock_to_leave_mm = -1\n"), "operation[0].stock_to_leave_mm", "from 0 to 100 mm"},
      {rough_job("", "max_plunge_mm = -1\n"), "operation[0].max_plunge_mm", "from 0 to 100 mm"},
      {semi_job("", "max_plunge_mm = 1\n"), "operation[0].max_plunge_mm", "applies only with kind = \"rough\""},
      {tool_job("") + "[[operation]]\nname = \"r\"\nkind = \"semi\"\npart = \"wave_generator\"\ntool = \"t\"\n",
       "operation[0].kind", "\"finish\", \"rough\""},
      {rough_job("", "", false), "operation[0].part", "add a [[stock]] with part = \"wave_generator\""},
      {semi_job("", "stepdown_mm = 1\n"), "operation[0].stepdown_mm", "applies only with kind = \"rough\""},
      {semi_job("", "stock_to_leave_mm = 0\n"), "operation[0].stock_to_leave_mm", "from 1e-06 to 100 mm"},
      {semi_job("shape = \"flat\"\n", ""), "operation[0].tool", "a semi-finishing operation"},
      {tool_job("") + "[[operation]]\nname = \"f\"\npart = \"wave_generator\"\ntool = \"t\"\nstock_to_leave_mm = 0.1\n",
       "operation[0].stock_to_leave_mm", "a finishing leaves none; allowed with kind = \"rough\" or \"semi_finish\""},
      {tool_job("") + "[[operation]]\nname = \"f\"\npart = \"wave_generator\"\ntool = \"t\"\nstepdown_mm = 1\n",
       "operation[0].stepdown_mm", "applies only with kind = \"rough\""},
  };
  for (const Case& c : cases) {
    const std::vector<core::Diagnostic> ds = rejected(c.text);
    ASSERT_FALSE(ds.empty()) << c.key;
    const auto it = std::find_if(ds.begin(), ds.end(), [&](const core::Diagnostic& d) { return d.key == c.key; });
    ASSERT_NE(it, ds.end()) << c.key << ": " << core::format(ds.front());
    EXPECT_GT(it->line, 0) << c.key;
    EXPECT_NE(it->message.find(c.says), std::string::npos) << c.says << "\n" << it->message;
  }
}

TEST(JobFile, ToolTableHeaderAndReportDescribeEachShape) {
  // A flat or bull end cannot be given to an operation yet: the job's operation is added here.
  const auto with_operation = [](const std::string& keys) {
    Job job = parse_job(tool_job(keys), "j.toml");
    Operation op;
    op.name = "o";
    op.tool = "t";
    op.tool_number = 2;
    job.operations.push_back(op);
    return job;
  };
  struct Case {
    std::string keys;
    std::string shape;
    std::string text;
    double corner_mm;
  };
  const std::vector<Case> cases = {
      {"", "ball", "ball end mill R 3 mm", 3.0},
      {"taper_angle_deg = 5\nneck_radius_mm = 2\n", "ball", "tapered ball end mill R 3 mm, taper 5 deg", 3.0},
      {"shape = \"flat\"\n", "flat", "flat end mill R 3 mm", 0.0},
      {"shape = \"bull\"\ncorner_radius_mm = 0.5\n", "bull", "bull nose end mill R 3 mm, corner r 0.5 mm", 0.5},
  };
  for (const Case& c : cases) {
    const Job job = with_operation(c.keys);
    EXPECT_EQ(tool_shape(job.tools[0].tool), c.text);
    const std::vector<post::ToolTableEntry> table = tool_table_entries(job, [](std::size_t) { return true; });
    ASSERT_EQ(table.size(), 1u);
    EXPECT_EQ(table[0].number, 2);
    EXPECT_EQ(table[0].diameter_mm, 6.0);
    EXPECT_EQ(table[0].comment, "t " + c.text);
    EXPECT_EQ(tool_description(job, job.operations[0]).rfind("T2 t: " + c.text + ", flutes 6 mm,", 0), 0u)
        << tool_description(job, job.operations[0]);
    const nlohmann::json tools = tools_json(job);
    ASSERT_EQ(tools.size(), 1u);
    EXPECT_EQ(tools[0]["shape"], c.shape);
    EXPECT_EQ(tools[0]["description"], c.text);
    EXPECT_EQ(tools[0]["radius_mm"], 3.0);
    EXPECT_EQ(tools[0]["corner_radius_mm"], c.corner_mm);
    EXPECT_EQ(tools[0]["numbers"], nlohmann::json::array({2}));
  }
}

}  // namespace
}  // namespace helicam::job
