// The bundled samples end to end, as README's first command runs them: `helicam run` on D1 and D2 writes
// every file its report lists, LinuxCNC's interpreter accepts every program, the simulated cut of the
// cam holds the operation's limits, and the outputs are the golden ones: each program's bytes (SHA-256) and
// the report's figures to the digits `helicam run` prints them (D2: tests/data/golden/d2_outputs.txt, made
// from the program before the check was sped up; HELICAM_UPDATE_GOLDEN=1 rewrites it, for an intended change).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "../support/chromium.hpp"
#include "../support/cli_support.hpp"
#include "../support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using helicam::test::kExe;
using helicam::test::kSource;
using helicam::test::run_command;
using helicam::test::slurp;
using nlohmann::json;


/// What must not change: per operation its program's SHA-256 and size, and its figures as `helicam run` prints
/// them (passes, poses, blocks, cut, times, band, root residual, gouge, clearance; the simulated cut's gouge,
/// scallops, residual and uncut band, without the simulation's own run time).
std::string outputs_summary(const fs::path& out, const json& report) {
  std::string s;
  for (const json& op : report["operations"]) {
    const std::string name = op["name"].get<std::string>();
    for (const json& f : op["files"]) {
      const std::string path = f["path"].get<std::string>();
      const std::string ext = fs::path(path).extension().string();
      if (ext != ".ngc" && ext != ".nc" && ext != ".mpf" && ext != ".h") continue;
      const auto sum = run_command("sha256sum " + (out / path).string());
      EXPECT_EQ(sum.exit_code, 0) << sum.err;
      s += fmt::format("{} sha256 {} bytes {}\n", path, sum.out.substr(0, 64), f["bytes"].get<std::uintmax_t>());
    }
    const double clearance = op["min_body_clearance_mm"].is_number() ? op["min_body_clearance_mm"].get<double>() : -1.0;
    s += fmt::format("{} passes {} poses {} blocks {} arc_blocks {} cut {:.2f} m time {:.1f} min cycle {:.1f} min\n", name,
                     op["passes"].get<int>(), op["poses"].get<long>(), op["blocks"].get<long>(),
                     op["arc_blocks"].get<long>(), op["cut_length_mm"].get<double>() / 1000.0,
                     op["machining_time_min"].get<double>(), op["cycle_time_min"].get<double>());
    const std::string gouge = fmt::format("gouge {:.2f} um clearance {}", 1000.0 * std::max(0.0, op["worst_gouge_mm"].get<double>()),
                                          clearance >= 0.0 ? fmt::format("{:.3f} mm", clearance) : "clear");
    if (op["kind"] == "rough") {
      s += fmt::format("{} layers {} rings {} {} stock to leave {} mm\n", name, op["layers"].get<int>(),
                       op["rings"].get<int>(), gouge, op["stock_to_leave_mm"].get<double>());
    } else {
      s += fmt::format("{} band {:.0f}% residual {:.4f} mm {} scallop target {} mm stock to leave {} mm\n", name,
                       100.0 * op["min_band_fraction"].get<double>(), op["max_root_residual_mm"].get<double>(), gouge,
                       op["scallop_target_mm"].get<double>(), op["stock_to_leave_mm"].get<double>());
    }
    if (op["verified"].get<bool>() && op["kind"] != "finish") {
      s += fmt::format("{} simulated from {} below the target {:.3f} um most left {:.4f} mm mean left {:.4f} mm removed "
                       "{:.0f} mm3 air cut {:.1f}% depth of cut {:.3f} mm\n",
                       name, op["simulated_material_from"].get<std::string>(), 1e3 * op["simulated_max_gouge_mm"].get<double>(),
                       op["simulated_max_left_mm"].get<double>(), op["simulated_mean_left_mm"].get<double>(),
                       op["simulated_removed_mm3"].get<double>(), 100.0 * op["simulated_air_cut_fraction"].get<double>(),
                       op["simulated_max_axial_engagement_mm"].get<double>());
    } else if (op["verified"].get<bool>()) {
      s += fmt::format("{} simulated gouge {:.3f} um max scallop {:.3f} um mean scallop {:.3f} um residual {:.4f} mm "
                       "uncut {:.3f} mm2\n",
                       name, 1e3 * op["simulated_max_gouge_mm"].get<double>(), 1e3 * op["simulated_max_scallop_mm"].get<double>(),
                       1e3 * op["simulated_mean_scallop_mm"].get<double>(), op["simulated_root_residual_mm"].get<double>(),
                       op["simulated_uncut_band_area_mm2"].get<double>());
    }
  }
  return s;
}

class Sample : public ::testing::TestWithParam<std::string> {};

