// Sweeps, batch expansion, shards and job-file overrides.

#include <gtest/gtest.h>

#include "helicam/core/error.hpp"
#include "helicam/job/job_file.hpp"
#include "helicam/job/sweep.hpp"

namespace {

using helicam::core::InvalidInput;
using namespace helicam::job;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return helicam::core::format(e.diagnostics().at(0));
  }
  return "";
}

TEST(Sweep, RangeIncludesBothEndsWithTheSpecsDecimals) {
  const Sweep s = parse_sweep("design.lambda=0.5:0.8:0.05");
  EXPECT_EQ(s.key, "design.lambda");
  EXPECT_EQ(s.values, (std::vector<std::string>{"0.5", "0.55", "0.6", "0.65", "0.7", "0.75", "0.8"}));
  EXPECT_EQ(parse_sweep("design.z_E=40:160:40").values, (std::vector<std::string>{"40", "80", "120", "160"}));
  EXPECT_EQ(parse_sweep("design.h_mm=5:6:0.5").values, (std::vector<std::string>{"5.0", "5.5", "6.0"}));
  EXPECT_EQ(parse_sweep("design.lambda=0.6:0.6:0.1").values, (std::vector<std::string>{"0.6"}));
}

TEST(Sweep, ListsKeepNumbersAndQuoteWords) {
  EXPECT_EQ(parse_sweep("design.lambda=0.6,0.7,1.0").values, (std::vector<std::string>{"0.6", "0.7", "1.0"}));
  EXPECT_EQ(parse_sweep("operation.cam.axis=fixed,bisector").values,
            (std::vector<std::string>{"\"fixed\"", "\"bisector\""}));
}

TEST(Sweep, MalformedSpecsNameTheOptionAndSayWhatIsAllowed) {
  EXPECT_NE(message_of([] { parse_sweep("design.lambda=0.8:0.5:0.1"); }).find("below START"), std::string::npos);
  EXPECT_NE(message_of([] { parse_sweep("design.lambda=0.8:0.5:0.1"); }).find("--sweep"), std::string::npos);
  EXPECT_NE(message_of([] { parse_sweep("design.lambda=0.5:0.8:0"); }).find("STEP must be > 0"), std::string::npos);
  EXPECT_NE(message_of([] { parse_sweep("design.lambda=0.5:0.8"); }).find("three numbers"), std::string::npos);
  EXPECT_NE(message_of([] { parse_sweep("design.lambda=0.5:nan:0.1"); }).find("finite"), std::string::npos);
  EXPECT_NE(message_of([] { parse_sweep("lambda"); }).find("KEY=START:STOP:STEP"), std::string::npos);
  EXPECT_NE(message_of([] { parse_sweep("design.lambda=0:1:1e-9"); }).find("at most"), std::string::npos);
  EXPECT_NE(message_of([] { parse_sweep("design.lambda=0.5,,0.6"); }).find("empty value"), std::string::npos);
}

TEST(Sweep, GridVariesTheFirstSweepSlowestAndNamesFolders) {
  const auto entries = expand_batch({"jobs/a.toml", "b.toml"},
                                    {parse_sweep("design.lambda=0.6,0.7"), parse_sweep("design.z_E=40,80,120")});
  ASSERT_EQ(entries.size(), 12u);
  EXPECT_EQ(entries[0].id, "0000-a-lambda=0.6-z_E=40");
  EXPECT_EQ(entries[1].id, "0001-a-lambda=0.6-z_E=80");
  EXPECT_EQ(entries[3].id, "0003-a-lambda=0.7-z_E=40");
  EXPECT_EQ(entries[6].id, "0006-b-lambda=0.6-z_E=40");
  EXPECT_EQ(entries[6].job_file, "b.toml");
  ASSERT_EQ(entries[5].overrides.size(), 2u);
  EXPECT_EQ(entries[5].overrides[0].value, "0.7");
  EXPECT_EQ(entries[5].overrides[1].value, "120");
  for (int i = 0; i < 12; ++i) EXPECT_EQ(entries[static_cast<std::size_t>(i)].index, i);
  EXPECT_THROW(expand_batch({}, {}), InvalidInput);
  EXPECT_THROW(expand_batch({"a.toml"}, {parse_sweep("design.lambda=0:1:0.001"), parse_sweep("design.z_E=1:100:1")}),
               InvalidInput);
}

