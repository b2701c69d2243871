#include "helicam/post/gcode.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "helicam/core/error.hpp"

namespace helicam::post {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size())) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

class Emitter {
 public:
  Emitter(const MachineProgram& p, const Machine& m, const ProgramHeader& h, const GcodeOptions& o)
      : p_(p), m_(m), d_(m.dialect), h_(h), o_(o) {}

  Gcode run() {
    for (const auto& line : d_.program_start) line_out(fill(line));
    comment(fmt::format("helicam {}", h_.version));
    if (!h_.job.empty()) comment("job: " + h_.job);
    if (!h_.part.empty()) comment("part: " + h_.part);
    if (!h_.tool.empty()) comment("tool: " + h_.tool);
    comment("machine: " + m_.name + (m_.description.empty() ? "" : " - " + m_.description));
    if (!h_.tolerances.empty()) comment("tolerances: " + h_.tolerances);
    for (std::size_t i = 0; i < p_.items.size(); ++i) {
      index_ = i;
      std::visit([this](const auto& item) { handle(item); }, p_.items[i]);
    }
    if (tcp_ && !d_.tcp_off.empty()) line_out(fill(d_.tcp_off));
    if (tool_length_ && !d_.tool_length_off.empty()) line_out(fill(d_.tool_length_off));
    if (inverse_ && !d_.units_per_minute_on.empty()) line_out(d_.units_per_minute_on);
    for (const auto& line : d_.program_end) line_out(fill(line));
    return std::move(out_);
  }

 private:
  std::string fill(std::string s) const {
    s = replace_all(std::move(s), "{program}", h_.program);
    s = replace_all(std::move(s), "{tool}", std::to_string(tool_));
    s = replace_all(std::move(s), "{rpm}", fmt::format("{:.0f}", rpm_));
    s = replace_all(std::move(s), "{safe_z}", number('Z', m_.safe_z_mm));
    s = replace_all(std::move(s), "{work_offset}", m_.work_offset_code);
    return s;
  }

  std::string number(char letter, double v) const {
    const int dec = d_.decimals_for(letter);
    std::string s = fmt::format("{:.{}f}", v, dec);
    if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0.000"
    if (d_.explicit_plus && s[0] != '-') s = "+" + s;
    return s;
  }

  void line_out(const std::string& text) {
    if (d_.line_numbers && (text.empty() || text[0] != '%')) {
      out_.text += fmt::format("{}{} ", d_.line_prefix, line_number_);
      line_number_ += d_.line_step;
    }
    out_.text += text;
    out_.text += '\n';
    if (out_.text.size() > o_.max_bytes) {
      throw core::InvalidInput({core::problem(
          "max_gcode_bytes", static_cast<double>(o_.max_bytes),
          fmt::format("the program for {} would be larger than this many bytes (stopped at program item {} of {}); "
                      "loosen the tolerances or raise the limit",
                      m_.name, index_ + 1, p_.items.size()))});
    }
  }

  void comment(const std::string& text) {
    std::string clean = text;
    for (char& c : clean) {
      if (c == '(' || c == ')' || c == '\n') c = ' ';
    }
    line_out(d_.comment == CommentStyle::Paren ? "(" + clean + ")" : "; " + clean);
  }

  void handle(const ToolChange& t) {
    tool_ = t.tool_number;
    rpm_ = 0.0;
    for (std::size_t i = index_ + 1; i < p_.items.size(); ++i) {
      if (const auto* s = std::get_if<Spindle>(&p_.items[i])) {
        rpm_ = s->rpm;
        break;
      }
    }
    if (!t.name.empty()) comment(fmt::format("tool {}: {}", t.tool_number, t.name));
    if (!d_.tool_change.empty()) line_out(fill(d_.tool_change));
    if (m_.tool_length == ToolLength::Controller && !d_.tool_length_on.empty()) {
      line_out(fill(d_.tool_length_on));
      tool_length_ = true;
    }
    if (m_.interpolation == Interpolation::Tcp && !d_.tcp_on.empty()) {
      line_out(fill(d_.tcp_on));
      tcp_ = true;
    }
  }
  void handle(const Spindle& s) {
    rpm_ = s.rpm;
    if (s.rpm <= 0.0) line_out(fill(d_.spindle_off));
    else line_out(fill(s.clockwise ? d_.spindle_cw : d_.spindle_ccw));
  }
  void handle(const Coolant& c) {
    const std::string& code = c.mode == CoolantMode::Off ? d_.coolant_off
                              : c.mode == CoolantMode::Mist ? d_.coolant_mist : d_.coolant_flood;
    if (!code.empty()) line_out(code);
  }
  void handle(const Dwell& w) { line_out(replace_all(d_.dwell, "{seconds}", fmt::format("{:.3f}", w.seconds))); }
  void handle(const Comment& c) { comment(c.text); }

