// The setup sheet in a real browser: `helicam run`, `verify` and `preview` on a small job write report.html; Debian's
// headless chromium loads it with no console message, its DOM holds every operation's row with the figures of
// report.json, and a screenshot shows the 3D view drawn (WebGL through SwiftShader): the canvas is not blank.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <filesystem>
#include <regex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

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


/// The text of the cell `key` in the row of operation `op`, or "(missing)".
std::string cell(const std::string& dom, const std::string& op, const std::string& key) {
  const std::regex row("<tr data-operation=\"" + op + "\"[^>]*>(.*?)</tr>");
  std::smatch m;
  if (!std::regex_search(dom, m, row)) return "(missing)";
  const std::string cells = m[1].str();
  std::smatch c;
  if (!std::regex_search(cells, c, std::regex("<td data-key=\"" + key + "\">(?:<a [^>]*>)?([^<]*)"))) return "(missing)";
  return c[1].str();
}

/// Standard deviation of the grey values over a rectangle of the picture, and the share of pixels that differ
/// from the rectangle's most common value by more than 8 of 255.
std::pair<double, double> spread(const fs::path& png, int x, int y, int w, int h) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  const int comps = image->GetNumberOfScalarComponents();
  std::vector<double> grey;
  std::map<int, int> histogram;
  for (int j = y; j < y + h; ++j) {
    for (int i = x; i < x + w; ++i) {
      // VTK's rows go bottom up; the screenshot's top-left is row dims[1] - 1.
      const auto* p = static_cast<unsigned char*>(image->GetScalarPointer(i, dims[1] - 1 - j, 0));
      const double g = comps >= 3 ? (p[0] + p[1] + p[2]) / 3.0 : p[0];
      grey.push_back(g);
      ++histogram[static_cast<int>(g)];
    }
  }
  const auto n = static_cast<double>(grey.size());
  double mean = 0.0;
  for (const double g : grey) mean += g / n;
  double var = 0.0;
  for (const double g : grey) var += (g - mean) * (g - mean) / n;
  const int background = std::max_element(histogram.begin(), histogram.end(),
                                          [](const auto& a, const auto& b) { return a.second < b.second; })->first;
  double differing = 0.0;
  for (const double g : grey) differing += std::abs(g - background) > 8.0 ? 1.0 / n : 0.0;
  return {std::sqrt(var), differing};
}

class Sheet : public ::testing::TestWithParam<std::string> {};

TEST_P(Sheet, LoadsWithoutErrorsListsEveryOperationAndDrawsTheView) {
  const std::string command = GetParam();
  const fs::path out = fs::temp_directory_path() / ("helicam-sheet-" + command + "-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = run_command(kExe + " " + command + " tests/data/sheet-small.toml -q --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path page = out / "report.html";
  ASSERT_TRUE(fs::is_regular_file(page));
  const json report = json::parse(slurp(out / "report.json"));

  const helicam::test::PageLoad load = helicam::test::load_page(page);
  ASSERT_EQ(load.exit_code, 0);
  for (const std::string& line : load.console) ADD_FAILURE() << "console: " << line;
  EXPECT_NE(load.dom.find("data-drawn=\"yes\""), std::string::npos) << "the viewer did not finish drawing";
  ASSERT_GE(report["operations"].size(), 2u);
  for (const json& op : report["operations"]) {
    const std::string name = op["name"];
    EXPECT_EQ(cell(load.dom, name, "passes"), std::to_string(op["passes"].get<int>())) << name;
    EXPECT_EQ(cell(load.dom, name, "poses"), std::to_string(op["poses"].get<int>())) << name;
    // preview posts nothing: no program, so no blocks (null in the report, "-" on the sheet)
    EXPECT_EQ(op["blocks"].is_null(), command == "preview") << name;
    EXPECT_EQ(cell(load.dom, name, "blocks"), op["blocks"].is_null() ? "-" : std::to_string(op["blocks"].get<int>()))
        << name;
    EXPECT_EQ(cell(load.dom, name, "machining_time_min"), fmt::format("{:.1f}", op["machining_time_min"].get<double>()))
        << name;
    EXPECT_EQ(cell(load.dom, name, "cut_length_m"), fmt::format("{:.2f}", op["cut_length_mm"].get<double>() / 1000.0))
        << name;
    EXPECT_EQ(cell(load.dom, name, "machine"), op["machine"].get<std::string>()) << name;
    EXPECT_EQ(cell(load.dom, name, "result"), "ok") << name;
    EXPECT_EQ(cell(load.dom, name, "simulated").find("not simulated") == std::string::npos, command == "verify") << name;
  }
  for (const json& t : report["tools"]) {
    EXPECT_NE(load.dom.find("data-tool=\"" + t["name"].get<std::string>() + "\""), std::string::npos);
  }

  // The canvas as the page placed it: "left,top,width,height" in CSS pixels of the same window.
  std::smatch rect;
  ASSERT_TRUE(std::regex_search(load.dom, rect, std::regex("data-rect=\"(\\d+),(\\d+),(\\d+),(\\d+)\"")));
  const int x = std::stoi(rect[1]), y = std::stoi(rect[2]), w = std::stoi(rect[3]), h = std::stoi(rect[4]);
  ASSERT_GT(w, 200);
  ASSERT_GT(h, 200);
  ASSERT_LE(x + w, helicam::test::kWindowWidth);
  ASSERT_LE(y + h, helicam::test::kWindowHeight);
  const fs::path png = out / "screenshot.png";
  ASSERT_EQ(helicam::test::screenshot(page, png), 0);
  const auto [sigma, differing] = spread(png, x + 2, y + 2, w - 4, h - 4);
  EXPECT_GT(sigma, 10.0) << "the 3D view looks blank";
  EXPECT_GT(differing, 0.03) << "the 3D view looks blank";
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Commands, Sheet, ::testing::Values("run", "verify", "preview"));

TEST(SheetOfARoughing, LoadsWithoutErrorsAndShowsTheRoughingsToleranceAndTools) {
  const fs::path out = fs::temp_directory_path() / ("helicam-sheet-rough-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = run_command(kExe + " run tests/data/rough-small.toml -q --out " + out.string(), kSource);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json report = json::parse(slurp(out / "report.json"));
  const helicam::test::PageLoad load = helicam::test::load_page(out / "report.html");
  ASSERT_EQ(load.exit_code, 0);
  for (const std::string& line : load.console) ADD_FAILURE() << "console: " << line;
  EXPECT_NE(load.dom.find("data-drawn=\"yes\""), std::string::npos) << "the viewer did not finish drawing";
  for (const json& op : report["operations"]) {
    const std::string name = op["name"];
    EXPECT_EQ(cell(load.dom, name, "poses"), std::to_string(op["poses"].get<int>())) << name;
    EXPECT_EQ(cell(load.dom, name, "result"), "ok") << name;
    // No scallop target ("-"), the rings' chord tolerance and the roughing's gouge tolerance [um].
    EXPECT_EQ(cell(load.dom, name, "tolerances"), "- / 5.000 / 10.000 / 5.000") << name;
  }
  for (const char* tool : {"flat4", "bull2"}) {
    EXPECT_NE(load.dom.find("data-tool=\"" + std::string(tool) + "\""), std::string::npos) << tool;
  }
  fs::remove_all(out);
}

}  // namespace
