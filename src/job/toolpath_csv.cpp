#include "helicam/job/toolpath_csv.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "helicam/core/error.hpp"

namespace helicam::job {

namespace {

const char* feed_name(toolpath::FeedKind k) {
  switch (k) {
    case toolpath::FeedKind::Rapid: return "rapid";
    case toolpath::FeedKind::Feed: return "feed";
    case toolpath::FeedKind::Link: return "link";
    case toolpath::FeedKind::Plunge: return "plunge";
    case toolpath::FeedKind::Retract: return "retract";
  }
  return "?";
}

}  // namespace

std::string toolpath_csv(const toolpath::Toolpath& path, const ToolpathOrigin& origin) {
  std::string out = fmt::format("# helicam toolpath, ball_radius_mm={}, operation={}, part={}, tool={}\n",
                                path.ball_radius_mm, origin.operation, origin.part, origin.tool);
  out +=
      "pose,move,screw_angle_rad,screw_pitch_mm_per_rad,feed,pass,center_x_mm,center_y_mm,center_z_mm,axis_x,axis_y,"
      "axis_z,contact_x_mm,contact_y_mm,contact_z_mm,flank,flank2,r_mm,phi_rad,flags\n";
  out.reserve(out.size() + path.poses.size() * 260);
  for (std::size_t i = 0; i < path.poses.size(); ++i) {
    const toolpath::Pose& p = path.poses[i];
    const char* move = "start";
    double angle = 0.0;
    double pitch = 0.0;
    if (i > 0) {
      if (const auto* screw = std::get_if<toolpath::ScrewMove>(&path.moves[i - 1])) {
        move = "screw";
        angle = screw->angle_rad;
        pitch = screw->pitch_mm_per_rad;
      } else {
        move = "line";
      }
    }
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", i, move,
                   angle, pitch, feed_name(p.feed), p.pass, p.center_mm.x(), p.center_mm.y(), p.center_mm.z(),
                   p.axis.x(), p.axis.y(), p.axis.z(), p.contact_mm.x(), p.contact_mm.y(), p.contact_mm.z(), p.flank,
                   p.flank2, p.r_mm, p.phi_rad, p.flags);
  }
  return out;
}

namespace {

constexpr int kColumns = 20;
constexpr double kMaxIndex = 2147483647.0;   // pass and flank indices are ints
constexpr double kMaxLengthMm = 1e6;         // coordinates and radii: a part within a kilometre of its origin
constexpr double kMaxScrewRad = 2000.0 * 3.14159265358979323846;  // a screw of at most 1000 turns

[[noreturn]] void malformed(const std::string& file, int line, const std::string& what) {
  throw core::InvalidInput({{file, "", line, 0, "", "not a helicam toolpath file: " + what}});
}

double number(const std::string& text, const std::string& file, int line, const char* column) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    malformed(file, line, fmt::format("column {} = \"{}\" is not a finite number", column, text));
  }
  return v;
}

/// A number column in [-limit, limit].
double bounded(const std::string& text, const std::string& file, int line, const char* column, double limit) {
  const double v = number(text, file, line, column);
  if (std::abs(v) > limit) {
    malformed(file, line, fmt::format("column {} = \"{}\" is out of range; allowed: |value| <= {}", column, text,
                                      core::format_number(limit)));
  }
  return v;
}

/// An integer column: a whole number in [lo, hi].
double whole(const std::string& text, const std::string& file, int line, const char* column, double lo, double hi) {
  const double v = number(text, file, line, column);
  if (v != std::floor(v) || v < lo || v > hi) {
    malformed(file, line, fmt::format("column {} = \"{}\" must be an integer in [{}, {}]", column, text,
                                      core::format_number(lo), core::format_number(hi)));
  }
  return v;
}

toolpath::FeedKind feed_kind(const std::string& text, const std::string& file, int line) {
  for (const toolpath::FeedKind k : {toolpath::FeedKind::Rapid, toolpath::FeedKind::Feed, toolpath::FeedKind::Link,
                                     toolpath::FeedKind::Plunge, toolpath::FeedKind::Retract}) {
    if (text == feed_name(k)) return k;
  }
  malformed(file, line, fmt::format("feed = \"{}\"; allowed: rapid, feed, link, plunge, retract", text));
}

}  // namespace

