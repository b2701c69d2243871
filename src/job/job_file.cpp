#include "helicam/job/job_file.hpp"

#include <fstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "helicam/core/units.hpp"
#include "table_reader.hpp"

namespace helicam::job {

namespace {

using core::Diagnostic;

constexpr std::size_t kMaxJobFileBytes = 1 << 20;  // job files are a few hundred bytes; refuse anything huge
const std::vector<std::string> kTables = {"design", "parts"};

drive::DesignSpec read_design(TableReader& t) {
  t.reject_unknown({"U", "z_E", "z_O", "lambda", "h_mm", "R_f_mm", "R_a_mm", "hand", "tooth_width_deg",
                    "friction_coefficient"});
  drive::DesignSpec s;
  s.U = t.integer("U", "waves on the wave generator, an integer >= 1");
  s.z_E = t.integer("z_E", "teeth on the end face gear, an integer > U");
  s.z_O = t.integer("z_O", "oscillating teeth, an integer");
  s.lambda = t.number("lambda", "the asymmetry coefficient, a number in (0, 1)");
  s.h_mm = t.number("h_mm", "the cam lift in mm, a number > 0");
  s.R_f_mm = t.number("R_f_mm", "the inner flank radius in mm, a number > 0");
  s.R_a_mm = t.number("R_a_mm", "the outer flank radius in mm, a number > R_f_mm");
  if (const auto width_deg = t.number("tooth_width_deg", "the tooth width in degrees")) {
    s.tooth_width_rad = core::deg_to_rad(*width_deg);
  }
  s.friction_coefficient = t.number("friction_coefficient", "a number >= 0").value_or(s.friction_coefficient);
  if (const auto hand = t.choice("hand", {"mirrored", "literal"})) {
    s.hand = *hand == "mirrored" ? drive::FrontHand::Mirrored : drive::FrontHand::Literal;
  }
  return s;
}

surface::PartBodyOptions read_parts(TableReader& t) {
  surface::PartBodyOptions o;
  struct Key {
    const char* name;
    double* field;
  };
  const Key keys[] = {{"cam_base_mm", &o.cam_base_mm},
                      {"gear_base_mm", &o.gear_base_mm},
                      {"tooth_body_mm", &o.tooth_body_mm},
                      {"cam_crest_truncation_mm", &o.cam_crest_truncation_mm},
                      {"gear_crest_truncation_mm", &o.gear_crest_truncation_mm},
                      {"cam_root_clearance_mm", &o.cam_root_clearance_mm},
                      {"gear_root_clearance_mm", &o.gear_root_clearance_mm},
                      {"tooth_tip_radius_mm", &o.tooth_tip_radius_mm}};
  std::vector<std::string> names;
  for (const Key& k : keys) names.emplace_back(k.name);
  t.reject_unknown(names);
  for (const Key& k : keys) *k.field = t.number(k.name, "a length in mm").value_or(*k.field);
  return o;
}

Diagnostic file_problem(const std::string& source, const std::string& key, const toml::node* node,
                        std::string message) {
  Diagnostic d;
  d.file = source;
  d.key = key;
  if (node) {
    d.line = static_cast<int>(node->source().begin.line);
    d.column = static_cast<int>(node->source().begin.column);
  }
  d.message = std::move(message);
  return d;
}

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
    if (std::find(kTables.begin(), kTables.end(), key.str()) == kTables.end()) {
      problems.push_back(file_problem(source, std::string(key.str()), &node,
                                      "unknown top-level key; allowed: the tables [design] and [parts]"));
    } else if (!node.is_table()) {
      problems.push_back(file_problem(source, std::string(key.str()), &node,
                                      fmt::format("must be a table ([{}])", key.str())));
    }
  }
  const toml::table* design_table = root["design"].as_table();
  if (!design_table) {
    if (!root.contains("design")) {
      problems.push_back(file_problem(source, "design", nullptr, "missing: the job needs a [design] table"));
    }
    throw core::InvalidInput(std::move(problems));
  }

  TableReader design_reader(*design_table, "design", text, source);
  const drive::DesignSpec spec = read_design(design_reader);
  const drive::DesignResult result = drive::make_design(spec);
  design_reader.add_located(result.problems);
  problems.insert(problems.end(), design_reader.problems().begin(), design_reader.problems().end());

  static const toml::table no_parts;
  const toml::table* parts_table = root["parts"].as_table();
  TableReader parts_reader(parts_table ? *parts_table : no_parts, "parts", text, source);
  const surface::PartBodyOptions parts = read_parts(parts_reader);
  if (result.design) parts_reader.add_located(surface::check_part_options(*result.design, parts));
  problems.insert(problems.end(), parts_reader.problems().begin(), parts_reader.problems().end());

  if (!problems.empty() || !result.design) throw core::InvalidInput(std::move(problems));
  return {source, *result.design, parts};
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
