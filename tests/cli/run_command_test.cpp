// `helicam run` as a program: the files it writes, its table, its exit status.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "../support/cli_support.hpp"
#include "../support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using helicam::test::kExe;
using helicam::test::kSource;
using helicam::test::fresh_dir;
using helicam::test::run_command;
using helicam::test::slurp;


TEST(RunCommand, WritesToolpathsGougeReportsAndTheReport) {
  const fs::path out = fresh_dir("run", "small");
  const auto r = run_command(kExe + " run tests/data/run-small.toml --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* f : {"cam.toolpath.csv", "cam.gouge.json", "cam.ngc", "gear.toolpath.csv", "gear.gouge.json",
                        "gear.ngc", "tooth_front.toolpath.csv", "tooth_front.ngc", "tooth_rear.toolpath.csv",
                        "tooth_rear.ngc", "report.json", "report.html", "tool.tbl"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_TRUE(fs::exists(out / "preview.vtm"));
  EXPECT_TRUE(fs::is_directory(out / "preview"));
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 15 + 2);
  // Every program runs through LinuxCNC's own interpreter without an error.
  const fs::path scratch = fresh_dir("run", "rs274");
  fs::create_directories(scratch);
  for (const char* program : {"cam.ngc", "gear.ngc", "tooth_front.ngc", "tooth_rear.ngc"}) {  // with helicam's tool.tbl
    const auto rs = run_command("rs274 -t " + (out / "tool.tbl").string() + " -g " + (out / program).string() +
                                " canon.txt", scratch);
    EXPECT_EQ(rs.exit_code, 0) << program << rs.err;
    EXPECT_EQ(rs.err.find("rror"), std::string::npos) << program << rs.err;
    EXPECT_NE(slurp(scratch / "canon.txt").find("STRAIGHT_FEED"), std::string::npos) << program;
  }
  // tool.tbl: one line per T number (the default: the tool's place among the [[tool]] tables), D = 2 R, Z = the
  // overall length; LinuxCNC's interpreter takes the gear's tool length from it. (rs274 without a configuration
  // reads the table in its default unit, inches: Z49.5 is 49.5 x 25.4 mm in its canonical G21 output.)
  EXPECT_EQ(slurp(out / "tool.tbl"),
            ";helicam tool table: T number, pocket, diameter [mm], length from the gauge line to the tip [mm]\n"
            "T1 P1 D6.000 Z66.000 ;ball3 ball end mill R 3 mm\n"
            "T2 P2 D1.000 Z49.500 ;ball05 ball end mill R 0.5 mm\n");
  run_command("rs274 -t " + (out / "tool.tbl").string() + " -g " + (out / "gear.ngc").string() + " canon.txt", scratch);
  const std::string canon = slurp(scratch / "canon.txt");
  EXPECT_NE(canon.find("SELECT_TOOL(2)"), std::string::npos);
  EXPECT_NE(canon.find("USE_TOOL_LENGTH_OFFSET(0.0000 0.0000 1257.3000"), std::string::npos);
  // Each program's header: the operation, part, setup, tool with its stick-out, stock, and the job's tools.
  const std::string gear = slurp(out / "gear.ngc");
  for (const char* line : {"(operation: gear)\n", "(part: end_face_gear)\n",
                           "(setup: end_face_gear, machined face up, part axis along the machine Z at zero rotaries, "
                           "work offset G54 at x 0 y 0 z 0)\n",
                           "(tool: T2 ball05: ball end mill R 0.5 mm, flutes 1.5 mm, neck R 0.45 x 8 mm, shank R 1.5 x 20 mm, "
                           "stick-out 29.5 mm, overall 49.5 mm)\n",
                           "(  T1 P1 D6.000 Z66.000 ;ball3 ball end mill R 3 mm)\n(  T2 P2 D1.000 Z49.500 ;ball05"}) {
    EXPECT_NE(gear.find(line), std::string::npos) << line;
  }
  EXPECT_NE(gear.find("(stock: ring r 30 .. 45 mm, z -10 .. "), std::string::npos);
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
  EXPECT_EQ(report["operations"][0]["machine"], "linuxcnc-xyzc");       // fixed axis: the 4-axis machine
  EXPECT_EQ(report["operations"][1]["machine"], "linuxcnc-xyzac-trt");  // bisector: the trunnion
  // On the 4-axis machine each helix pass is one exact block: far fewer blocks than poses would suggest.
  EXPECT_LT(report["operations"][0]["blocks"].get<int>(), report["operations"][0]["poses"].get<int>() + 10);
  // The CSV: a header and one row per pose, as many as the report counts.
  std::ifstream csv(out / "cam.toolpath.csv");
  std::string line;
  std::getline(csv, line);
  // The origin first, then what posting needs (feeds, spindle, tool number and shape: docs/toolpath-format.md).
  EXPECT_EQ(line.rfind("# helicam toolpath, ball_radius_mm=3, operation=cam, part=wave_generator, tool=ball3, "
                       "job=tests/data/run-small.toml, feed_mm_per_min=600, rapid_mm_per_min=10000, spindle_rpm=10000, "
                       "tool_number=1, post_tolerance_mm=0.00025, path_tolerance_mm=0.00025, tolerances=scallop 0.002 mm%2C chord",
                       0),
            0u)
      << line;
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
  const fs::path out = fresh_dir("run", "collides");
  const auto r = run_command(kExe + " run tests/data/run-collides.toml --out " + out.string(), kSource);
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_NE(r.out.find("FAILED: collision: neck"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "gear_fixed.toolpath.csv"));  // no path and no program for a path that collides
  EXPECT_FALSE(fs::exists(out / "gear_fixed.ngc"));
  const auto gouge = nlohmann::json::parse(slurp(out / "gear_fixed.gouge.json"));
  EXPECT_FALSE(gouge["clean"].get<bool>());
  EXPECT_EQ(gouge["worst_collision"]["body"], "neck");  // the slim cylinder right above the ball
  EXPECT_GT(gouge["collisions"].get<int>(), 0);
  // Nothing was posted: the program's figures are absent (null), not zeros a reader would take for measurements.
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  const auto& op = report["operations"][0];
  EXPECT_EQ(op["machine"], "linuxcnc-xyzc") << op.dump();
  for (const char* key : {"blocks", "gcode_bytes", "max_post_deviation_mm", "arc_blocks", "blocks_saved_by_arcs",
                          "exact_stops", "path_tolerance_mm", "cycle_time_min"}) {
    EXPECT_TRUE(op[key].is_null()) << key << ": " << op[key];
  }
}

