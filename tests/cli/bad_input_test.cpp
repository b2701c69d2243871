// The bad-input corpus tests/data/bad/ (job files), tests/data/bad/machines/ (machine files) and
// tests/data/bad/toolpaths/ (toolpath files for helicam post), every file run through the helicam program with a
// time and memory bound: each must end with exit 2 (never a crash, a hang or exit 1) within 20 s and 500 MB, a
// message naming the file and the key or line, and no output written. Plus 10 MB files made at test time.

#include <sys/resource.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <cctype>
#include <string>
#include <vector>

#include "../support/cli_support.hpp"
#include "../support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using helicam::test::kExe;
using helicam::test::kSource;
using helicam::test::fresh_dir;
using helicam::test::CommandResult;
using helicam::test::run_command;

/// Under the sanitizers (scripts/test-sanitize.sh sets ASAN_OPTIONS) code runs several times slower and holds
/// shadow memory: the bounds below are scaled for it.
const bool kSanitized = std::getenv("ASAN_OPTIONS") != nullptr;
/// Every run is killed after this long: bad input is refused within 20 s, and a hang fails the test instead of
/// blocking the suite.
const std::string kTimeBound = kSanitized ? "timeout -s KILL 150 " : "timeout -s KILL 20 ";
/// Most memory a run on bad input may take [KiB]: 500 MB.
const long kMemoryBound_kib = (kSanitized ? 3 : 1) * 500L * 1024L;

/// The largest resident set of any program this test ran and waited for (helicam under sh and timeout) [KiB]:
/// ctest runs every test case in its own process, so this is the case's own run.
long peak_child_memory_kib() {
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_maxrss;
}

