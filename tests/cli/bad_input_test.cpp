// The bad-input corpus tests/data/bad/ (job files) and tests/data/bad/machines/ (machine files), every file run
// through the helicam program with a time bound: each must end with exit 2 (never a crash, a hang or exit 1), a
// message naming the file and the key or line, and no output written. Plus 10 MB files made at test time.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <cctype>
#include <string>
#include <vector>

#include "../support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using helicam::test::CommandResult;
using helicam::test::run_command;

const std::string kExe = HELICAM_EXE;
const std::string kSource = HELICAM_SOURCE_DIR;
/// Every run is killed after this long: a hang fails the test instead of blocking the suite.
const std::string kTimeBound = "timeout -s KILL 120 ";

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(kSource) / dir)) {
    if (e.is_regular_file() && e.path().extension() == ".toml") out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("helicam-bad-" + name);
  fs::remove_all(dir);
  return dir;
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
    {"scallop_nan.toml", {"operation[0].scallop_mm = nan"}},
    {"scallop_tiny.toml", {"operation[0].scallop_mm = 1e-12", ">= 1e-06 mm"}},
    {"gouge_tolerance_tiny.toml", {"operation[0].gouge_tolerance_mm = 1e-10", ">= 1e-06 mm"}},
    {"feed_negative.toml", {"operation[0].feed_mm_per_min = -600", "> 0 mm/min"}},
    {"spindle_inf.toml", {"operation[0].spindle_rpm = inf"}},
    {"verify_cell_tiny.toml", {"operation[0].verify_cell_mm = 1e-9", ">= 0.001 mm"}},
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
    // machine files
    {"machines/axis_limit_nan.toml", {"axes.X.max_mm = nan", "finite"}},
    {"machines/work_offset_inf.toml", {"machine.work_offset_mm = [0.0, inf, 0.0]", "finite"}},
    {"machines/safe_z_nan.toml", {"machine.safe_z_mm = nan", "finite"}},
    {"machines/rotary_letter_duplicate.toml", {"rotary.C.letter = \"C\"", "letters must differ"}},
    {"machines/rotary_three_axes.toml", {"rotary = 3", "at most 2"}},
    {"machines/extension_path.toml", {"dialect.extension = \"ngc/../../x\"", "letters or digits"}},
    {"machines/line_step_zero.toml", {"dialect.line_step = 0", ">= 1"}},
    {"machines/line_start_huge.toml", {"dialect.line_start = 99999999999", "out of range"}},
    {"machines/empty.toml", {": machine: missing"}},
};

/// The file a job's error is in when it is not the job itself.
std::string located_in(const std::string& job_file) {
  if (job_file == "tests/data/bad/machine_file_bad.toml") return "tests/data/bad/machines/axis_min_above_max.toml";
  return job_file;
}

void expect_message(const std::string& name, const std::string& err) {
  const auto it = kExpected.find(name);
  if (it == kExpected.end()) return;
  for (const std::string& fragment : it->second) EXPECT_NE(err.find(fragment), std::string::npos) << fragment << "\n" << err;
}

std::string name_of(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param.substr(0, info.param.find('.'));
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

class BadJobFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadJobFile, RunExitsTwoNamingTheKeyOrLineAndWritesNothing) {
  const std::string file = "tests/data/bad/" + GetParam();
  const fs::path out = fresh_dir("job-" + GetParam());
  const CommandResult r = run_command(kTimeBound + kExe + " run " + file + " --out " + out.string(), kSource);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(names_key_or_line(r.err, located_in(file))) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  expect_message(GetParam(), r.err);
  EXPECT_TRUE(empty_or_absent(out)) << out;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadJobFile, ::testing::ValuesIn(files_in("tests/data/bad")), name_of);

class BadMachineFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadMachineFile, PostExitsTwoNamingTheKeyOrLineAndWritesNothing) {
  const std::string file = kSource + "/tests/data/bad/machines/" + GetParam();  // post names it as given
  const fs::path out = fresh_dir("machine-" + GetParam());
  fs::create_directories(out);
  const CommandResult r = run_command(kTimeBound + kExe + " post tests/data/short.toolpath.csv --machine " + file +
                                          " --out " + (out / "program.ngc").string(),
                                      kSource);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(names_key_or_line(r.err, file)) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  expect_message("machines/" + GetParam(), r.err);
  EXPECT_TRUE(empty_or_absent(out)) << out;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadMachineFile, ::testing::ValuesIn(files_in("tests/data/bad/machines")), name_of);

TEST(BadInputCorpus, HoldsAtLeastFortyFiles) {
  EXPECT_GE(files_in("tests/data/bad").size() + files_in("tests/data/bad/machines").size(), 40u);
}

/// A file of `bytes` bytes: `head`, then comment lines.
void write_big(const fs::path& p, const std::string& head, std::size_t bytes) {
  std::ofstream out(p, std::ios::binary);
  out << head;
  const std::string line = "# " + std::string(77, 'x') + "\n";
  for (std::size_t n = head.size(); n < bytes; n += line.size()) out << line;
}

TEST(BadInputCorpus, TenMegabyteJobAndMachineFilesAreRefusedUnread) {
  const fs::path dir = fresh_dir("ten-mb");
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