TEST(Sweep, ShardsPartitionTheBatch) {
  const auto entries = expand_batch({"a.toml"}, {parse_sweep("design.lambda=0.5:0.8:0.05")});
  std::vector<int> seen(entries.size(), 0);
  for (int k = 1; k <= 3; ++k) {
    for (const auto& e : shard_entries(entries, parse_shard(std::to_string(k) + "/3"))) ++seen[static_cast<std::size_t>(e.index)];
  }
  for (int count : seen) EXPECT_EQ(count, 1);
  EXPECT_EQ(shard_entries(entries, parse_shard("1/3")).size(), 3u);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/2", "1/2/3", ""}) {
    EXPECT_THROW(parse_shard(bad), InvalidInput) << bad;
  }
}

constexpr const char* kJob = R"(
[design]
U = 2
z_E = 40
lambda = 0.7
h_mm = 6.0
R_f_mm = 30.0
R_a_mm = 45.0

[[tool]]
name = "ball3"
radius_mm = 3.0

[[operation]]
name = "cam"
part = "wave_generator"
tool = "ball3"
)";

TEST(Override, ReplacesDesignToolAndOperationKeys) {
  const Job job = parse_job(kJob, "job.toml",
                            {parse_override("design.lambda=0.6", "--set"), parse_override("design.z_O=38", "--set"),
                             parse_override("tool.ball3.radius_mm=2.5", "--set"),
                             parse_override("operation.cam.scallop_mm=0.004", "--set"),
                             parse_override("parts.cam_base_mm=12", "--set")});
  EXPECT_DOUBLE_EQ(job.design.lambda, 0.6);
  EXPECT_EQ(job.design.z_O, 38);
  EXPECT_DOUBLE_EQ(job.tools.at(0).tool.radius_mm, 2.5);
  EXPECT_DOUBLE_EQ(job.operations.at(0).plan.scallop_mm, 0.004);
  EXPECT_DOUBLE_EQ(job.parts.cam_base_mm, 12.0);
}

TEST(Override, BadKeysNameTheOptionAndTheAllowedKeys) {
  const auto set = [](const char* text) {
    return message_of([&] { parse_job(kJob, "job.toml", {parse_override(text, "--sweep")}); });
  };
  EXPECT_NE(set("design.lamda=0.6").find("--sweep: design.lamda = 0.6: unknown key; allowed in design: U, z_E"),
            std::string::npos)
      << set("design.lamda=0.6");
  EXPECT_NE(set("lambda=0.6").find("allowed keys: design.<key>"), std::string::npos);
  EXPECT_NE(set("operation.nope.scallop_mm=1").find("no [[operation]] named \"nope\"; its operations: \"cam\""),
            std::string::npos);
  EXPECT_NE(set("design.lambda=[0.6").find("not a value"), std::string::npos);
  // A bare word is a string, which a number key then rejects as the file reader does.
  EXPECT_NE(set("design.lambda=0.6.7").find("design.lambda"), std::string::npos);
  EXPECT_EQ(parse_job(kJob, "job.toml", {parse_override("operation.cam.axis=bisector", "--set")}).operations.at(0).axis,
            AxisChoice::Bisector);
  EXPECT_NE(set("tool.ball3.name=x").find("unknown key"), std::string::npos);
  EXPECT_THROW(parse_override("design.lambda", "--set"), InvalidInput);
  EXPECT_THROW(parse_override("=1", "--set"), InvalidInput);
}

TEST(Override, AnOutOfRangeValueSaysWhereItCameFrom) {
  const std::string m = message_of([] { parse_job(kJob, "job.toml", {parse_override("design.lambda=1.0", "--sweep")}); });
  EXPECT_NE(m.find("design.lambda"), std::string::npos) << m;
  EXPECT_NE(m.find("(set by --sweep design.lambda=1.0)"), std::string::npos) << m;
}

}  // namespace
