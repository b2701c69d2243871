// `helicam run` as a program: the files it writes, its table, its exit status.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using helicam::test::run_command;
using helicam::test::slurp;

const std::string kExe = HELICAM_EXE;
const std::string kSource = HELICAM_SOURCE_DIR;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("helicam-run-" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(RunCommand, WritesToolpathsGougeReportsAndTheReport) {
  const fs::path out = fresh_dir("small");
  const auto r = run_command(kExe + " run tests/data/run-small.toml --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* f : {"cam.toolpath.csv", "cam.gouge.json", "gear.toolpath.csv", "gear.gouge.json",
                        "tooth_front.toolpath.csv", "tooth_rear.toolpath.csv", "report.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 9);
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_TRUE(report["ok"].get<bool>());
  ASSERT_EQ(report["operations"].size(), 4u);
  for (const auto& op : report["operations"]) {
    EXPECT_TRUE(op["ok"].get<bool>()) << op.dump();
    EXPECT_GT(op["passes"].get<int>(), 2);
    EXPECT_GT(op["cut_length_mm"].get<double>(), 10.0);
    EXPECT_LE(op["worst_gouge_mm"].get<double>(), 0.5e-3);
    EXPECT_GT(op["machining_time_min"].get<double>(), 0.0);
  }
  EXPECT_NEAR(report["operations"][1]["max_root_residual_mm"].get<double>(), 0.8934, 1e-3);
  EXPECT_EQ(report["design"]["z_O"], 38);
  // The CSV: a header and one row per pose, as many as the report counts.
  std::ifstream csv(out / "cam.toolpath.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("pose,move,screw_angle_rad", 0), 0u);
  int rows = 0;
  int screws = 0;
  while (std::getline(csv, line)) {
    ++rows;
    screws += line.find(",screw,") != std::string::npos;
  }
  EXPECT_EQ(rows, report["operations"][0]["poses"].get<int>());
  EXPECT_EQ(screws, report["operations"][0]["screw_moves"].get<int>());
  EXPECT_GT(screws, 0);
  const auto gouge = nlohmann::json::parse(slurp(out / "gear.gouge.json"));
  EXPECT_TRUE(gouge["clean"].get<bool>());
  EXPECT_GT(gouge["poses_checked"].get<int>(), 100);
}

TEST(RunCommand, ACollidingShankFailsTheOperationWithItsReport) {
  const fs::path out = fresh_dir("collides");
  const auto r = run_command(kExe + " run tests/data/run-collides.toml --out " + out.string(), kSource);
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_NE(r.out.find("FAILED: collision: neck"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "gear_fixed.toolpath.csv"));  // no program for a path that collides
  const auto gouge = nlohmann::json::parse(slurp(out / "gear_fixed.gouge.json"));
  EXPECT_FALSE(gouge["clean"].get<bool>());
  EXPECT_EQ(gouge["worst_collision"]["body"], "neck");  // the slim cylinder right above the ball
  EXPECT_GT(gouge["collisions"].get<int>(), 0);
}

TEST(RunCommand, TheGrooveBisectorClearsTheSameShank) {
  const fs::path out = fresh_dir("bisector");
  const fs::path job = fresh_dir("bisector-job.toml");
  std::string text = slurp(fs::path(kSource) / "tests/data/run-collides.toml");
  text.replace(text.find("axis = \"fixed\""), 14, "axis = \"bisector\"");
  std::ofstream(job) << text;
  const auto r = run_command(kExe + " run " + job.string() + " --out " + out.string(), kSource);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "gear_fixed.toolpath.csv"));
}

TEST(RunCommand, AJobWithoutOperationsIsRejected) {
  const auto r = run_command(kExe + " run samples/d1.toml --out " + fresh_dir("none").string(), kSource);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no [[operation]]"), std::string::npos) << r.err;
}

}  // namespace