TEST(RunCommand, TheGrooveBisectorClearsTheSameShank) {
  const fs::path out = fresh_dir("run", "bisector");
  const fs::path job = fresh_dir("run", "bisector-job.toml");
  std::string text = slurp(fs::path(kSource) / "tests/data/run-collides.toml");
  text.replace(text.find("axis = \"fixed\""), 14, "axis = \"bisector\"");
  std::ofstream(job) << text;
  const auto r = run_command(kExe + " run " + job.string() + " --out " + out.string(), kSource);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "gear_fixed.toolpath.csv"));
  EXPECT_TRUE(fs::exists(out / "gear_fixed.ngc"));
}

TEST(RunCommand, VerifySimulatesWhatTheMachineProgramCuts) {
  const fs::path out = fresh_dir("run", "verify");
  const auto r = run_command(kExe + " verify tests/data/run-small.toml --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("simulated cut"), std::string::npos);
  for (const char* op : {"cam", "gear"}) {
    const auto d = nlohmann::json::parse(slurp(out / (std::string(op) + ".deviation.json")));
    EXPECT_LE(d["max_gouge_mm"].get<double>(), 0.5e-3) << op;
    EXPECT_LE(d["max_scallop_mm"].get<double>(), d["scallop_limit_mm"].get<double>()) << op;
    EXPECT_GT(d["band_cells"].get<int>(), 1000) << op;
  }
  // The cam's root residual as simulated matches the exact pencil-point residual of the planner.
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_NEAR(report["operations"][0]["simulated_root_residual_mm"].get<double>(),
              report["operations"][0]["max_root_residual_mm"].get<double>(), 1e-3);
}

TEST(RunCommand, AnUnknownMachineIsRejected) {
  const fs::path job = fresh_dir("run", "machine-job.toml");
  std::string text = slurp(fs::path(kSource) / "tests/data/run-collides.toml");
  text += "machine = \"no-such-machine\"\n";
  std::ofstream(job) << text;
  const auto r = run_command(kExe + " run " + job.string() + " --out " + fresh_dir("run", "machine").string(), kSource);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("operation[0].machine = \"no-such-machine\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("postprocessors"), std::string::npos) << r.err;
}

TEST(RunCommand, AJobWithoutOperationsIsRejected) {
  const fs::path job = fs::temp_directory_path() / "helicam-run-design-only.toml";
  std::ofstream(job) << "[design]\nU = 2\nz_E = 40\nlambda = 0.5\nh_mm = 6.0\nR_f_mm = 30.0\nR_a_mm = 45.0\n";
  const auto r = run_command(kExe + " run " + job.string() + " --out " + fresh_dir("run", "none").string(), kSource);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no [[operation]]"), std::string::npos) << r.err;
}

}  // namespace

namespace {

/// The program without its header comments (job and tolerance lines differ between run and post).
std::string body(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    // What only the job knows (the toolpath file names the operation, part and tool, not the setup, stock or tools).
    bool job_only = false;
    for (const char* head : {"(job:", "(tolerances:", "(setup:", "(tool:", "(stock:", "(tools of the job:", "(  T"}) {
      job_only = job_only || line.rfind(head, 0) == 0;
    }
    if (job_only) continue;
    out += line + "\n";
  }
  return out;
}

TEST(PostCommand, RepostingASavedToolpathGivesTheSameProgramAndOtherMachines) {
  const fs::path out = fresh_dir("run", "post");
  ASSERT_EQ(run_command(kExe + " run tests/data/run-small.toml --out " + out.string(), kSource).exit_code, 0);
  const auto again = run_command(kExe + " post " + (out / "cam.toolpath.csv").string() +
                                     " --machine linuxcnc-xyzc --out " + (out / "again.ngc").string(),
                                 kSource);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(body(slurp(out / "again.ngc")), body(slurp(out / "cam.ngc")));  // the CSV round trip is exact
  EXPECT_EQ(slurp(out / "again.ngc"), slurp(out / "cam.ngc"));  // header included: the file carries job and tolerances
  const auto fanuc = run_command(kExe + " post " + (out / "cam.toolpath.csv").string() + " --machine fanuc-xyzac-tcp",
                                 kSource);
  ASSERT_EQ(fanuc.exit_code, 0) << fanuc.err;
  EXPECT_TRUE(fs::exists(out / "cam.nc"));
  EXPECT_NE(slurp(out / "cam.nc").find("G43.4"), std::string::npos);
  // The resource bounds of helicam post: a program past them is bad input, and nothing is written.
  const auto bounded = run_command(kExe + " post " + (out / "cam.toolpath.csv").string() +
                                       " --machine linuxcnc-xyzc --max-blocks 10 --out " + (out / "bounded.ngc").string(),
                                   kSource);
  EXPECT_EQ(bounded.exit_code, 2) << bounded.err;
  EXPECT_NE(bounded.err.find("limits.max_blocks = 10"), std::string::npos) << bounded.err;
  EXPECT_FALSE(fs::exists(out / "bounded.ngc"));
  const auto small = run_command(kExe + " post " + (out / "cam.toolpath.csv").string() +
                                     " --machine linuxcnc-xyzc --max-gcode-bytes 1000 --out " + (out / "small.ngc").string(),
                                 kSource);
  EXPECT_EQ(small.exit_code, 2) << small.err;
  EXPECT_NE(small.err.find("limits.max_gcode_bytes = 1000"), std::string::npos) << small.err;
  EXPECT_EQ(run_command(kExe + " post " + (out / "cam.toolpath.csv").string() + " --machine linuxcnc-xyzc --max-blocks 0",
                        kSource)
                .exit_code,
            2);
}

TEST(PostCommand, BadInputIsRejectedWithoutOutput) {
  const fs::path out = fresh_dir("run", "post-bad");
  fs::create_directories(out);
  std::ofstream(out / "broken.toolpath.csv")
      << "# helicam toolpath, ball_radius_mm=1, operation=x, part=y, tool=z\n"
         "pose,move,screw_angle_rad,screw_pitch_mm_per_rad,feed,pass,center_x_mm,center_y_mm,center_z_mm,axis_x,axis_y,"
         "axis_z,contact_x_mm,contact_y_mm,contact_z_mm,flank,flank2,r_mm,phi_rad,flags\n0,start,0\n";
  const auto r = run_command(kExe + " post " + (out / "broken.toolpath.csv").string() + " --machine linuxcnc-xyzc",
                             kSource);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("broken.toolpath.csv:3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "x.ngc"));
  const auto m = run_command(kExe + " post " + (out / "broken.toolpath.csv").string() + " --machine nope", kSource);
  EXPECT_EQ(m.exit_code, 2);
}

}  // namespace

namespace {

TEST(PreviewCommand, WritesTheMultiblockAndOnePicturePerOperationWithoutADisplay) {
  const fs::path out = fresh_dir("run", "preview");
  const auto r = run_command("env -u DISPLAY " + kExe +
                                 " preview tests/data/run-small.toml --png --width 320 --height 240 --out " + out.string(),
                             kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "preview.vtm"));
  EXPECT_TRUE(fs::exists(out / "preview" / "part_wave_generator.vtp"));
  EXPECT_TRUE(fs::exists(out / "preview" / "gear_toolpath.vtp"));
  EXPECT_FALSE(fs::exists(out / "cam.ngc"));  // preview writes no G-code
  for (const char* op : {"cam", "gear", "tooth_front", "tooth_rear"}) {
    const std::string png = slurp(out / ("preview_" + std::string(op) + ".png"));
    ASSERT_GT(png.size(), 24u) << op;
    EXPECT_EQ(png.substr(1, 3), "PNG") << op;
    // Width and height from the IHDR chunk, big-endian at bytes 16 and 20.
    const auto be32 = [&](std::size_t at) {
      return (unsigned(static_cast<unsigned char>(png[at])) << 24) | (unsigned(static_cast<unsigned char>(png[at + 1])) << 16) |
             (unsigned(static_cast<unsigned char>(png[at + 2])) << 8) | unsigned(static_cast<unsigned char>(png[at + 3]));
    };
    EXPECT_EQ(be32(16), 320u) << op;
    EXPECT_EQ(be32(20), 240u) << op;
  }
}

TEST(PreviewCommand, ThePicturesAreTheSameBytesWhateverTheDisplay) {
  // Unset, and set to a display no server answers: helicam draws on its own Xvfb either way.
  const fs::path a = fresh_dir("run", "display-unset");
  const fs::path b = fresh_dir("run", "display-dead");
  const std::string args = " preview tests/data/run-small.toml --png --width 320 --height 240 -q --out ";
  ASSERT_EQ(run_command("env -u DISPLAY " + kExe + args + a.string(), kSource).exit_code, 0);
  ASSERT_EQ(run_command("env DISPLAY=:97531 " + kExe + args + b.string(), kSource).exit_code, 0);
  for (const char* op : {"cam", "gear", "tooth_front", "tooth_rear"}) {
    const std::string name = "preview_" + std::string(op) + ".png";
    EXPECT_EQ(slurp(a / name), slurp(b / name)) << name;
  }
}

}  // namespace