std::vector<std::string> files_in(const std::string& dir, const std::string& extension = ".toml") {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(kSource) / dir)) {
    if (e.is_regular_file() && e.path().extension() == extension) out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool empty_or_absent(const fs::path& dir) { return !fs::exists(dir) || fs::is_empty(dir); }

/// Whether `err` has an error line for `file` naming a line ("file:12:") or a key ("file: design.lambda = ...",
/// "file: design: missing ...").
bool names_key_or_line(const std::string& err, const std::string& file) {
  const std::string start = "helicam: error: " + file;
  for (std::size_t at = err.find(start); at != std::string::npos; at = err.find(start, at + 1)) {
    const std::string rest = err.substr(at + start.size(), err.find('\n', at) - at - start.size());
    if (rest.size() > 1 && rest[0] == ':' && std::isdigit(static_cast<unsigned char>(rest[1]))) return true;
    if (rest.rfind(": ", 0) != 0) continue;
    const std::size_t key_end = rest.find_first_not_of(
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.[]", 2);
    if (key_end > 2 && key_end != std::string::npos &&
        (rest.compare(key_end, 3, " = ") == 0 || rest.compare(key_end, 2, ": ") == 0)) {
      return true;
    }
  }
  return false;
}

/// What the message says for some files of the corpus (by their path under tests/data/bad/), beyond the file and a key or line: fragments of its text.
const std::map<std::string, std::vector<std::string>> kExpected = {
    // job files
    {"lambda_inf.toml", {":4:10: design.lambda = inf", "open interval (0, 1)"}},
    {"radius_minus_inf.toml", {":6:10: design.R_f_mm = -inf", "finite"}},
    {"outer_radius_nan.toml", {":7:10: design.R_a_mm = nan", "finite"}},
    {"gear_teeth_huge.toml", {":3:7: design.z_E = 999999", "at most 1000"}},
    {"waves_huge.toml", {":2:5: design.U = 100000000000", "out of range"}},
    {"waves_negative.toml", {":2:5: design.U = -2", ">= 1"}},
    {"non_utf8_string.toml", {":8:", "not valid TOML"}},
    {"non_utf8_comment.toml", {":4:", "not valid TOML"}},
    {"nul_byte.toml", {":3:", "not valid TOML"}},
    {"blank.toml", {": design: missing"}},
    {"duplicate_table.toml", {":8:", "not valid TOML"}},
    {"design_not_table.toml", {":1:10: design: must be a table ([design])"}},
    {"unknown_table.toml", {": desing: unknown top-level key", "[limits]"}},
    {"design_subtable.toml", {"design.extra", "unknown key in [design]"}},
    {"tool_radius_zero.toml", {"tool[0].radius_mm = 0.0", "> 0 mm"}},
    {"tool_radius_string.toml", {"tool[0].radius_mm = \"3\"", "must be a number"}},
    {"tool_name_duplicate.toml", {"tool[1].name = \"ball3\"", "unique"}},
    {"tool_shape_unknown.toml", {":11:9: tool[0].shape = \"round\"", "\"ball\", \"flat\", \"bull\""}},
    {"tool_bull_without_corner_radius.toml", {":8: tool[0].corner_radius_mm: missing", "corner radius of a bull nose"}},
    {"tool_corner_radius_on_flat.toml", {":12:20: tool[0].corner_radius_mm = 0.5", "applies only with shape = \"bull\""}},
    {"tool_corner_radius_not_below_radius.toml", {":12:20: tool[0].corner_radius_mm = 3.0", "< radius_mm = 3"}},
    {"tool_taper_on_flat.toml", {":12:19: tool[0].taper_angle_deg = 5", "only a ball end mill can be tapered"}},
    {"operation_flat_tool.toml",
     {":16:8: operation[0].tool = \"flat3\"", "tool \"flat3\" has shape = \"flat\"", "shape = \"ball\""}},
    {"scallop_nan.toml", {"operation[0].scallop_mm = nan"}},
    {"scallop_tiny.toml", {"operation[0].scallop_mm = 1e-12", ">= 1e-06 mm"}},
    {"gouge_tolerance_tiny.toml", {"operation[0].gouge_tolerance_mm = 1e-10", ">= 1e-06 mm"}},
    {"feed_negative.toml", {"operation[0].feed_mm_per_min = -600", "from 1 to 100000 mm/min"}},
    {"feed_inf.toml", {"operation[0].feed_mm_per_min = inf", "from 1 to 100000 mm/min"}},
    {"feed_huge.toml", {"operation[0].feed_mm_per_min = 1e308", "from 1 to 100000 mm/min"}},
    {"feed_tiny.toml", {"operation[0].feed_mm_per_min = 1e-300", "from 1 to 100000 mm/min"}},
    {"spindle_huge.toml", {"operation[0].spindle_rpm = 1e308", "from 1 to 100000 1/min"}},
    {"tool_number_huge.toml", {"operation[0].tool_number = 1000000", "from 1 to 99999"}},
    {"clearance_huge.toml", {"operation[0].clearance_mm = 1e308", "from 0 to 1000 mm"}},
    {"lead_radius_huge.toml", {"operation[0].lead_radius_mm = 1e308", "from 0 to 100 mm"}},
    {"gouge_tolerance_huge.toml", {"operation[0].gouge_tolerance_mm = 1e308", "below the ball radius 3 mm"}},
    {"gouge_tolerance_above_ball.toml", {"operation[0].gouge_tolerance_mm = 3.0", "below the ball radius 3 mm"}},
    {"verify_cells_too_many.toml", {"operation[0].verify_cell_mm = 0.001", "cells over the face"}},
    {"height_huge.toml", {":6:8: design.h_mm = 1e308", "must be finite and at most 10000 mm in size (the cam lift, > 0)"}},
    {"inner_radius_huge.toml", {":7:10: design.R_f_mm = 1e307", "at most 10000 mm in size"}},
    {"carrier_corner_radius_huge.toml",
     {":10:33: parts.carrier_slot_corner_radius_mm = 3", "< 2.55417", "the largest corner radius the slots hold"}},
    {"operation_name_empty.toml", {"operation[0].name = \"\"", "1 to 100 letters"}},
    {"tool_name_newline.toml", {"tool[0].name = ", "1 to 100 letters"}},
    {"limits_poses_huge.toml", {"limits.max_poses = 1000000000000", "allowed 1 to 5000000"}},
    {"machine_placeholder_unknown.toml", {"machines/placeholder_unknown.toml:", "{foo}"}},
    {"machine_newline_injection.toml", {"machines/work_offset_newline.toml:", "machine.work_offset_code", "line break"}},
    {"spindle_inf.toml", {"operation[0].spindle_rpm = inf"}},
    {"verify_cell_tiny.toml", {"operation[0].verify_cell_mm = 1e-9", "from 0.001 to 1 mm"}},
    {"operation_unknown_key.toml", {"operation[0].scalop_mm", "unknown key in [operation[0]]"}},
    {"operation_unknown_tool.toml", {"operation[0].tool = \"ball4\"", "\"ball3\""}},
    {"operation_name_path.toml", {"operation[0].name = \"../../escape\"", "names the output files"}},
    {"operation_not_array.toml", {": operation: must be an array of tables"}},
    {"machine_file_bad.toml", {"tests/data/bad/machines/axis_min_above_max.toml:", "axes.X.min_mm = 200.0"}},
    {"limits_zero.toml", {"limits.max_poses = 0", "allowed 1 to"}},
    {"limits_wrong_type.toml", {"limits.max_gcode_bytes = \"1 GB\"", "must be an integer"}},
    {"limits_unknown_key.toml", {"limits.max_memory_mb", "unknown key in [limits]"}},
    {"limits_poses_exceeded.toml", {"limits.max_poses = 50: operation \"cam\"", "would hold more poses"}},
    {"limits_gcode_bytes_exceeded.toml", {"limits.max_gcode_bytes = 2000: operation \"cam\"", "larger than"}},
    {"stock_second_for_part.toml",
     {":29:8: stock[1].part = \"wave_generator\"", "a second [[stock]]", "the first is at line 21"}},
    {"stock_part_outside.toml", {":24:14: stock[0].r_outer_mm = 44.5", "at least the part's outer radius 45 mm"}},
    {"stock_below_crests.toml", {":26:12: stock[0].z_max_mm = 5.0", "at least the part's top z = 6 mm"}},
    {"stock_unknown_key.toml", {"stock[0].material", "unknown key in [stock[0]]"}},
    {"stock_radius_nan.toml", {":23:14: stock[0].r_inner_mm = nan", "finite number from 0 to 10000 mm"}},
    {"stock_allowance_negative.toml", {"stock[0].allowance_mm = -1.0", "from 0.001 to 100 mm"}},
    {"stock_offset_with_radius.toml", {"stock[0].r_outer_mm = 47.0", "applies only with kind = \"annulus\""}},
    {"stock_kind_unknown.toml", {"stock[0].kind = \"cuboid\"", "\"annulus\""}},
    {"stock_not_array.toml", {":1:9: stock: must be an array of tables ([[stock]])"}},
    // machine files
    {"machines/axis_limit_nan.toml", {"axes.X.max_mm = nan", "finite"}},
    {"machines/axis_acceleration_zero.toml", {"axes.X.max_acceleration_mm_per_s2 = 0.0", "must be > 0"}},
    {"machines/axis_acceleration_negative.toml", {"axes.Y.max_acceleration_mm_per_s2 = -1000.0", "must be > 0"}},
    {"machines/axis_acceleration_inf.toml", {"axes.Z.max_acceleration_mm_per_s2 = inf", "finite"}},
    {"machines/axis_acceleration_string.toml", {"axes.X.max_acceleration_mm_per_s2 = \"1000\"", "must be a number"}},
    {"machines/rotary_acceleration_zero.toml", {"rotary.C.max_acceleration_deg_per_s2 = 0.0", "must be > 0"}},
    {"machines/rotary_acceleration_negative.toml", {"rotary.C.max_acceleration_deg_per_s2 = -3000.0", "must be > 0"}},
    {"machines/rotary_acceleration_inf.toml", {"rotary.C.max_acceleration_deg_per_s2 = inf", "finite"}},
    {"machines/rotary_acceleration_string.toml",
     {"rotary.C.max_acceleration_deg_per_s2 = \"3000 deg/s^2\"", "must be a number"}},
    {"machines/work_offset_inf.toml", {"machine.work_offset_mm = [0.0, inf, 0.0]", "finite"}},
    {"machines/safe_z_nan.toml", {"machine.safe_z_mm = nan", "finite"}},
    {"machines/rotary_letter_duplicate.toml", {"rotary.C.letter = \"C\"", "letters must differ"}},
    {"machines/rotary_three_axes.toml", {"rotary = 3", "at most 2"}},
    {"machines/extension_path.toml", {"dialect.extension = \"ngc/../../x\"", "letters or digits"}},
    {"machines/line_step_zero.toml", {"dialect.line_step = 0", ">= 1"}},
    {"machines/line_start_huge.toml", {"dialect.line_start = 99999999999", "out of range"}},
    {"machines/empty.toml", {": machine: missing"}},
    {"machines/placeholder_unknown.toml", {"dialect.program_start", "unknown or unclosed placeholder \"{foo}\""}},
    {"machines/placeholder_unclosed.toml", {"dialect.tool_change", "\"{tool M6\""}},
    {"machines/work_offset_newline.toml", {"machine.work_offset_code", "line break"}},
    {"machines/program_end_newline.toml", {"dialect.program_end", "line break"}},
    // toolpath files
    {"toolpaths/operation_traversal.csv", {":1:", "operation = \"../../../elsewhere/pwn\"", "1 to 100 letters"}},
    {"toolpaths/header_unknown_field.csv", {":1:", "color=red", "allowed keys"}},
    {"toolpaths/feed_inf.csv", {":1:", "feed_mm_per_min", "finite"}},
    {"toolpaths/feed_huge.csv", {":1:", "feed_mm_per_min = 1e308 is out of range"}},
    {"toolpaths/column_renamed.csv", {":2:", "column header must be"}},
    {"toolpaths/pose_gap.csv", {":5:", "pose 3 where pose 2 was expected"}},
    {"toolpaths/pose_repeated.csv", {":5:", "pose 1 where pose 2 was expected"}},
    {"toolpaths/line_too_long.csv", {":5:", "longer than 8192 characters"}},
    {"toolpaths/shape_unknown.csv", {":1:", "shape = \"round\"; allowed: ball, flat, bull"}},
    {"toolpaths/corner_radius_on_ball.csv", {":1:", "only a bull nose has a corner radius"}},
    {"toolpaths/corner_radius_not_below_radius.csv", {":1:", "< radius_mm = 0.5"}},
};

/// The file a job's error is in when it is not the job itself.
std::string located_in(const std::string& job_file) {
  if (job_file == "tests/data/bad/machine_file_bad.toml") return "tests/data/bad/machines/axis_min_above_max.toml";
  if (job_file == "tests/data/bad/machine_placeholder_unknown.toml") return "tests/data/bad/machines/placeholder_unknown.toml";
  if (job_file == "tests/data/bad/machine_newline_injection.toml") return "tests/data/bad/machines/work_offset_newline.toml";
  return job_file;
}

void expect_message(const std::string& name, const std::string& err) {
  const auto it = kExpected.find(name);
  if (it == kExpected.end()) return;
  for (const std::string& fragment : it->second) EXPECT_NE(err.find(fragment), std::string::npos) << fragment << "\n" << err;
}

/// The bounds every run on bad input keeps: refused, not crashed, within the time and memory bounds.
void expect_refused(const CommandResult& r, int exit_code = 2) {
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_LT(peak_child_memory_kib(), kMemoryBound_kib);
}

std::string name_of(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param.substr(0, info.param.find('.'));
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

class BadJobFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadJobFile, RunExitsTwoNamingTheKeyOrLineAndWritesNothing) {
  const std::string file = "tests/data/bad/" + GetParam();
  const fs::path out = fresh_dir("bad", "job-" + GetParam());
  const CommandResult r = run_command(kTimeBound + kExe + " run " + file + " --out " + out.string(), kSource);
  expect_refused(r);
  EXPECT_TRUE(names_key_or_line(r.err, located_in(file))) << r.err;
  expect_message(GetParam(), r.err);
  EXPECT_TRUE(empty_or_absent(out)) << out;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadJobFile, ::testing::ValuesIn(files_in("tests/data/bad")), name_of);

class BadMachineFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadMachineFile, PostExitsTwoNamingTheKeyOrLineAndWritesNothing) {
  const std::string file = kSource + "/tests/data/bad/machines/" + GetParam();  // post names it as given
  const fs::path out = fresh_dir("bad", "machine-" + GetParam());
  fs::create_directories(out);
  const CommandResult r = run_command(kTimeBound + kExe + " post tests/data/short.toolpath.csv --machine " + file +
                                          " --out " + (out / "program.ngc").string(),
                                      kSource);
  expect_refused(r);
  EXPECT_TRUE(names_key_or_line(r.err, file)) << r.err;
  expect_message("machines/" + GetParam(), r.err);
  EXPECT_TRUE(empty_or_absent(out)) << out;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadMachineFile, ::testing::ValuesIn(files_in("tests/data/bad/machines")), name_of);

class BadToolpathFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadToolpathFile, PostExitsTwoNamingTheLineAndWritesNothing) {
  const std::string file = "tests/data/bad/toolpaths/" + GetParam();
  const CommandResult r =
      run_command(kTimeBound + kExe + " post " + file + " --machine linuxcnc-xyzc", kSource);  // the default --out
  expect_refused(r);
  EXPECT_TRUE(names_key_or_line(r.err, file)) << r.err;
  expect_message("toolpaths/" + GetParam(), r.err);
  // Nothing written beside the file (the default output folder).
  for (const auto& e : fs::directory_iterator(fs::path(kSource) / "tests/data/bad/toolpaths")) {
    EXPECT_EQ(e.path().extension(), ".csv") << e.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadToolpathFile, ::testing::ValuesIn(files_in("tests/data/bad/toolpaths", ".csv")),
                         name_of);

TEST(BadInputCorpus, HoldsAtLeast128Files) {  // 98 before hardening round 2, which added more than 30
  EXPECT_GE(files_in("tests/data/bad").size() + files_in("tests/data/bad/machines").size() +
                files_in("tests/data/bad/toolpaths", ".csv").size(),
            128u);
}

TEST(BadInputCorpus, PostStopsReadingAToolpathAtItsPoseBound) {
  const CommandResult r = run_command(kTimeBound + kExe +
                                          " post tests/data/short.toolpath.csv --machine linuxcnc-xyzc --max-poses 5 "
                                          "--out /nonexistent/program.ngc",
                                      kSource);
  expect_refused(r);
  EXPECT_NE(r.err.find("tests/data/short.toolpath.csv:8: max_poses = 5: the toolpath holds more poses"),
            std::string::npos)
      << r.err;
}

TEST(BadInputCorpus, PostOptionsOutsideTheirRangesAreRefused) {
  for (const char* option : {"--feed inf", "--feed 1e308", "--feed 1e-300", "--spindle 1e308", "--spindle 0",
                             "--tool-number 1000000", "--tolerance 1e300"}) {
    const fs::path out = fresh_dir("bad", "post-option");
    fs::create_directories(out);
    const CommandResult r = run_command(kTimeBound + kExe + " post tests/data/short.toolpath.csv --machine linuxcnc-xyzc " +
                                            option + " --out " + (out / "p.ngc").string(),
                                        kSource);
    expect_refused(r);
    const std::string name = std::string(option).substr(0, std::string(option).find(' '));
    EXPECT_NE(r.err.find("helicam: error: " + name + " = "), std::string::npos) << option << "\n" << r.err;
    EXPECT_TRUE(fs::is_empty(out)) << option;
    fs::remove_all(out);
  }
}

/// A file of `bytes` bytes: `head`, then comment lines.
void write_big(const fs::path& p, const std::string& head, std::size_t bytes) {
  std::ofstream out(p, std::ios::binary);
  out << head;
  const std::string line = "# " + std::string(77, 'x') + "\n";
  for (std::size_t n = head.size(); n < bytes; n += line.size()) out << line;
}

TEST(BadInputCorpus, TenMegabyteJobAndMachineFilesAreRefusedUnread) {
  const fs::path dir = fresh_dir("bad", "ten-mb");
  fs::create_directories(dir);
  write_big(dir / "job.toml", "[design]\nU = 2\nz_E = 40\nlambda = 0.7\nh_mm = 6.0\nR_f_mm = 30.0\nR_a_mm = 45.0\n",
            10u << 20);
  write_big(dir / "machine.toml", "[machine]\nname = \"big\"\n", 10u << 20);
  const fs::path out = dir / "out";
  const CommandResult job = run_command(kTimeBound + kExe + " run " + (dir / "job.toml").string() + " --out " + out.string());
  EXPECT_EQ(job.exit_code, 2) << job.err;
  EXPECT_NE(job.err.find((dir / "job.toml").string() + ": job file is "), std::string::npos) << job.err;
  EXPECT_NE(job.err.find("allowed: at most 1048576 bytes"), std::string::npos) << job.err;
  EXPECT_FALSE(fs::exists(out));
  fs::create_directories(out);
  const CommandResult machine =
      run_command(kTimeBound + kExe + " post " + kSource + "/tests/data/short.toolpath.csv --machine " +
                  (dir / "machine.toml").string() + " --out " + (out / "program.ngc").string());
  EXPECT_EQ(machine.exit_code, 2) << machine.err;
  EXPECT_NE(machine.err.find((dir / "machine.toml").string() + ": machine file is "), std::string::npos) << machine.err;
  EXPECT_TRUE(fs::is_empty(out));
  fs::remove_all(dir);
}

}  // namespace