toolpath::Toolpath read_toolpath_csv(const std::filesystem::path& file, ToolpathOrigin* origin) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw core::IoError(fmt::format("{}: cannot open toolpath file", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw core::IoError(fmt::format("{}: error while reading toolpath file", file.string()));
  return parse_toolpath_csv(text.str(), file.string(), origin);
}

toolpath::Toolpath parse_toolpath_csv(std::string_view text, const std::string& file, ToolpathOrigin* origin) {
  std::istringstream in{std::string(text)};
  std::string line;
  int number_of_line = 1;
  if (!std::getline(in, line) || line.rfind("# helicam toolpath", 0) != 0) {
    malformed(file, 1, "the first line must start with \"# helicam toolpath\"");
  }
  toolpath::Toolpath path;
  ToolpathOrigin meta;
  std::stringstream fields(line.substr(line.find(',') == std::string::npos ? line.size() : line.find(',') + 1));
  for (std::string field; std::getline(fields, field, ',');) {
    const auto eq = field.find('=');
    if (eq == std::string::npos) continue;
    std::string key = field.substr(0, eq);
    key.erase(0, key.find_first_not_of(' '));
    const std::string value = field.substr(eq + 1);
    if (key == "ball_radius_mm") path.ball_radius_mm = bounded(value, file, 1, "ball_radius_mm", kMaxLengthMm);
    if (key == "operation") meta.operation = value;
    if (key == "part") meta.part = value;
    if (key == "tool") meta.tool = value;
  }
  if (!(path.ball_radius_mm > 0.0)) malformed(file, 1, "ball_radius_mm must be given and > 0");
  ++number_of_line;
  if (!std::getline(in, line) || line.rfind("pose,move,", 0) != 0) malformed(file, 2, "the column header is missing");
  std::vector<std::string> cells;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (line.empty()) continue;
    cells.clear();
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    if (cells.size() != kColumns) {
      malformed(file, number_of_line, fmt::format("{} columns; allowed: {}", cells.size(), kColumns));
    }
    const auto num = [&](int i, const char* column, double limit = kMaxLengthMm) {
      return bounded(cells[static_cast<std::size_t>(i)], file, number_of_line, column, limit);
    };
    toolpath::Pose p;
    p.feed = feed_kind(cells[4], file, number_of_line);
    const auto integer = [&](int i, const char* column, double lo, double hi) {
      return whole(cells[static_cast<std::size_t>(i)], file, number_of_line, column, lo, hi);
    };
    p.pass = static_cast<int>(integer(5, "pass", -1, kMaxIndex));
    p.center_mm = {num(6, "center_x_mm"), num(7, "center_y_mm"), num(8, "center_z_mm")};
    p.axis = Eigen::Vector3d(num(9, "axis_x"), num(10, "axis_y"), num(11, "axis_z"));
    if (std::abs(p.axis.norm() - 1.0) > 1e-9) malformed(file, number_of_line, "the tool axis is not a unit vector");
    p.contact_mm = {num(12, "contact_x_mm"), num(13, "contact_y_mm"), num(14, "contact_z_mm")};
    p.flank = static_cast<int>(integer(15, "flank", -1, kMaxIndex));
    p.flank2 = static_cast<int>(integer(16, "flank2", -1, kMaxIndex));
    p.r_mm = num(17, "r_mm");
    p.phi_rad = num(18, "phi_rad", kMaxScrewRad);
    p.flags = static_cast<std::uint32_t>(integer(19, "flags", 0, 4294967295.0));
    const std::string& move = cells[1];
    if (path.poses.empty()) {
      if (move != "start") malformed(file, number_of_line, "the first pose's move must be \"start\"");
    } else if (move == "screw") {
      path.moves.push_back(toolpath::ScrewMove{num(2, "screw_angle_rad", kMaxScrewRad), num(3, "screw_pitch_mm_per_rad")});
    } else if (move == "line") {
      path.moves.push_back(toolpath::LinearMove{});
    } else {
      malformed(file, number_of_line, fmt::format("move = \"{}\"; allowed: line, screw (start on the first row)", move));
    }
    path.poses.push_back(p);
  }
  if (path.poses.empty()) malformed(file, number_of_line, "no poses");
  if (origin) *origin = meta;
  return path;
}

}  // namespace helicam::job