TEST_P(Sample, RunWritesWhatItReportsAndTheProgramsRunInLinuxCnc) {
  const std::string name = GetParam();
  const fs::path out = fs::temp_directory_path() / ("helicam-e2e-" + name);
  fs::remove_all(out);
  // D2 is the whole process: its cam is simulated from the blank through roughing, semi-finishing and finishing.
  const std::string verify = name == "d2" ? " --set operation.cam_rough.verify=true --set operation.cam_semi.verify=true"
                                            " --set operation.cam_finish.verify=true"
                                          : " --set operation.cam_finish.verify=true";
  const auto r = run_command(kExe + " run samples/" + name + ".toml" + verify + " --out " + out.string(), kSource);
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
  ASSERT_EQ(report["operations"].size(), name == "d2" ? 6u : 2u);
  for (const json& op : report["operations"]) {
    check_files(op["files"]);
    EXPECT_TRUE(op["ok"].get<bool>()) << op.dump();
    EXPECT_GT(op["passes"].get<int>(), 10);
    EXPECT_GT(op["blocks"].get<int>(), 100);
    EXPECT_GT(op["machining_time_min"].get<double>(), 1.0);
    EXPECT_EQ(op["gouge_events"].get<int>(), 0);
    if (op["kind"] != "rough") {
      EXPECT_GT(op["min_band_fraction"].get<double>(), 0.5);
    }
  }
  EXPECT_GT(listed, 8u);
  // The golden outputs (of D2, the sample scripts/sample.sh runs).
  if (name == "d2") {
    const fs::path golden = fs::path(kSource) / "tests/data/golden" / (name + "_outputs.txt");
    const std::string summary = outputs_summary(out, report);
    if (const char* update = std::getenv("HELICAM_UPDATE_GOLDEN"); update != nullptr && std::string(update) == "1") {
      fs::create_directories(golden.parent_path());
      std::ofstream(golden) << summary;
    }
    EXPECT_EQ(summary, slurp(golden)) << "the outputs differ from " << golden;
  }
  // The setup sheet: under 20 MB (what it draws is decimated), and it loads in chromium and draws its view.
  EXPECT_LT(fs::file_size(out / "report.html"), 20'000'000u);
  const helicam::test::PageLoad page = helicam::test::load_page(out / "report.html");
  EXPECT_EQ(page.exit_code, 0);
  for (const std::string& line : page.console) ADD_FAILURE() << "console: " << line;
  EXPECT_NE(page.dom.find("data-drawn=\"yes\""), std::string::npos);
  for (const json& op : report["operations"]) {
    EXPECT_NE(page.dom.find("<tr data-operation=\"" + op["name"].get<std::string>() + "\""), std::string::npos);
  }
  // The cam's simulated cut: no gouge beyond the tolerance, the scallop within its target (+ simulation error); for
  // D2 from the blank, on the material its roughing and semi-finishing left.
  const json& cam = report["operations"][name == "d2" ? 2 : 0];
  EXPECT_EQ(cam["name"], "cam_finish");
  ASSERT_EQ(report["parts"].size(), 1u);
  EXPECT_EQ(report["parts"][0]["begun_from"], name == "d2" ? "blank" : "design + verify_allowance_mm");
  EXPECT_EQ(report["parts"][0]["max_scallop_mm"], cam["simulated_max_scallop_mm"]);
  if (name == "d2") {
    EXPECT_EQ(cam["simulated_material_from"], "cam_semi");
    EXPECT_FALSE(cam["simulated_root_residual_capped"].get<bool>());  // measured on what the process left
    EXPECT_EQ(report["operations"][1]["simulated_material_from"], "cam_rough");
  }
  ASSERT_TRUE(cam["verified"].get<bool>());
  EXPECT_LT(cam["simulated_max_gouge_mm"].get<double>(), 1e-3);
  EXPECT_LT(cam["simulated_max_scallop_mm"].get<double>(), 0.002 + 0.0002);
  EXPECT_GT(cam["simulated_max_scallop_mm"].get<double>(), 0.001);  // a real scallop, not an empty simulation
  const json deviation = json::parse(slurp(out / "cam_finish.deviation.json"));
  EXPECT_EQ(deviation["max_scallop_mm"], cam["simulated_max_scallop_mm"]);

  // Every program through LinuxCNC's own interpreter.
  const fs::path scratch = out.string() + "-rs274";
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  for (const json& op : report["operations"]) {  // with the tool table helicam wrote
    const std::string program = op["name"].get<std::string>() + ".ngc";
    const auto rs = run_command("rs274 -t " + (out / "tool.tbl").string() + " -g " + (out / program).string() +
                                " canon.txt", scratch);
    EXPECT_EQ(rs.exit_code, 0) << program << rs.err;
    EXPECT_EQ(rs.err.find("rror"), std::string::npos) << program << rs.err;
    const std::string canon = slurp(scratch / "canon.txt");
    EXPECT_NE(canon.find("STRAIGHT_FEED"), std::string::npos) << program;
    EXPECT_NE(canon.find("PROGRAM_END"), std::string::npos) << program;
  }
}

INSTANTIATE_TEST_SUITE_P(Samples, Sample, ::testing::Values("d1", "d2"));

}  // namespace
