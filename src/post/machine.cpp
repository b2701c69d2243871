#include "helicam/post/machine.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "table_reader.hpp"

#include "helicam/core/error.hpp"

namespace helicam::post {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using Reader = toml_reader::TableReader;

/// Machine files are a few kilobytes; refuse anything huge before parsing it.
constexpr std::size_t kMaxMachineFileBytes = 1 << 20;

/// The finite number at `key` (absent: empty; NaN or infinite: reported, empty).
std::optional<double> finite_number(Reader& r, const char* key, const char* what) {
  const auto v = r.number(key, what);
  if (v && !std::isfinite(*v)) {
    r.reject(key, fmt::format("must be a finite number ({})", what));
    return std::nullopt;
  }
  return v;
}

/// The vector of three finite numbers at `key`.
std::optional<Eigen::Vector3d> finite_vector(Reader& r, const char* key, const char* what) {
  const auto v = r.vector3(key, what);
  if (v && !v->allFinite()) {
    r.reject(key, fmt::format("must be three finite numbers ({})", what));
    return std::nullopt;
  }
  return v;
}

void read_dialect(Reader& r, Dialect& d, std::string_view text, const std::string& source,
                  std::vector<core::Diagnostic>& problems, std::map<std::string, int>& lines) {
  r.reject_unknown({"name", "extension", "decimals", "modal", "line_numbers", "line_prefix", "line_start", "line_step",
                    "comment", "explicit_plus", "spaces", "program_start", "program_end", "rapid", "linear",
                    "rapid_feed_word", "inverse_time_on", "units_per_minute_on", "feed_mode", "tool_change",
                    "tool_length_on", "tool_length_off", "tcp_on", "tcp_off", "spindle_cw", "spindle_ccw",
                    "spindle_off", "coolant_flood", "coolant_mist", "coolant_off", "dwell"});
  r.require("name", "controller name");
  r.require("extension", "G-code file extension");
  r.require("feed_mode", "\"inverse_time_for_rotary\" or \"units_per_minute\"");
  if (auto v = r.text("name", "controller name")) d.name = *v;
  if (auto v = r.text("extension", "file extension without dot")) {
    const bool plain = !v->empty() && v->size() <= 8 &&
                       std::all_of(v->begin(), v->end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)); });
    if (plain) d.extension = *v;
    else r.reject("extension", "must be 1 to 8 letters or digits (the G-code file's extension, without the dot)");
  }
  if (auto v = r.boolean("modal", "leave out unchanged words")) d.modal = *v;
  if (auto v = r.boolean("line_numbers", "number the blocks")) d.line_numbers = *v;
  if (auto v = r.text("line_prefix", "text before block numbers")) d.line_prefix = *v;
  if (auto v = r.integer("line_start", "first block number")) {
    if (*v < 0) r.reject("line_start", "must be an integer >= 0");
    else d.line_start = *v;
  }
  if (auto v = r.integer("line_step", "block number step")) {
    if (*v < 1) r.reject("line_step", "must be an integer >= 1");
    else d.line_step = *v;
  }
  if (auto v = r.choice("comment", {"paren", "semicolon"})) d.comment = *v == "paren" ? CommentStyle::Paren : CommentStyle::Semicolon;
  if (auto v = r.boolean("explicit_plus", "write + before positive values")) d.explicit_plus = *v;
  if (auto v = r.boolean("spaces", "space between words")) d.spaces = *v;
  if (auto v = r.strings("program_start", "blocks before the first move")) d.program_start = *v;
  if (auto v = r.strings("program_end", "blocks after the last move")) d.program_end = *v;
  if (auto v = r.choice("feed_mode", {"inverse_time_for_rotary", "units_per_minute"}))
    d.feed_mode = *v == "units_per_minute" ? FeedMode::UnitsPerMinute : FeedMode::InverseTimeForRotary;
  const std::pair<const char*, std::string*> texts[] = {
      {"rapid", &d.rapid}, {"linear", &d.linear}, {"rapid_feed_word", &d.rapid_feed_word},
      {"inverse_time_on", &d.inverse_time_on}, {"units_per_minute_on", &d.units_per_minute_on},
      {"tool_change", &d.tool_change}, {"tool_length_on", &d.tool_length_on}, {"tool_length_off", &d.tool_length_off},
      {"tcp_on", &d.tcp_on}, {"tcp_off", &d.tcp_off}, {"spindle_cw", &d.spindle_cw}, {"spindle_ccw", &d.spindle_ccw},
      {"spindle_off", &d.spindle_off}, {"coolant_flood", &d.coolant_flood}, {"coolant_mist", &d.coolant_mist},
      {"coolant_off", &d.coolant_off}, {"dwell", &d.dwell}};
  for (const auto& [key, target] : texts) {
    if (auto v = r.text(key, "block text")) *target = *v;
  }
  if (const toml::table* dec = r.subtable("decimals")) {
    Reader dr(*dec, r.name() + ".decimals", text, source, problems, &lines);
    const std::vector<std::string> letters = {"X", "Y", "Z", "A", "B", "C", "F"};
    dr.reject_unknown(letters);
    for (const auto& l : letters) {
      if (auto v = dr.integer(l.c_str(), "decimals of the word")) {
        if (*v < 0 || *v > 9) dr.reject(l.c_str(), "must be between 0 and 9 decimals");
        else d.decimals[l[0]] = *v;
      }
    }
  }
}

}  // namespace