namespace {

TEST(RunCommand, APoseOutOfTheMachinesTravelIsBadInputAndNoProgramIsWritten) {
  const fs::path out = fresh_dir("run", "travel");
  const auto r = run_command(kExe + " run tests/data/run-out-of-travel.toml --out " + out.string(), kSource);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("tight-xyzc.toml:22: axes.X.max_mm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not clamped"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "cam.ngc"));
}

}  // namespace

namespace {

TEST(RunCommand, VerifyD1CamAndGearOnTheFourAxisAndTheTrunnionMachine) {
  const fs::path out = fresh_dir("run", "verify-machines");
  const auto r = run_command(kExe + " verify tests/data/verify-machines.toml --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  ASSERT_EQ(report["operations"].size(), 3u);
  for (const auto& op : report["operations"]) {
    EXPECT_TRUE(op["verified"].get<bool>());
    EXPECT_LE(op["simulated_max_gouge_mm"].get<double>(), 0.5e-3) << op["name"];
    const auto d = nlohmann::json::parse(slurp(out / (op["name"].get<std::string>() + ".deviation.json")));
    EXPECT_LE(d["max_scallop_mm"].get<double>(), d["scallop_limit_mm"].get<double>()) << op["name"];
    EXPECT_EQ(d["uncut_band_cells"].get<int>(), 0) << op["name"];
  }
  EXPECT_EQ(report["operations"][1]["machine"], "linuxcnc-xyzac-trt");
  for (const char* f : {"d1_cam_trt.ngc", "d1_gear_trt.deviation.vti", "d1_gear_trt.deviation.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
}

}  // namespace

namespace {

TEST(RunCommand, TheJobsStockShowsInTheHeaderTheReportTheSheetAndThePreview) {
  const fs::path out = fresh_dir("run", "stock");
  const auto r = run_command(kExe + " run tests/data/stock-small.toml --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(slurp(out / "cam.ngc").find("(stock: ring r 28 .. 47 mm, z -10 .. 7 mm)\n"), std::string::npos);
  // The tooth's front end setup: tip at z = 0, the body down to -16; the preform's bounding ring 1 mm around.
  EXPECT_NE(slurp(out / "tooth_front.ngc").find("(stock: design offset by 1 mm, within ring r 29 .. 46 mm, z -17 .. 1 mm)\n"),
            std::string::npos);
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  ASSERT_EQ(report["setups"].size(), 2u);
  const auto& cam = report["setups"][0]["stock"];
  EXPECT_EQ(cam["kind"], "annulus");
  EXPECT_EQ(cam["given"], true);
  EXPECT_EQ(cam["r_outer_mm"], 47.0);
  EXPECT_NEAR(cam["volume_mm3"].get<double>(), M_PI * (47.0 * 47.0 - 28.0 * 28.0) * 17.0, 1e-6);
  const auto& tooth = report["setups"][1]["stock"];
  EXPECT_EQ(tooth["kind"], "offset");
  EXPECT_EQ(tooth["allowance_mm"], 1.0);
  EXPECT_EQ(tooth["z_min_mm"], -17.0);
  EXPECT_GT(tooth["volume_mm3"].get<double>(), 0.0);
  const std::string sheet = slurp(out / "report.html");
  EXPECT_NE(sheet.find("ring r 28 .. 47, z -10 .. 7; 76.1 cm³ (given)"), std::string::npos);
  EXPECT_NE(sheet.find("design offset by 1, within ring r 29 .. 46, z -17 .. 1"), std::string::npos);
  // The preview's block "stock": one closed ring (sector) per part.
  const std::string vtm = slurp(out / "preview.vtm");
  EXPECT_NE(vtm.find("name=\"stock\""), std::string::npos) << vtm;
  for (const char* f : {"preview/stock_wave_generator.vtp", "preview/stock_tooth_front_end.vtp"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
    EXPECT_NE(vtm.find(f), std::string::npos) << f;
  }
}

}  // namespace

namespace {

/// The lowest Z word of a program (the tip height in the part frame on the 4-axis machine: Z along the part axis).
double lowest_z(const std::string& gcode) {
  double low = 1e300;
  std::istringstream in(gcode);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '(' || line[0] == ';') continue;
    const auto z = line.find('Z');
    if (z != std::string::npos) low = std::min(low, std::stod(line.substr(z + 1)));
  }
  return low;
}

TEST(RunCommand, RoughingFromTheBlankWithFlatAndBullEndsPostsProgramsThatStayOnTheTarget) {
  const fs::path out = fresh_dir("run", "rough");
  const auto r = run_command(kExe + " run tests/data/rough-small.toml --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  ASSERT_EQ(report["operations"].size(), 2u);
  for (const auto& op : report["operations"]) {
    EXPECT_TRUE(op["ok"].get<bool>()) << op.dump();
    EXPECT_EQ(op["kind"], "rough");
    EXPECT_GE(op["layers"].get<int>(), 3);
    EXPECT_GE(op["rings"].get<int>(), 8);
    EXPECT_EQ(op["stock_to_leave_mm"].get<double>(), 0.2);
    EXPECT_EQ(op["gouge_events"].get<int>(), 0);
    EXPECT_EQ(op["verified"].get<bool>(), false);
    for (const char* finishing : {"scallop_target_mm", "min_band_fraction", "max_root_residual_mm"}) {
      EXPECT_TRUE(op[finishing].is_null()) << finishing;  // not a roughing's figure: absent, not 0
    }
  }
  // The tips never go below the target: the design's roots (z = 0) plus the stock to leave, less the gouge tolerance.
  for (const char* program : {"cam_rough.ngc", "gear_rough.ngc"}) {
    const std::string g = slurp(out / program);
    EXPECT_GE(lowest_z(g), 0.2 - 0.01) << program;
    EXPECT_LT(lowest_z(g), 3.0) << program;  // deep into the face from the blank's top at z = 7 (a V's bottom is out of reach)
  }
  EXPECT_NE(slurp(out / "cam_rough.ngc").find("(tool: T1 flat4: flat end mill R 2 mm"), std::string::npos);
  EXPECT_NE(slurp(out / "gear_rough.ngc").find("(tool: T2 bull2: bull nose end mill R 1 mm, corner r 0.25 mm"),
            std::string::npos);
  // LinuxCNC's interpreter reads both, and helicam post of each toolpath file gives the same program byte for byte
  // (the file names the tool's end, from which the post places the tips).
  const fs::path scratch = fresh_dir("run", "rough-rs274");
  fs::create_directories(scratch);
  for (const std::string name : {"cam_rough", "gear_rough"}) {
    const auto rs = run_command("rs274 -t " + (out / "tool.tbl").string() + " -g " + (out / (name + ".ngc")).string() +
                                " canon.txt", scratch);
    EXPECT_EQ(rs.exit_code, 0) << name << rs.err;
    EXPECT_EQ(rs.err.find("rror"), std::string::npos) << name << rs.err;
    EXPECT_NE(slurp(scratch / "canon.txt").find("STRAIGHT_FEED"), std::string::npos) << name;
    const fs::path again = scratch / (name + ".ngc");
    const auto p = run_command(kExe + " post " + (out / (name + ".toolpath.csv")).string() +
                                   " --machine linuxcnc-xyzc --out " + again.string(), kSource);
    ASSERT_EQ(p.exit_code, 0) << p.err;
    EXPECT_TRUE(slurp(again) == slurp(out / (name + ".ngc"))) << name;
  }
  // helicam verify simulates the programs from the blanks: nothing below the target beyond the gouge tolerance, and
  // material left above it (the roots the tools cannot reach, the cusps between rings), with where the most is.
  const fs::path verified = fresh_dir("run", "rough-verify");
  const auto v = run_command(kExe + " verify tests/data/rough-small.toml --set operation.cam_rough.verify_cell_mm=0.1 "
                                    "--set operation.gear_rough.verify_cell_mm=0.1 --out " + verified.string(),
                             kSource);
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  const auto vr = nlohmann::json::parse(slurp(verified / "report.json"));
  for (const auto& op : vr["operations"]) {
    EXPECT_TRUE(op["verified"].get<bool>()) << op.dump();
    EXPECT_LE(op["simulated_max_gouge_mm"].get<double>(), 0.01) << op.dump();
    EXPECT_GT(op["simulated_max_left_mm"].get<double>(), 0.05) << op.dump();
    // No cut deeper along the axis than a layer: (blank top 7 - lowest target 0.2) / layers.
    EXPECT_LE(op["simulated_max_axial_engagement_mm"].get<double>(), 6.8 / op["layers"].get<double>() + 0.01);
    EXPECT_GT(op["simulated_removed_mm3"].get<double>(), 5000.0);
    EXPECT_GT(op["simulated_air_cut_fraction"].get<double>(), 0.0);
    EXPECT_LT(op["simulated_air_cut_fraction"].get<double>(), 1.0);
    EXPECT_TRUE(op["simulated_max_scallop_mm"].is_null());  // a finishing's figure: none for a roughing
    const auto dev = nlohmann::json::parse(slurp(verified / (op["name"].get<std::string>() + ".deviation.json")));
    EXPECT_EQ(dev["stock_to_leave_mm"], 0.2);
    EXPECT_GT(dev["cells"].get<double>(), 1e5);
    EXPECT_GE(dev["min_mm"].get<double>(), -0.01);
    EXPECT_EQ(dev["max_left_xy_mm"].size(), 2u);
    EXPECT_TRUE(fs::exists(verified / (op["name"].get<std::string>() + ".deviation.vti")));
  }
  fs::remove_all(out);
  fs::remove_all(scratch);
  fs::remove_all(verified);
}

TEST(RunCommand, AProcessFromTheBlankIsSimulatedOnOneMaterialModelAndARapidIntoItsMaterialFails) {
  // Rough, semi-finish and finish of the D2 cam: each simulation cuts what the one before left.
  const fs::path out = fresh_dir("run", "process");
  const auto r = run_command(kExe + " verify tests/data/process-small.toml --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  const auto& ops = report["operations"];
  ASSERT_EQ(ops.size(), 3u);
  const std::vector<std::string> from = {"blank", "cam_rough", "cam_semi"};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(ops[i]["ok"].get<bool>()) << ops[i].dump();
    EXPECT_EQ(ops[i]["simulated_material_from"], from[i]);
    EXPECT_EQ(ops[i]["simulated_rapid_hits"], 0);
  }
  // The roughing's engagement: no straight plunge (it ramps), a full slot of the diameter where a layer begins (to
  // the 0.1 mm grid), no cut deeper than its 2.23 mm layers.
  EXPECT_EQ(ops[0]["simulated_max_plunge_mm"], 0.0);
  EXPECT_NEAR(ops[0]["simulated_max_radial_engagement_mm"].get<double>(), 4.0, 0.11);
  EXPECT_LE(ops[0]["simulated_max_axial_engagement_mm"].get<double>(), 6.7 / 3.0 + 0.01);
  EXPECT_LT(ops[0]["simulated_steepest_descent_deg"].get<double>(), 85.0);
  const auto& semi = ops[1];
  EXPECT_EQ(semi["kind"], "semi_finish");
  EXPECT_EQ(semi["stock_to_leave_mm"], 0.05);
  EXPECT_LE(semi["simulated_max_gouge_mm"].get<double>(), 0.005);  // below its target, where it cut
  EXPECT_GT(semi["simulated_removed_mm3"].get<double>(), 50.0);    // the roughing's 0.3 mm down to 0.05 over the band
  EXPECT_LE(semi["simulated_max_axial_engagement_mm"].get<double>(), 0.3 + 0.25);  // its stock and the rough's cusps
  EXPECT_GT(semi["min_band_fraction"].get<double>(), 0.9);  // planned like a finishing
  EXPECT_NE(slurp(out / "cam_semi.ngc").find("(tolerances: stock to leave 0.05 mm, scallop 0.02 mm"), std::string::npos);
  const auto& finish = ops[2];
  EXPECT_LE(finish["simulated_max_gouge_mm"].get<double>(), 0.0005);
  EXPECT_LE(finish["simulated_max_scallop_mm"].get<double>(), 0.005 + 0.0002);
  EXPECT_EQ(finish["simulated_uncut_band_area_mm2"], 0.0);
  EXPECT_GT(finish["simulated_removed_mm3"].get<double>(), 1.0);  // the semi-finishing's 0.05 mm over the band
  EXPECT_LT(finish["simulated_removed_mm3"].get<double>(), semi["simulated_removed_mm3"].get<double>());
  // The roots outside the band hold what the semi-finishing left there, measured, not the assumed allowance.
  EXPECT_FALSE(finish["simulated_root_residual_capped"].get<bool>());
  EXPECT_GT(finish["simulated_root_residual_mm"].get<double>(), 0.005);
  const auto dev = nlohmann::json::parse(slurp(out / "cam_finish.deviation.json"));
  EXPECT_EQ(dev["material_from"], "cam_semi");
  EXPECT_EQ(dev["material_resolution_mm"], 0.1);  // the model was cut on 0.1 mm cells before this one's 0.05
  EXPECT_EQ(dev["cell_mm"], 0.05);
  // The part's final state: the finishing's figures against the design, the chain that made it.
  ASSERT_EQ(report["parts"].size(), 1u);
  const auto& part = report["parts"][0];
  EXPECT_EQ(part["part"], "wave_generator");
  EXPECT_EQ(part["begun_from"], "blank");
  EXPECT_EQ(part["operations"], nlohmann::json::array({"cam_rough", "cam_semi", "cam_finish"}));
  EXPECT_EQ(part["relative_to"], "design");
  EXPECT_EQ(part["max_scallop_mm"], finish["simulated_max_scallop_mm"]);
  EXPECT_EQ(part["most_left_mm"], finish["simulated_root_residual_mm"]);
  EXPECT_EQ(part["most_left_xy_mm"], finish["simulated_most_left_xy_mm"]);
  const double r_left = std::hypot(part["most_left_xy_mm"][0].get<double>(), part["most_left_xy_mm"][1].get<double>());
  EXPECT_TRUE(r_left < 38.0 + 1e-9 || r_left > 41.0 - 1e-9) << r_left;  // outside the band the finishing made
  EXPECT_TRUE(part["ok"].get<bool>());
  EXPECT_NE(r.out.find("each part after its last simulated operation"), std::string::npos) << r.out;

  // The semi-finishing leaves 0.8 mm (more than the roughing left: it cuts nothing) and the finishing's approach
  // rapid ends 0.01 mm above its retract height: into that material. The simulation finds it; the program goes.
  const fs::path bad = fresh_dir("run", "process-rapid");
  const auto v = run_command(kExe + " verify tests/data/process-small.toml --set operation.cam_semi.stock_to_leave_mm=0.8 "
                                    "--set operation.cam_finish.retract_mm=0.01 --set operation.cam_finish.clearance_mm=0.01 "
                                    "--out " + bad.string(), kSource);
  EXPECT_EQ(v.exit_code, 4) << v.out << v.err;
  const auto failed = nlohmann::json::parse(slurp(bad / "report.json"));
  EXPECT_TRUE(failed["operations"][1]["ok"].get<bool>()) << failed["operations"][1].dump();
  EXPECT_EQ(failed["operations"][1]["simulated_removed_mm3"], 0.0);
  EXPECT_EQ(failed["operations"][1]["simulated_max_gouge_mm"], 0.0);  // below its target everywhere, but not by its cut
  const auto& rapid = failed["operations"][2];
  EXPECT_FALSE(rapid["ok"].get<bool>());
  EXPECT_GE(rapid["simulated_rapid_hits"].get<int>(), 1);
  EXPECT_NE(rapid["error"].get<std::string>().find("a rapid (G0: the program's motion block"), std::string::npos)
      << rapid["error"];
  EXPECT_NE(rapid["error"].get<std::string>().find("left by cam_semi"), std::string::npos) << rapid["error"];
  EXPECT_FALSE(fs::exists(bad / "cam_finish.ngc"));
  const auto hits = nlohmann::json::parse(slurp(bad / "cam_finish.deviation.json"))["rapid_hits"];
  ASSERT_FALSE(hits.empty());
  EXPECT_GT(hits[0]["depth_mm"].get<double>(), 0.0005);
  fs::remove_all(out);
  fs::remove_all(bad);
}

TEST(RunCommand, RoughingBothToothEndsFromTheirSectorBlanksPostsAndVerifiesOnTheTarget) {
  const fs::path out = fresh_dir("run", "rough-tooth");
  const auto r = run_command(kExe + " run tests/data/rough-tooth.toml --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  ASSERT_EQ(report["operations"].size(), 2u);
  for (const auto& op : report["operations"]) {
    EXPECT_TRUE(op["ok"].get<bool>()) << op.dump();  // planned, checked and posted: every pose within the machine's reach
    EXPECT_EQ(op["kind"], "rough");
    EXPECT_GE(op["layers"].get<int>(), 3);
    EXPECT_GE(op["rings"].get<int>(), 8);
    // One arc per ring and layer, and each layer's ramp along its first arc on top.
    EXPECT_GT(op["passes"].get<int>(), op["layers"].get<int>() * op["rings"].get<int>());
    EXPECT_EQ(op["gouge_events"].get<int>(), 0);
  }
  // The tips go down from the blank's top at z = 1 to the last layer's floor, the wedge's sides (its lowest points:
  // h = 6 mm below the tip at z = 0 for the front end, h U / z_E = 0.3 mm for the rear end) plus the stock to leave,
  // and no lower; LinuxCNC reads both programs.
  const fs::path scratch = fresh_dir("run", "rough-tooth-rs274");
  fs::create_directories(scratch);
  for (const auto& [name, low] : {std::pair<std::string, double>{"front_rough", -6.0}, {"rear_rough", -0.3}}) {
    EXPECT_NEAR(lowest_z(slurp(out / (name + ".ngc"))), low + 0.2, 1e-3) << name;
    const auto rs = run_command("rs274 -t " + (out / "tool.tbl").string() + " -g " + (out / (name + ".ngc")).string() +
                                " canon.txt", scratch);
    EXPECT_EQ(rs.exit_code, 0) << name << rs.err;
    EXPECT_EQ(rs.err.find("rror"), std::string::npos) << name << rs.err;
  }
  // helicam verify simulates both from their blanks: nothing below the target beyond the gouge tolerance, no cut
  // deeper along the axis than a layer, material removed and some motion in the air (the arcs' ends beside the wedge).
  const fs::path verified = fresh_dir("run", "rough-tooth-verify");
  const auto v = run_command(kExe + " verify tests/data/rough-tooth.toml --out " + verified.string(), kSource);
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  const auto vr = nlohmann::json::parse(slurp(verified / "report.json"));
  ASSERT_EQ(vr["operations"].size(), 2u);
  for (const auto& op : vr["operations"]) {
    EXPECT_TRUE(op["verified"].get<bool>()) << op.dump();
    EXPECT_TRUE(op["ok"].get<bool>()) << op.dump();
    EXPECT_LE(op["simulated_max_gouge_mm"].get<double>(), 0.01) << op.dump();
    EXPECT_GT(op["simulated_max_left_mm"].get<double>(), 0.0) << op.dump();
    EXPECT_LE(op["simulated_max_axial_engagement_mm"].get<double>(), 0.5 + 0.01) << op.dump();  // stepdown_mm
    // At least the blank's top 0.8 mm over the wedge's sector of (45^2 - 30^2) / 2 * 9 deg = 88 mm^2 (the rear wedge
    // is 0.3 mm deep: most of its blank above the tip comes off).
    EXPECT_GT(op["simulated_removed_mm3"].get<double>(), 0.8 * 88.0) << op.dump();
    EXPECT_GT(op["simulated_air_cut_fraction"].get<double>(), 0.0);
    EXPECT_LT(op["simulated_air_cut_fraction"].get<double>(), 1.0);
    const auto dev = nlohmann::json::parse(slurp(verified / (op["name"].get<std::string>() + ".deviation.json")));
    EXPECT_GE(dev["min_mm"].get<double>(), -0.01);
    EXPECT_GT(dev["cells"].get<double>(), 1e4);
  }
  fs::remove_all(out);
  fs::remove_all(scratch);
  fs::remove_all(verified);
}

}  // namespace
