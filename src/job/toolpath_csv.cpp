#include "helicam/job/toolpath_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "helicam/core/error.hpp"
#include "helicam/job/bounds.hpp"
#include "helicam/job/job_file.hpp"

namespace helicam::job {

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

namespace {

constexpr std::string_view kColumnHeader =
    "pose,move,screw_angle_rad,screw_pitch_mm_per_rad,feed,pass,center_x_mm,center_y_mm,center_z_mm,axis_x,axis_y,"
    "axis_z,contact_x_mm,contact_y_mm,contact_z_mm,flank,flank2,r_mm,phi_rad,flags";

/// Free text in a header field: '%', ',', '=' and control characters as %XX, so the field stays one field of one line.
std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '%' || c == ',' || c == '=' || u < 0x20 || u == 0x7f) out += fmt::format("%{:02X}", u);
    else out += c;
  }
  return out;
}

std::string holder_text(const std::vector<toolpath::HolderSegment>& holder) {
  std::string out;
  for (const toolpath::HolderSegment& h : holder) {
    out += fmt::format("{}{}:{}:{}", out.empty() ? "" : ";", h.length_mm, h.radius_bottom_mm, h.radius_top_mm);
  }
  return out;
}

}  // namespace

std::string toolpath_csv(const toolpath::Toolpath& path, const ToolpathOrigin& origin) {
  for (const auto& [field, name] : {std::pair{"operation", &origin.operation}, std::pair{"part", &origin.part},
                                    std::pair{"tool", &origin.tool}}) {
    if (!name->empty() && !valid_name(*name)) {
      throw core::InvalidInput({{"", field, 0, 0, *name, std::string(kNameRule) + " (it goes into the toolpath file)"}});
    }
  }
  if (origin.tool_shape && origin.tool_shape->radius_mm != path.ball_radius_mm) {
    // The file gives the tool one radius, ball_radius_mm: a corner radius read back against another would change
    // the tool.
    throw core::InvalidInput({{"", "radius_mm", 0, 0, core::format_number(origin.tool_shape->radius_mm),
                               fmt::format("the tool's radius must be the toolpath's ball_radius_mm = {}, the tool "
                                           "radius the poses were planned for",
                                           core::format_number(path.ball_radius_mm))}});
  }
  if (origin.tool_shape && (origin.tool_shape->shape != path.shape ||
                            toolpath::corner_radius_of(*origin.tool_shape) != toolpath::cl_height_mm(path))) {
    // The file names the end once, with the tool: the path must be planned for that end.
    throw core::InvalidInput({{"", "shape", 0, 0, toolpath::shape_name(origin.tool_shape->shape),
                               fmt::format("the tool's end must be the one the toolpath was planned for ({}, CL point {} "
                                           "above the tip)",
                                           toolpath::shape_name(path.shape),
                                           core::format_number(toolpath::cl_height_mm(path)))}});
  }
  std::string out = fmt::format("# helicam toolpath, ball_radius_mm={}, operation={}, part={}, tool={}",
                                path.ball_radius_mm, origin.operation, origin.part, origin.tool);
  if (!origin.job.empty()) out += ", job=" + escaped(origin.job);
  const auto number = [&](const char* key, const auto& v) {
    if (v) out += fmt::format(", {}={}", key, *v);
  };
  number("feed_mm_per_min", origin.feed_mm_per_min);
  number("rapid_mm_per_min", origin.rapid_mm_per_min);
  number("spindle_rpm", origin.spindle_rpm);
  number("tool_number", origin.tool_number);
  number("post_tolerance_mm", origin.post_tolerance_mm);
  number("path_tolerance_mm", origin.path_tolerance_mm);
  if (!origin.tolerances.empty()) out += ", tolerances=" + escaped(origin.tolerances);
  if (!origin.header_part.empty()) out += ", header_part=" + escaped(origin.header_part);
  if (!origin.setup.empty()) out += ", setup=" + escaped(origin.setup);
  if (!origin.tool_text.empty()) out += ", tool_text=" + escaped(origin.tool_text);
  if (!origin.stock.empty()) out += ", stock=" + escaped(origin.stock);
  if (!origin.tool_list.empty()) {
    std::string joined;
    for (const std::string& t : origin.tool_list) joined += (joined.empty() ? "" : "\n") + t;
    out += ", tool_list=" + escaped(joined);
  }
  if (const auto& t = origin.tool_shape) {
    out += fmt::format(", flute_length_mm={}, taper_angle_rad={}, neck_radius_mm={}, neck_length_mm={}, "
                       "shank_radius_mm={}, shank_length_mm={}, holder={}",
                       t->flute_length_mm, t->taper_angle_rad, t->neck_radius_mm, t->neck_length_mm, t->shank_radius_mm,
                       t->shank_length_mm, holder_text(t->holder));
    // A ball's file stays as before the shapes: shape and corner radius only for the other ends.
    if (t->shape != toolpath::ToolShape::Ball) out += ", shape=" + toolpath::shape_name(t->shape);
    if (t->shape == toolpath::ToolShape::Bull) out += fmt::format(", corner_radius_mm={}", t->corner_radius_mm);
  }
  out += "\n";
  out += kColumnHeader;
  out += "\n";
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

namespace {

/// Most characters of one line: a row is under 400, the first line under 2000 (names of at most 100 characters).
constexpr std::size_t kMaxLine = 8192;

/// The next line of `in` without its LF or CRLF end; false at the end of the input. A line longer than kMaxLine is
/// malformed (so a file without line breaks is never read whole).
bool next_line(std::streambuf& in, std::string& line, const std::string& file, int number) {
  line.clear();
  for (int c = in.sbumpc(); c != std::char_traits<char>::eof(); c = in.sbumpc()) {
    if (c == '\n') {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
    if (line.size() == kMaxLine) malformed(file, number, fmt::format("the line is longer than {} characters", kMaxLine));
    line += static_cast<char>(c);
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return !line.empty();
}

std::string unescaped(const std::string& text, const std::string& file, const char* key) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    unsigned value = 0;
    const bool whole = i + 2 < text.size();
    const auto [end, ec] = std::from_chars(text.data() + i + 1, text.data() + (whole ? i + 3 : i + 1), value, 16);
    if (!whole || ec != std::errc() || end != text.data() + i + 3) {
      malformed(file, 1, fmt::format("{} = \"{}\": a '%' must be followed by two hex digits", key, text));
    }
    out += static_cast<char>(value);
    i += 2;
  }
  return out;
}

/// The ranges of the header's numbers: those of the job file's keys (docs/job-file.md).
double header_number(const std::string& text, const std::string& file, const char* key, double lo, double hi) {
  const double v = number(text, file, 1, key);
  if (v < lo || v > hi) {
    malformed(file, 1, fmt::format("{} = {} is out of range; allowed: {} to {}", key, text, core::format_number(lo),
                                   core::format_number(hi)));
  }
  return v;
}

std::vector<toolpath::HolderSegment> holder_of(const std::string& text, const std::string& file) {
  std::vector<toolpath::HolderSegment> holder;
  std::stringstream pieces(text);
  for (std::string piece; std::getline(pieces, piece, ';');) {
    std::stringstream parts(piece);
    std::string l, rb, rt, extra;
    if (!std::getline(parts, l, ':') || !std::getline(parts, rb, ':') || !std::getline(parts, rt, ':') ||
        std::getline(parts, extra, ':') || holder.size() == static_cast<std::size_t>(kMaxHolderPieces)) {
      malformed(file, 1, fmt::format("holder = \"{}\": allowed: up to {} pieces length:radius_bottom:radius_top, "
                                     "separated by ';'", text, kMaxHolderPieces));
    }
    holder.push_back({header_number(l, file, "holder length", 0.0, kMaxToolLength_mm),
                      header_number(rb, file, "holder radius", 0.0, kMaxToolLength_mm),
                      header_number(rt, file, "holder radius", 0.0, kMaxToolLength_mm)});
  }
  return holder;
}

/// The first line: "# helicam toolpath" and its fields.
void read_header(const std::string& line, const std::string& file, toolpath::Toolpath& path, ToolpathOrigin& meta) {
  constexpr std::string_view kStart = "# helicam toolpath";
  if (line.rfind(kStart, 0) != 0) malformed(file, 1, "the first line must start with \"# helicam toolpath\"");
  std::vector<std::string> seen;
  toolpath::Tool shape;
  bool has_shape = false;
  std::stringstream fields(line.substr(kStart.size()));
  std::string field;
  std::getline(fields, field, ',');
  if (!field.empty()) malformed(file, 1, "the first line must be \"# helicam toolpath, key=value, ...\"");
  const std::vector<std::string> known = {
      "ball_radius_mm", "operation", "part", "tool", "job", "feed_mm_per_min", "rapid_mm_per_min", "spindle_rpm",
      "tool_number", "post_tolerance_mm", "path_tolerance_mm", "tolerances", "header_part", "setup", "tool_text",
      "stock", "tool_list", "flute_length_mm", "taper_angle_rad", "neck_radius_mm",
      "neck_length_mm", "shank_radius_mm", "shank_length_mm", "holder", "shape", "corner_radius_mm"};
  while (std::getline(fields, field, ',')) {
    const auto eq = field.find('=');
    std::string key = field.substr(0, eq == std::string::npos ? field.size() : eq);
    key.erase(0, key.find_first_not_of(' '));
    if (eq == std::string::npos || std::find(known.begin(), known.end(), key) == known.end()) {
      std::string names;
      for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
      malformed(file, 1, fmt::format("header field \"{}\" is not key=value with a known key; allowed keys: {}", field, names));
    }
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      malformed(file, 1, fmt::format("header field {} is given twice", key));
    }
    seen.push_back(key);
    const std::string value = field.substr(eq + 1);
    const auto name = [&](std::string& target) {
      if (!valid_name(value)) malformed(file, 1, fmt::format("{} = \"{}\": {}", key, value, kNameRule));
      target = value;
    };
    const auto length = [&](double& target) {
      target = header_number(value, file, key.c_str(), 0.0, kMaxToolLength_mm);
      has_shape = true;
    };
    if (key == "ball_radius_mm") path.ball_radius_mm = header_number(value, file, "ball_radius_mm", 0.0, kMaxToolLength_mm);
    else if (key == "operation") name(meta.operation);
    else if (key == "part") name(meta.part);
    else if (key == "tool") name(meta.tool);
    else if (key == "job") meta.job = unescaped(value, file, "job");
    else if (key == "tolerances") meta.tolerances = unescaped(value, file, "tolerances");
    else if (key == "header_part") meta.header_part = unescaped(value, file, "header_part");
    else if (key == "setup") meta.setup = unescaped(value, file, "setup");
    else if (key == "tool_text") meta.tool_text = unescaped(value, file, "tool_text");
    else if (key == "stock") meta.stock = unescaped(value, file, "stock");
    else if (key == "tool_list") {
      const std::string joined = unescaped(value, file, "tool_list");
      for (std::size_t b = 0; b <= joined.size();) {
        const std::size_t e = std::min(joined.find('\n', b), joined.size());
        meta.tool_list.push_back(joined.substr(b, e - b));
        b = e + 1;
      }
    }
    else if (key == "feed_mm_per_min") meta.feed_mm_per_min = header_number(value, file, "feed_mm_per_min", kMinFeed_mm_per_min, kMaxFeed_mm_per_min);
    else if (key == "rapid_mm_per_min") meta.rapid_mm_per_min = header_number(value, file, "rapid_mm_per_min", kMinFeed_mm_per_min, kMaxRapid_mm_per_min);
    else if (key == "spindle_rpm") meta.spindle_rpm = header_number(value, file, "spindle_rpm", kMinSpindle_rpm, kMaxSpindle_rpm);
    else if (key == "post_tolerance_mm") meta.post_tolerance_mm = header_number(value, file, "post_tolerance_mm", kMinPostTolerance_mm, kMaxPostTolerance_mm);
    else if (key == "path_tolerance_mm") meta.path_tolerance_mm = header_number(value, file, "path_tolerance_mm", kMinPathTolerance_mm, kMaxPathTolerance_mm);
    else if (key == "tool_number") {
      const double v = header_number(value, file, "tool_number", 1.0, kMaxToolNumber);
      if (v != std::floor(v)) malformed(file, 1, fmt::format("tool_number = {} must be an integer", value));
      meta.tool_number = static_cast<int>(v);
    } else if (key == "taper_angle_rad") {
      shape.taper_angle_rad = header_number(value, file, "taper_angle_rad", 0.0, 1.5707963267948966);
      has_shape = true;
    } else if (key == "flute_length_mm") length(shape.flute_length_mm);
    else if (key == "neck_radius_mm") length(shape.neck_radius_mm);
    else if (key == "neck_length_mm") length(shape.neck_length_mm);
    else if (key == "shank_radius_mm") length(shape.shank_radius_mm);
    else if (key == "shank_length_mm") length(shape.shank_length_mm);
    else if (key == "corner_radius_mm") length(shape.corner_radius_mm);
    else if (key == "holder") {
      shape.holder = holder_of(value, file);
      has_shape = true;
    } else if (key == "shape") {
      const std::optional<toolpath::ToolShape> named = toolpath::shape_named(value);
      if (!named) malformed(file, 1, fmt::format("shape = \"{}\"; allowed: ball, flat, bull", value));
      shape.shape = *named;
      has_shape = true;
    }
  }
  if (!(path.ball_radius_mm > 0.0)) malformed(file, 1, "ball_radius_mm must be given and > 0");
  if (has_shape) {
    shape.radius_mm = path.ball_radius_mm;
    const std::vector<core::Diagnostic> problems = toolpath::validate(shape);
    if (!problems.empty()) malformed(file, 1, "the tool's shape: " + core::format(problems.front()));
    meta.tool_shape = shape;
    path.shape = shape.shape;  // the end the poses are planned for: the post places the tip at its CL height
    path.corner_radius_mm = shape.shape == toolpath::ToolShape::Bull ? shape.corner_radius_mm : 0.0;
  }
}

toolpath::Toolpath parse_stream(std::streambuf& in, const std::string& file, ToolpathOrigin* origin,
                                std::size_t max_poses) {
  std::string line;
  int number_of_line = 1;
  toolpath::Toolpath path;
  ToolpathOrigin meta;
  if (!next_line(in, line, file, 1)) malformed(file, 1, "the first line must start with \"# helicam toolpath\"");
  read_header(line, file, path, meta);
  ++number_of_line;
  if (!next_line(in, line, file, 2) || line != kColumnHeader) {
    malformed(file, 2, fmt::format("the column header must be \"{}\"", kColumnHeader));
  }
  std::vector<std::string> cells;
  while (next_line(in, line, file, number_of_line + 1)) {
    ++number_of_line;
    if (line.empty()) continue;
    if (path.poses.size() == max_poses) {
      throw core::InvalidInput({{file, "max_poses", number_of_line, 0, std::to_string(max_poses),
                                 fmt::format("the toolpath holds more poses than this bound (allowed: at most {}); "
                                             "raise --max-poses or [limits] max_poses",
                                             kMostPoses)}});
    }
    cells.clear();
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    if (cells.size() != kColumns) {
      malformed(file, number_of_line, fmt::format("{} columns; allowed: {}", cells.size(), kColumns));
    }
    const auto num = [&](int i, const char* column, double limit = kMaxLengthMm) {
      return bounded(cells[static_cast<std::size_t>(i)], file, number_of_line, column, limit);
    };
    const auto integer = [&](int i, const char* column, double lo, double hi) {
      return whole(cells[static_cast<std::size_t>(i)], file, number_of_line, column, lo, hi);
    };
    const double index = integer(0, "pose", 0, kMaxIndex);
    if (index != static_cast<double>(path.poses.size())) {
      malformed(file, number_of_line, fmt::format("pose {} where pose {} was expected (poses are numbered from 0, "
                                                  "without gaps)", cells[0], path.poses.size()));
    }
    toolpath::Pose p;
    p.feed = feed_kind(cells[4], file, number_of_line);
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

}  // namespace

toolpath::Toolpath read_toolpath_csv(const std::filesystem::path& file, ToolpathOrigin* origin, std::size_t max_poses) {
  std::filebuf in;
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec) || !in.open(file, std::ios::in | std::ios::binary)) {
    throw core::IoError(fmt::format("{}: cannot open toolpath file", file.string()));
  }
  return parse_stream(in, file.string(), origin, max_poses);
}

toolpath::Toolpath parse_toolpath_csv(std::string_view text, const std::string& file, ToolpathOrigin* origin,
                                      std::size_t max_poses) {
  std::stringbuf in{std::string(text)};
  return parse_stream(in, file, origin, max_poses);
}

}  // namespace helicam::job