std::filesystem::path machine_file(const std::filesystem::path& dir, const std::string& name) {
  return dir / (name + ".toml");
}

Machine parse_machine(std::string_view text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    core::Diagnostic d;
    d.file = source;
    d.line = static_cast<int>(e.source().begin.line);
    d.column = static_cast<int>(e.source().begin.column);
    d.message = fmt::format("not valid TOML: {}", e.description());
    throw core::InvalidInput({d});
  }
  Machine m;
  m.source = source;
  std::vector<core::Diagnostic> problems;
  // Top-level keys: report unknown tables with plain names.
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (k != "machine" && k != "axes" && k != "rotary" && k != "dialect") {
      core::Diagnostic d;
      d.file = source;
      d.key = k;
      d.line = static_cast<int>(node.source().begin.line);
      d.message = "unknown table; allowed: machine, axes, rotary, dialect";
      problems.push_back(std::move(d));
    }
  }
  const auto table_of = [&](const char* key) -> const toml::table* {
    const toml::node* n = root.get(key);
    if (!n) {
      core::Diagnostic d;
      d.file = source;
      d.key = key;
      d.message = fmt::format("missing: required table [{}]", key);
      problems.push_back(std::move(d));
      return nullptr;
    }
    if (const toml::table* t = n->as_table()) return t;
    core::Diagnostic d;
    d.file = source;
    d.key = key;
    d.line = static_cast<int>(n->source().begin.line);
    d.message = "must be a table";
    problems.push_back(std::move(d));
    return nullptr;
  };

  if (const toml::table* t = table_of("machine")) {
    Reader r(*t, "machine", text, source, problems, &m.key_lines);
    r.reject_unknown({"name", "description", "interpolation", "tool_direction", "tool_length", "work_offset_mm",
                      "work_offset_code", "safe_z_mm"});
    r.require("name", "machine + controller name");
    r.require("interpolation", "\"joint\" or \"tcp\"");
    if (auto v = r.text("name", "machine + controller name")) m.name = *v;
    if (auto v = r.text("description", "free text")) m.description = *v;
    if (auto v = r.choice("interpolation", {"joint", "tcp"})) m.interpolation = *v == "tcp" ? Interpolation::Tcp : Interpolation::Joint;
    if (auto v = r.choice("tool_length", {"controller", "post"})) m.tool_length = *v == "post" ? ToolLength::Post : ToolLength::Controller;
    if (auto v = finite_vector(r, "tool_direction", "spindle axis, tip toward holder")) {
      if (v->norm() < 1e-9) r.reject("tool_direction", "must not be the zero vector");
      else m.tool_direction = v->normalized();
    }
    if (auto v = finite_vector(r, "work_offset_mm", "part origin at zero rotary angles [mm]")) m.work_offset_mm = *v;
    if (auto v = r.text("work_offset_code", "G54 ...")) m.work_offset_code = *v;
    if (auto v = finite_number(r, "safe_z_mm", "safe height [mm]")) m.safe_z_mm = *v;
  }

  if (const toml::table* t = table_of("axes")) {
    Reader r(*t, "axes", text, source, problems, &m.key_lines);
    r.reject_unknown({"X", "Y", "Z"});
    for (std::size_t i = 0; i < 3; ++i) {
      const char name[2] = {"XYZ"[i], 0};
      r.require(name, "linear axis table");
      const toml::table* at = r.subtable(name);
      if (!at) continue;
      Reader ar(*at, std::string("axes.") + name, text, source, problems, &m.key_lines);
      ar.reject_unknown({"min_mm", "max_mm", "max_feed_mm_per_min"});
      ar.require("min_mm", "lower limit [mm]");
      ar.require("max_mm", "upper limit [mm]");
      LinearAxis& axis = m.linear[i];
      axis.letter = name[0];
      const auto lo = finite_number(ar, "min_mm", "lower limit [mm]");
      const auto hi = finite_number(ar, "max_mm", "upper limit [mm]");
      if (lo) axis.min_mm = *lo;
      if (hi) axis.max_mm = *hi;
      if (lo && hi && *lo >= *hi) ar.reject("min_mm", fmt::format("must be less than max_mm = {}", core::format_number(*hi)));
      if (auto v = finite_number(ar, "max_feed_mm_per_min", "fastest feed [mm/min]")) {
        if (*v <= 0.0) ar.reject("max_feed_mm_per_min", "must be > 0");
        else axis.max_feed_mm_per_min = *v;
      }
    }
  }

  if (const toml::node* n = root.get("rotary")) {
    const toml::array* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) {
      core::Diagnostic d;
      d.file = source;
      d.key = "rotary";
      d.line = static_cast<int>(n->source().begin.line);
      d.message = "must be an array of tables [[rotary]]";
      problems.push_back(std::move(d));
    } else if (arr->size() > 2) {
      core::Diagnostic d;
      d.file = source;
      d.key = "rotary";
      d.line = static_cast<int>(n->source().begin.line);
      d.value = std::to_string(arr->size());
      d.message = "at most 2 rotary axes are supported";
      problems.push_back(std::move(d));
    } else {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const toml::table& rt = *(*arr)[i].as_table();
        std::string label = fmt::format("rotary[{}]", i);
        if (const auto l = rt["letter"].value_exact<std::string>(); l && l->size() == 1) label = "rotary." + *l;
        Reader r(rt, label, text, source, problems, &m.key_lines);
        r.reject_unknown({"letter", "on", "direction", "pivot_mm", "sign", "min_deg", "max_deg", "wraps", "max_feed_deg_per_min"});
        for (const char* k : {"letter", "on", "direction", "pivot_mm", "min_deg", "max_deg"}) r.require(k, "rotary axis");
        RotaryAxis a;
        if (auto v = r.choice("letter", {"A", "B", "C"})) {
          a.letter = (*v)[0];
          for (const RotaryAxis& other : m.rotary) {
            if (other.letter == a.letter) r.reject("letter", "another [[rotary]] has this letter; letters must differ");
          }
        }
        if (auto v = r.choice("on", {"table", "head"})) {
          a.on = *v == "head" ? Mount::Head : Mount::Table;
          if (a.on == Mount::Head) r.reject("on", "head rotaries are not supported by the kinematics yet; allowed: \"table\"");
        }
        if (auto v = finite_vector(r, "direction", "axis direction")) {
          if (v->norm() < 1e-9) r.reject("direction", "a rotary axis direction must not be the zero vector");
          else a.direction = v->normalized();
        }
        if (auto v = finite_vector(r, "pivot_mm", "a point of the axis [mm]")) a.pivot_mm = *v;
        if (auto v = r.integer("sign", "+1 or -1")) {
          if (*v != 1 && *v != -1) r.reject("sign", "must be 1 or -1");
          else a.sign = *v;
        }
        const auto lo = finite_number(r, "min_deg", "lower limit [deg]");
        const auto hi = finite_number(r, "max_deg", "upper limit [deg]");
        if (lo) a.min_rad = *lo * kDeg;
        if (hi) a.max_rad = *hi * kDeg;
        if (lo && hi && *lo >= *hi) r.reject("min_deg", fmt::format("must be less than max_deg = {}", core::format_number(*hi)));
        if (auto v = r.boolean("wraps", "the controller works modulo 360 deg")) a.wraps = *v;
        if (auto v = finite_number(r, "max_feed_deg_per_min", "fastest rotation [deg/min]")) {
          if (*v <= 0.0) r.reject("max_feed_deg_per_min", "must be > 0");
          else a.max_feed_rad_per_min = *v * kDeg;
        }
        m.rotary.push_back(a);
      }
      if (m.rotary.size() == 2 && m.rotary[0].direction.cross(m.rotary[1].direction).norm() < 1e-6) {
        core::Diagnostic d;
        d.file = source;
        d.key = "rotary";
        d.line = static_cast<int>(n->source().begin.line);
        d.message = "the two rotary axes must not be parallel";
        problems.push_back(std::move(d));
      }
    }
  }

  if (const toml::table* t = table_of("dialect")) {
    Reader r(*t, "dialect", text, source, problems, &m.key_lines);
    read_dialect(r, m.dialect, text, source, problems, m.key_lines);
  }
  if (!problems.empty()) throw core::InvalidInput(std::move(problems));
  return m;
}

Machine read_machine(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxMachineFileBytes) {
    throw core::InvalidInput({{path.string(), "", 0, 0, "",
                               fmt::format("machine file is {} bytes; allowed: at most {} bytes", size,
                                           kMaxMachineFileBytes)}});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::IoError(fmt::format("{}: cannot read the machine file (missing or unreadable)", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  Machine m = parse_machine(s.str(), path.string());
  return m;
}

}  // namespace helicam::post
