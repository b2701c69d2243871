#include "helicam/job/job_file.hpp"

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "helicam/core/units.hpp"

namespace helicam::job {

namespace {

using core::Diagnostic;

constexpr std::size_t kMaxJobFileBytes = 1 << 20;  // job files are a few hundred bytes; refuse anything huge

/// Reads the [design] table into a spec, collecting problems and remembering where each key is.
class DesignReader {
 public:
  DesignReader(const toml::table& table, std::string_view text, std::string source)
      : table_(table), text_(text), source_(std::move(source)) {}

  drive::DesignSpec read() {
    static const std::set<std::string, std::less<>> known = {
        "U", "z_E", "z_O", "lambda", "h_mm", "R_f_mm", "R_a_mm", "hand", "tooth_width_deg", "friction_coefficient"};
    for (const auto& [key, node] : table_) {
      if (!known.contains(key.str())) {
        problem(std::string(key.str()), &node, "unknown key in [design]; allowed keys: U, z_E, z_O, lambda, h_mm, "
                                               "R_f_mm, R_a_mm, hand, tooth_width_deg, friction_coefficient");
      }
    }
    drive::DesignSpec s;
    s.U = integer("U", "waves on the wave generator, an integer >= 1");
    s.z_E = integer("z_E", "teeth on the end face gear, an integer > U");
    s.z_O = integer("z_O", "oscillating teeth, an integer");
    s.lambda = number("lambda", "the asymmetry coefficient, a number in (0, 1)");
    s.h_mm = number("h_mm", "the cam lift in mm, a number > 0");
    s.R_f_mm = number("R_f_mm", "the inner flank radius in mm, a number > 0");
    s.R_a_mm = number("R_a_mm", "the outer flank radius in mm, a number > R_f_mm");
    if (const auto width_deg = number("tooth_width_deg", "the tooth width in degrees")) {
      s.tooth_width_rad = core::deg_to_rad(*width_deg);
    }
    s.friction_coefficient = number("friction_coefficient", "a number >= 0").value_or(s.friction_coefficient);
    if (const toml::node* node = table_.get("hand")) {
      const auto text = node->value<std::string>();
      if (text == "mirrored") {
        s.hand = drive::FrontHand::Mirrored;
      } else if (text == "literal") {
        s.hand = drive::FrontHand::Literal;
      } else {
        problem("hand", node, "must be the string \"mirrored\" (consistent, the default) or \"literal\"");
        failed_.insert("hand");
      }
    }
    return s;
  }

  /// Places a validation problem of key `key` (of table [design]) in the file.
  Diagnostic locate(Diagnostic d) const {
    d.file = source_;
    if (const toml::node* node = table_.get(d.key)) {
      d.line = static_cast<int>(node->source().begin.line);
      d.column = static_cast<int>(node->source().begin.column);
      d.value = as_written(*node);
    } else if (!d.key.empty()) {
      d.line = static_cast<int>(table_.source().begin.line);
    }
    d.key = "design." + d.key;
    return d;
  }

  bool failed(const std::string& key) const { return failed_.contains(key); }
  std::vector<Diagnostic>& problems() { return problems_; }

 private:
  void problem(const std::string& key, const toml::node* node, std::string message) {
    Diagnostic d;
    d.file = source_;
    d.key = "design." + key;
    d.line = static_cast<int>(node->source().begin.line);
    d.column = static_cast<int>(node->source().begin.column);
    d.value = as_written(*node);
    d.message = std::move(message);
    problems_.push_back(std::move(d));
  }

  std::optional<int> integer(const char* key, const char* what) {
    const toml::node* node = table_.get(key);
    if (!node) return std::nullopt;
    const auto v = node->value_exact<int64_t>();
    if (!v) {
      problem(key, node, fmt::format("must be an integer ({})", what));
    } else if (*v < -1'000'000 || *v > 1'000'000) {
      problem(key, node, fmt::format("is out of range: allowed |value| <= 1000000 ({})", what));
    } else {
      return static_cast<int>(*v);
    }
    failed_.insert(key);
    return std::nullopt;
  }

  std::optional<double> number(const char* key, const char* what) {
    const toml::node* node = table_.get(key);
    if (!node) return std::nullopt;
    if (!node->is_number()) {
      problem(key, node, fmt::format("must be a number ({})", what));
      failed_.insert(key);
      return std::nullopt;
    }
    return node->value<double>();
  }

  /// The value's text in the file (single-line values), else its TOML form.
  std::string as_written(const toml::node& node) const {
    const toml::source_region& where = node.source();
    if (where.begin.line == where.end.line && where.end.column > where.begin.column) {
      std::size_t start = 0;
      for (toml::source_index line = 1; line < where.begin.line && start != std::string_view::npos; ++line) {
        start = text_.find('\n', start);
        if (start != std::string_view::npos) ++start;
      }
      if (start != std::string_view::npos) {
        const std::string_view line_text = text_.substr(start, text_.find('\n', start) - start);
        const std::size_t from = where.begin.column - 1;
        if (from < line_text.size()) return std::string(line_text.substr(from, where.end.column - where.begin.column));
      }
    }
    std::ostringstream out;
    node.visit([&out](const auto& v) { out << v; });
    return out.str();
  }

  const toml::table& table_;
  std::string_view text_;
  std::string source_;
  std::vector<Diagnostic> problems_;
  std::set<std::string> failed_;
};

}  // namespace

Job parse_job(std::string_view text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    Diagnostic d;
    d.file = source;
    d.line = static_cast<int>(e.source().begin.line);
    d.column = static_cast<int>(e.source().begin.column);
    d.message = fmt::format("not valid TOML: {}", e.description());
    throw core::InvalidInput({d});
  }

  std::vector<Diagnostic> problems;
  for (const auto& [key, node] : root) {
    if (key.str() != "design") {
      problems.push_back({source, std::string(key.str()), static_cast<int>(node.source().begin.line),
                          static_cast<int>(node.source().begin.column), "",
                          "unknown top-level key; allowed: the table [design]"});
    }
  }
  const toml::table* design_table = root["design"].as_table();
  if (!design_table) {
    const bool present = root.contains("design");
    problems.push_back({source, "design", present ? static_cast<int>(root["design"].node()->source().begin.line) : 0, 0,
                        "", present ? "must be a table ([design])" : "missing: the job needs a [design] table"});
    throw core::InvalidInput(std::move(problems));
  }

  DesignReader reader(*design_table, text, source);
  const drive::DesignSpec spec = reader.read();
  problems.insert(problems.end(), reader.problems().begin(), reader.problems().end());
  const drive::DesignResult result = drive::make_design(spec);
  for (const auto& p : result.problems) {
    // A key that could not be read has its own problem already; do not judge its placeholder.
    if (!reader.failed(p.key)) problems.push_back(reader.locate(p));
  }
  if (!problems.empty() || !result.design) throw core::InvalidInput(std::move(problems));
  return {source, *result.design};
}

Job read_job_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw core::IoError(fmt::format("{}: cannot read job file: {}", path.string(), ec.message()));
  if (size > kMaxJobFileBytes) {
    throw core::InvalidInput({{path.string(), "", 0, 0, "",
                               fmt::format("job file is {} bytes; allowed: at most {} bytes", size, kMaxJobFileBytes)}});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::IoError(fmt::format("{}: cannot open job file", path.string()));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw core::IoError(fmt::format("{}: error while reading job file", path.string()));
  return parse_job(text, path.string());
}

}  // namespace helicam::job
