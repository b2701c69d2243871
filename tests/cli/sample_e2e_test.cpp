// The bundled samples end to end, as README's first command runs them: `helicam run` on D1 and D2 writes
// every file its report lists, LinuxCNC's interpreter accepts every program, and the simulated cut of the
// cam holds the operation's limits.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using helicam::test::run_command;
using helicam::test::slurp;
using nlohmann::json;

const std::string kExe = HELICAM_EXE;
const std::string kSource = HELICAM_SOURCE_DIR;

class Sample : public ::testing::TestWithParam<std::string> {};

TEST_P(Sample, RunWritesWhatItReportsAndTheProgramsRunInLinuxCnc) {
  const std::string name = GetParam();
  const fs::path out = fs::temp_directory_path() / ("helicam-e2e-" + name);
  fs::remove_all(out);
  const auto r = run_command(kExe + " run samples/" + name + ".toml --set operation.cam_finish.verify=true --out " +
                                 out.string(),
                             kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("cam_finish"), std::string::npos);
  EXPECT_NE(r.out.find("simulated cut"), std::string::npos);
  const json report = json::parse(slurp(out / "report.json"));
  EXPECT_TRUE(report["ok"].get<bool>());
  EXPECT_EQ(report["design"]["lambda"], name == "d1" ? 0.5 : 0.7);
  // Every file the report lists is there, with the size it gives.
  std::size_t listed = 0;
  const auto check_files = [&](const json& files) {
    for (const json& f : files) {
      const fs::path file = out / f["path"].get<std::string>();
      ASSERT_TRUE(fs::is_regular_file(file)) << file;
      EXPECT_EQ(fs::file_size(file), f["bytes"].get<std::uintmax_t>()) << file;
      ++listed;
    }
  };
  check_files(report["files"]);
  ASSERT_EQ(report["operations"].size(), 2u);
  for (const json& op : report["operations"]) {
    check_files(op["files"]);
    EXPECT_TRUE(op["ok"].get<bool>()) << op.dump();
    EXPECT_GT(op["passes"].get<int>(), 10);
    EXPECT_GT(op["blocks"].get<int>(), 100);
    EXPECT_GT(op["machining_time_min"].get<double>(), 1.0);
    EXPECT_LE(op["worst_gouge_mm"].get<double>(), 0.5e-3);
    EXPECT_GT(op["min_band_fraction"].get<double>(), 0.5);
  }
  EXPECT_GT(listed, 8u);
  // The cam's simulated cut: no gouge beyond the tolerance, the scallop within its target (+ simulation error).
  const json& cam = report["operations"][0];
  ASSERT_TRUE(cam["verified"].get<bool>());
  EXPECT_LT(cam["simulated_max_gouge_mm"].get<double>(), 1e-3);
  EXPECT_LT(cam["simulated_max_scallop_mm"].get<double>(), 0.002 + 0.0002);
  EXPECT_GT(cam["simulated_max_scallop_mm"].get<double>(), 0.001);  // a real scallop, not an empty simulation
  const json deviation = json::parse(slurp(out / "cam_finish.deviation.json"));
  EXPECT_EQ(deviation["max_scallop_mm"], cam["simulated_max_scallop_mm"]);

  // Both programs through LinuxCNC's own interpreter.
  const fs::path scratch = out.string() + "-rs274";
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  std::ofstream(scratch / "tool.tbl") << "T1 P1 Z0 D1\n";
  for (const char* program : {"cam_finish.ngc", "gear_finish.ngc"}) {
    const auto rs = run_command("rs274 -t tool.tbl -g " + (out / program).string() + " canon.txt", scratch);
    EXPECT_EQ(rs.exit_code, 0) << program << rs.err;
    EXPECT_EQ(rs.err.find("rror"), std::string::npos) << program << rs.err;
    const std::string canon = slurp(scratch / "canon.txt");
    EXPECT_NE(canon.find("STRAIGHT_FEED"), std::string::npos) << program;
    EXPECT_NE(canon.find("PROGRAM_END"), std::string::npos) << program;
  }
}

INSTANTIATE_TEST_SUITE_P(Samples, Sample, ::testing::Values("d1", "d2"));

}  // namespace