  void handle(const MotionBlock& b) {
    std::vector<std::string> words;
    const bool same_codes = d_.rapid == d_.linear;
    // Feed mode switch (G93 / G94) before the motion code.
    if (!b.rapid && d_.feed_mode == FeedMode::InverseTimeForRotary && b.inverse_time != inverse_) {
      words.push_back(b.inverse_time ? d_.inverse_time_on : d_.units_per_minute_on);
      inverse_ = b.inverse_time;
      last_feed_.reset();
    }
    const std::string& code = b.rapid ? d_.rapid : d_.linear;
    std::vector<std::string> axes;
    const auto axis_word = [&](char letter, std::size_t slot, double value) {
      if (!b.only.empty() && std::find(b.only.begin(), b.only.end(), letter) == b.only.end()) return;
      const std::string text = number(letter, value);
      if (d_.modal && last_[slot] && *last_[slot] == text && b.only.empty()) return;
      last_[slot] = text;
      axes.push_back(std::string(1, letter) + text);
    };
    for (std::size_t i = 0; i < 3; ++i) axis_word("XYZ"[i], i, b.program.xyz_mm[static_cast<Eigen::Index>(i)]);
    for (std::size_t i = 0; i < m_.rotary.size(); ++i) {
      double deg = b.program.rotary_rad[i] / kDeg;
      if (m_.rotary[i].wraps) {
        deg = std::fmod(deg, 360.0);
        if (deg < 0.0) deg += 360.0;
      }
      axis_word(m_.rotary[i].letter, 3 + i, deg);
    }
    if (axes.empty()) return;
    if (!d_.modal || same_codes || last_code_ != code) words.push_back(code);
    last_code_ = code;
    words.insert(words.end(), axes.begin(), axes.end());
    if (b.rapid) {
      if (!d_.rapid_feed_word.empty()) {
        words.push_back(d_.rapid_feed_word);
        last_feed_.reset();
      }
    } else {
      const std::string f = "F" + fmt::format("{:.{}f}", b.feed, d_.decimals_for('F'));
      if (b.inverse_time || !d_.modal || !last_feed_ || *last_feed_ != f) words.push_back(f);
      last_feed_ = f;
    }
    std::string text;
    for (const auto& w : words) {
      if (!text.empty() && d_.spaces) text += ' ';
      text += w;
    }
    line_out(text);
    out_.motion_items.push_back(index_);
  }

  const MachineProgram& p_;
  const Machine& m_;
  const Dialect& d_;
  const ProgramHeader& h_;
  const GcodeOptions& o_;
  Gcode out_;
  std::size_t index_ = 0;
  long long line_number_ = m_.dialect.line_start;  // line_start + blocks * line_step outgrows an int
  int tool_ = 1;
  double rpm_ = 0.0;
  bool tcp_ = false;
  bool tool_length_ = false;
  bool inverse_ = false;
  std::string last_code_;
  std::optional<std::string> last_feed_;
  std::array<std::optional<std::string>, 5> last_;
};

}  // namespace

Gcode emit_gcode(const MachineProgram& program, const Machine& machine, const ProgramHeader& header,
                 const GcodeOptions& options) {
  return Emitter(program, machine, header, options).run();
}

}  // namespace helicam::post
