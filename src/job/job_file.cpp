#include "helicam/job/job_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "helicam/core/units.hpp"
#include "helicam/job/bounds.hpp"
#include "helicam/job/posting.hpp"
#include "table_reader.hpp"

using helicam::toml_reader::TableReader;

namespace helicam::job {

namespace {


using core::Diagnostic;

constexpr std::size_t kMaxJobFileBytes = 1 << 20;  // job files are a few hundred bytes; refuse anything huge
const std::vector<std::string> kTables = {"design", "parts", "tool", "operation", "stock", "limits"};
// The keys each table allows: the readers reject others, and overrides (--set, sweeps) are checked against them.
const std::vector<std::string> kDesignKeys = {"U", "z_E", "z_O", "lambda", "h_mm", "R_f_mm", "R_a_mm", "hand",
                                              "tooth_width_deg", "friction_coefficient"};
const std::vector<std::string> kToolKeys = {"name", "shape", "radius_mm", "corner_radius_mm", "flute_length_mm",
                                            "taper_angle_deg", "neck_radius_mm", "neck_length_mm", "shank_radius_mm",
                                            "shank_length_mm", "holder"};
// The keys only a finishing operation reads, and only a roughing.
const std::vector<std::string> kFinishKeys = {"strategy", "ordering", "flanks", "scallop_mm", "pencil_passes", "r_min_mm",
    "r_max_mm", "axis", "lead_deg", "tilt_deg", "max_axis_step_deg", "rapids", "clearance_mm", "retract_mm",
    "lead_radius_mm", "on_gouge", "verify_allowance_mm"};
const std::vector<std::string> kRoughKeys = {"stepdown_mm", "stepover_mm", "stepover_fraction", "stock_to_leave_mm",
                                             "entry_clearance_mm", "max_plunge_mm", "ramp_angle_deg", "side_clearance_mm"};
const std::vector<std::string> kOperationKeys = {"name", "kind", "part", "tool", "stepdown_mm", "stepover_mm",
    "max_plunge_mm",
    "stepover_fraction", "stock_to_leave_mm", "entry_clearance_mm", "ramp_angle_deg", "side_clearance_mm", "strategy", "ordering", "flanks", "scallop_mm", "chord_tolerance_mm",
    "pencil_passes", "r_min_mm", "r_max_mm", "axis", "lead_deg", "tilt_deg", "max_axis_step_deg",
    "rapids", "clearance_mm", "retract_mm", "lead_radius_mm", "feed_mm_per_min",
    "rapid_mm_per_min", "on_gouge", "gouge_tolerance_mm", "body_clearance_mm", "verify",
    "verify_cell_mm", "verify_allowance_mm", "machine", "post_tolerance_mm", "path_tolerance_mm", "spindle_rpm",
    "tool_number"};
const std::vector<std::string> kStockKeys = {"part", "kind", "r_inner_mm", "r_outer_mm", "z_min_mm", "z_max_mm",
                                             "allowance_mm"};
const std::vector<std::string> kPartChoices = {"wave_generator", "end_face_gear", "tooth_front_end", "tooth_rear_end"};

drive::DesignSpec read_design(TableReader& t) {
  t.reject_unknown(kDesignKeys);
  drive::DesignSpec s;
  s.U = t.integer("U", "waves on the wave generator, an integer >= 1");
  s.z_E = t.integer("z_E", "teeth on the end face gear, an integer > U");
  s.z_O = t.integer("z_O", "oscillating teeth, an integer");
  s.lambda = t.number("lambda", "the asymmetry coefficient, a number in (0, 1)");
  // Physical bounds first (a drive of up to 20 m across), so that no absurd value reaches the design's own checks.
  // (the signs and the order of the radii are the design's checks, with their own messages)
  s.h_mm = t.size_at_most("h_mm", "the cam lift, > 0", kMaxDriveLength_mm, "mm");
  s.R_f_mm = t.size_at_most("R_f_mm", "the inner flank radius, > 0", kMaxDriveLength_mm, "mm");
  s.R_a_mm = t.size_at_most("R_a_mm", "the outer flank radius, > R_f_mm", kMaxDriveLength_mm, "mm");
  if (const auto width_deg = t.number_in("tooth_width_deg", "the tooth width", 0.0, 360.0, "deg")) {
    s.tooth_width_rad = core::deg_to_rad(*width_deg);
  }
  s.friction_coefficient =
      t.number_in("friction_coefficient", "the friction coefficient", 0.0, 10.0, "").value_or(s.friction_coefficient);
  if (const auto hand = t.choice("hand", {"mirrored", "literal"})) {
    s.hand = *hand == "mirrored" ? drive::FrontHand::Mirrored : drive::FrontHand::Literal;
  }
  return s;
}

/// A length key of [parts] and the field it sets.
struct PartsKey {
  const char* name;
  double* field;
};

std::vector<PartsKey> parts_keys(surface::PartBodyOptions& o, cad::CarrierOptions& carrier) {
  return {{"cam_base_mm", &o.cam_base_mm},
          {"gear_base_mm", &o.gear_base_mm},
          {"tooth_body_mm", &o.tooth_body_mm},
          {"cam_crest_truncation_mm", &o.cam_crest_truncation_mm},
          {"gear_crest_truncation_mm", &o.gear_crest_truncation_mm},
          {"cam_root_clearance_mm", &o.cam_root_clearance_mm},
          {"gear_root_clearance_mm", &o.gear_root_clearance_mm},
          {"tooth_tip_radius_mm", &o.tooth_tip_radius_mm},
          {"carrier_thickness_mm", &carrier.thickness_mm},
          {"carrier_inner_rim_mm", &carrier.inner_rim_mm},
          {"carrier_outer_rim_mm", &carrier.outer_rim_mm},
          {"carrier_slot_corner_radius_mm", &carrier.slot_corner_radius_mm}};
}

std::vector<std::string> parts_key_names() {
  surface::PartBodyOptions o;
  cad::CarrierOptions carrier;
  std::vector<std::string> names;
  for (const PartsKey& k : parts_keys(o, carrier)) names.emplace_back(k.name);
  return names;
}

surface::PartBodyOptions read_parts(TableReader& t, cad::CarrierOptions& carrier) {
  surface::PartBodyOptions o;
  t.reject_unknown(parts_key_names());
  for (const PartsKey& k : parts_keys(o, carrier)) {
    *k.field = t.size_at_most(k.name, "a length", kMaxDriveLength_mm, "mm").value_or(*k.field);
  }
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

/// Table [limits]: the resource bounds of every operation.
Limits read_limits(const toml::table& table, std::string_view text, const std::string& source,
                   std::vector<Diagnostic>& problems) {
  Limits limits;
  TableReader t(table, "limits", text, source, problems, &limits.lines);
  t.reject_unknown({"max_poses", "max_blocks", "max_gcode_bytes"});
  const auto set = [&](const char* key, const char* what, std::size_t most, std::size_t& field) {
    if (const auto v = t.count(key, what, static_cast<std::int64_t>(most))) field = static_cast<std::size_t>(*v);
  };
  set("max_poses", "poses of one operation's toolpath", kMostPoses, limits.max_poses);
  set("max_blocks", "motion blocks of one operation's program", kMostBlocks, limits.max_blocks);
  set("max_gcode_bytes", "bytes of one operation's G-code file", kMostGcodeBytes, limits.max_gcode_bytes);
  return limits;
}


/// The keys `shape` and `corner_radius_mm` of a [[tool]]: the corner radius is required for a bull nose and
/// refused for the other shapes (a ball's is its radius, a flat end's 0).
void read_shape_keys(TableReader& t, toolpath::Tool& tool) {
  if (const auto shape = t.choice("shape", {"ball", "flat", "bull"})) tool.shape = *toolpath::shape_named(*shape);
  if (tool.shape == toolpath::ToolShape::Bull) {
    t.require("corner_radius_mm", "the corner radius of a bull nose in mm, > 0 and < radius_mm");
    tool.corner_radius_mm =
        t.size_at_most("corner_radius_mm", "the corner radius, > 0 and < radius_mm", kMaxToolLength_mm, "mm")
            .value_or(tool.corner_radius_mm);
  } else if (t.has("corner_radius_mm") && !t.failed("shape")) {
    t.reject("corner_radius_mm",
             fmt::format("applies only with shape = \"bull\" (a {} end's corner radius is {}); allowed: leave it out, "
                         "or set shape = \"bull\"",
                         toolpath::shape_name(tool.shape), tool.shape == toolpath::ToolShape::Ball ? "its radius_mm" : "0"));
  }
}

/// [[tool]] tables.
std::vector<NamedTool> read_tools(const toml::array* tables, std::string_view text, const std::string& source,
                                  std::vector<Diagnostic>& problems) {
  std::vector<NamedTool> tools;
  if (!tables) return tools;
  for (std::size_t i = 0; i < tables->size(); ++i) {
    const toml::table* table = (*tables)[i].as_table();
    if (!table) continue;  // a TOML array of tables only holds tables
    TableReader t(*table, fmt::format("tool[{}]", i), text, source, problems);
    t.reject_unknown(kToolKeys);
    NamedTool named;
    t.require("name", "the name operations refer to");
    t.require("radius_mm", "the tool radius in mm");
    named.name = t.text("name", "the tool's name").value_or("");
    if (table->get("name") && table->get("name")->is_string() && !valid_name(named.name)) {
      t.reject("name", kNameRule);
    }
    toolpath::Tool& tool = named.tool;
    const auto length = [&](const char* key, const char* what, double fallback) {
      return t.size_at_most(key, what, kMaxToolLength_mm, "mm").value_or(fallback);
    };
    read_shape_keys(t, tool);
    tool.radius_mm = length("radius_mm", "the tool radius, > 0", tool.radius_mm);
    tool.flute_length_mm = length("flute_length_mm", "the cutting length", tool.flute_length_mm);
    if (const auto taper = t.number_in("taper_angle_deg", "the taper half-angle", 0.0, 90.0, "deg")) {
      tool.taper_angle_rad = core::deg_to_rad(*taper);
    }
    tool.neck_radius_mm = length("neck_radius_mm", "the neck radius", tool.neck_radius_mm);
    tool.neck_length_mm = length("neck_length_mm", "the neck length", tool.neck_length_mm);
    tool.shank_radius_mm = length("shank_radius_mm", "the shank radius", tool.shank_radius_mm);
    tool.shank_length_mm = length("shank_length_mm", "the shank length", tool.shank_length_mm);
    if (const toml::node* holder = table->get("holder")) {
      const toml::array* pieces = holder->as_array();
      if (!pieces || !pieces->is_array_of_tables()) {
        t.reject("holder", "must be an array of tables {length_mm, radius_bottom_mm, radius_top_mm}");
      } else if (pieces->size() > static_cast<std::size_t>(kMaxHolderPieces)) {
        t.reject("holder", fmt::format("has {} pieces; allowed: at most {}", pieces->size(), kMaxHolderPieces));
      } else {
        tool.holder.clear();
        for (std::size_t k = 0; k < pieces->size(); ++k) {
          TableReader h(*(*pieces)[k].as_table(), fmt::format("tool[{}].holder[{}]", i, k), text, source, problems);
          h.reject_unknown({"length_mm", "radius_bottom_mm", "radius_top_mm"});
          toolpath::HolderSegment seg;
          for (auto [key, field] : {std::pair{"length_mm", &seg.length_mm}, std::pair{"radius_bottom_mm", &seg.radius_bottom_mm},
                                    std::pair{"radius_top_mm", &seg.radius_top_mm}}) {
            *field = h.size_at_most(key, "a holder size", kMaxToolLength_mm, "mm").value_or(*field);
          }
          tool.holder.push_back(seg);
        }
      }
    }
    std::vector<Diagnostic> found = toolpath::validate(tool);
    for (auto& d : found) {
      if (d.key == "taper_angle_rad") d.key = "taper_angle_deg";
    }
    t.add_located(found);
    for (const NamedTool& other : tools) {
      if (!named.name.empty() && other.name == named.name) {
        t.reject("name", fmt::format("another [[tool]] is already called \"{}\"; names must be unique", named.name));
      }
    }
    tools.push_back(std::move(named));
  }
  return tools;
}

/// Maps a planner option key to the job file's key of [[operation]].
std::string operation_key(const std::string& key) {
  if (key == "smoothing.max_step_rad") return "max_axis_step_deg";
  if (key.rfind("linking.", 0) == 0) return key.substr(8);
  if (key == "axis.lead_rad") return "lead_deg";
  if (key == "axis.tilt_rad") return "tilt_deg";
  return key;
}

/// The planner's keys of an [[operation]]: strategy, passes, tool axis and links.
void read_plan_keys(TableReader& t, const toml::table& table, const Job& job, Operation& op) {
  toolpath::PlanOptions& plan = op.plan;
  if (const auto v = t.choice("strategy", {"helix", "radial"})) {
    plan.strategy = *v == "helix" ? toolpath::Strategy::Helix : toolpath::Strategy::Radial;
  }
  if (const auto v = t.choice("ordering", {"zigzag", "oneway"})) {
    plan.ordering = *v == "zigzag" ? toolpath::Ordering::ZigZag : toolpath::Ordering::OneWay;
  }
  if (const auto v = t.choice("flanks", {"all", "working", "return"})) {
    plan.flanks = *v == "all" ? toolpath::FlankSelection::All
                  : *v == "working" ? toolpath::FlankSelection::Working
                                    : toolpath::FlankSelection::Return;
  }
  plan.scallop_mm = t.number("scallop_mm", "the scallop height target in mm").value_or(plan.scallop_mm);
  plan.chord_tolerance_mm = t.number("chord_tolerance_mm", "mm").value_or(plan.chord_tolerance_mm);
  const double band_limit = job.design.R_a_mm > 0.0 ? job.design.R_a_mm : kMaxDriveLength_mm;
  plan.pencil_passes = t.boolean("pencil_passes", "a pencil pass along each root").value_or(plan.pencil_passes);
  plan.r_min_mm = t.number_in("r_min_mm", "the inner contact radius", 0.0, band_limit, "mm");
  plan.r_max_mm = t.number_in("r_max_mm", "the outer contact radius", 0.0, band_limit, "mm");
  if (const auto v = t.choice("axis", {"fixed", "lead_tilt", "bisector", "auto"})) {
    op.axis = *v == "fixed" ? AxisChoice::Fixed
              : *v == "lead_tilt" ? AxisChoice::LeadTilt
              : *v == "bisector" ? AxisChoice::Bisector
                                 : AxisChoice::Auto;
  }
  const double lead = core::deg_to_rad(t.number_in("lead_deg", "the lead angle", -90.0, 90.0, "deg").value_or(0.0));
  const double tilt = core::deg_to_rad(t.number_in("tilt_deg", "the tilt angle", -90.0, 90.0, "deg").value_or(0.0));
  if (op.axis != AxisChoice::LeadTilt) {
    for (const char* key : {"lead_deg", "tilt_deg"}) {
      if (table.get(key)) t.reject(key, "applies only with axis = \"lead_tilt\"");
    }
  }
  switch (op.axis) {
    case AxisChoice::Fixed: plan.axis = toolpath::FixedAxis{}; break;
    case AxisChoice::LeadTilt: plan.axis = toolpath::LeadTilt{lead, tilt}; break;
    case AxisChoice::Bisector: plan.axis = toolpath::GrooveBisector{}; break;
    case AxisChoice::Auto: plan.axis = toolpath::GrooveBisector{}; break;  // the run adds the clearance search
  }
  if (const auto step = t.number_in("max_axis_step_deg", "the largest axis change over a move", 0.0, 180.0, "deg")) {
    plan.smoothing.max_step_rad = core::deg_to_rad(*step);
  }
  if (const auto v = t.choice("rapids", {"plane", "cylinder"})) {
    plan.linking.clearance_kind = *v == "plane" ? toolpath::ClearanceKind::Plane : toolpath::ClearanceKind::Cylinder;
  }
  plan.linking.clearance_mm =
      t.number_in("clearance_mm", "the gap above the part during rapids, > 0", 0.0, kMaxTravel_mm, "mm")
          .value_or(plan.linking.clearance_mm);
  plan.linking.retract_mm = t.number_in("retract_mm", "the lift before and after rapids, > 0", 0.0, kMaxTravel_mm, "mm")
                                .value_or(plan.linking.retract_mm);
  plan.linking.lead_radius_mm = t.number_in("lead_radius_mm", "the lead arc radius", 0.0, kMaxLeadRadius_mm, "mm")
                                    .value_or(plan.linking.lead_radius_mm);
}

/// A roughing's keys of an [[operation]] (toolpath/rough.hpp), and its check: against the design offset by the stock
/// to leave, with a gouge tolerance and motion sampling fit for a roughing (the keys a finishing reads are refused).
void read_rough_keys(TableReader& t, const toml::table& table, Operation& op) {
  for (const std::string& key : kFinishKeys) {
    if (table.get(key)) t.reject(key.c_str(), "applies only with kind = \"finish\" or \"semi_finish\"");
  }
  toolpath::RoughOptions& r = op.rough;
  r.stepdown_mm = t.number_in("stepdown_mm", "the largest depth of a layer", toolpath::kMinTolerance_mm,
                              kMaxDriveLength_mm, "mm")
                      .value_or(r.stepdown_mm);
  r.stepover_mm =
      t.number_in("stepover_mm", "the largest distance between rings (0: stepover_fraction)", 0.0, kMaxToolLength_mm, "mm")
          .value_or(r.stepover_mm);
  r.stepover_fraction = t.number_in("stepover_fraction", "the ring spacing as a fraction of the tool diameter",
                                    toolpath::kMinTolerance_mm, 1.0, "")
                            .value_or(r.stepover_fraction);
  r.stock_to_leave_mm = t.number_in("stock_to_leave_mm", "the material left above the design", 0.0,
                                    kMaxStockAllowance_mm, "mm")
                            .value_or(r.stock_to_leave_mm);
  r.chord_tolerance_mm = t.number_in("chord_tolerance_mm", "the height error of the ring pieces",
                                     toolpath::kMinTolerance_mm, kMaxPostTolerance_mm, "mm")
                             .value_or(kDefaultRoughChordTolerance_mm);
  r.entry_clearance_mm = t.number_in("entry_clearance_mm", "the first ramp's height above the blank",
                                     toolpath::kMinTolerance_mm, kMaxTravel_mm, "mm")
                             .value_or(r.entry_clearance_mm);
  if (const auto v = t.number_in("ramp_angle_deg", "the steepest descent of a layer's ramp", kMinRampAngle_deg,
                                 kMaxRampAngle_deg, "deg")) {
    r.ramp_angle_rad = core::deg_to_rad(*v);
  }
  r.side_clearance_mm = t.number_in("side_clearance_mm", "how far beyond a tooth end's sides its arcs take the tool",
                                    toolpath::kMinTolerance_mm, kMaxTravel_mm, "mm")
                            .value_or(r.side_clearance_mm);
  op.check.stock_to_leave_mm = r.stock_to_leave_mm;
  op.max_plunge_mm = t.number_in("max_plunge_mm", "the deepest plunge into material the simulation allows", 0.0,
                                 kMaxStockAllowance_mm, "mm")
                         .value_or(op.max_plunge_mm);
}

/// The operation's machine: a shipped name, or a .toml file relative to the job file. `index`: the operation's
/// place among the [[operation]] tables.
void read_machine_key(TableReader& t, const toml::table& table, const std::string& source, std::size_t index,
                      std::vector<Diagnostic>& problems, Operation& op) {
  const std::string machine_name =
      t.text("machine", "a machine of postprocessors/ or a .toml file")
          .value_or(op.axis == AxisChoice::Fixed ? "linuxcnc-xyzc" : "linuxcnc-xyzac-trt");
  try {
    op.machine = load_machine(machine_name, std::filesystem::path(source).parent_path());
  } catch (const core::InvalidInput& e) {
    problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
  } catch (const core::IoError& e) {
    if (table.get("machine")) {
      t.reject("machine", fmt::format("no such machine ({}); shipped machines are in {}", e.what(),
                                      postprocessors_dir().string()));
    } else {
      problems.push_back(file_problem(source, fmt::format("operation[{}]", index), nullptr,
                                      fmt::format("the default machine cannot be read: {}", e.what())));
    }
  }
}

/// The simulation keys (verify, its grid and stock allowance) and the bound on the grid's size.
void read_verify_keys(TableReader& t, const toml::table& table, const Job& job, Operation& op) {
  op.verify = t.boolean("verify", "simulate the material removal in helicam run").value_or(op.verify);
  op.simulation.cell_mm =
      t.number_in("verify_cell_mm", "the simulation's grid spacing", 0.001, kMaxCell_mm, "mm").value_or(op.simulation.cell_mm);
  op.simulation.stock_allowance_mm =
      t.number_in("verify_allowance_mm", "the stock allowance, > 0", toolpath::kMinTolerance_mm, kMaxAllowance_mm, "mm")
          .value_or(op.simulation.stock_allowance_mm);
  if ((table.get("verify_cell_mm") || op.verify) && !t.failed("verify_cell_mm") && job.design.R_a_mm > 0.0) {
    const double side = std::ceil(2.0 * job.design.R_a_mm / op.simulation.cell_mm) + 1.0;
    if (side * side > verify::kMaxCells) {
      t.add_located({core::problem("verify_cell_mm", op.simulation.cell_mm, fmt::format("gives {} cells over the face of radius {} mm; allowed: at most {} (a "
                                             "spacing of at least {} mm here)",
                                             core::format_number(side * side), core::format_number(job.design.R_a_mm),
                                             core::format_number(verify::kMaxCells),
                                             core::format_number(std::ceil(2e4 * job.design.R_a_mm /
                                                                           std::sqrt(verify::kMaxCells)) / 1e4)))});
    }
  }
}

/// The checks that need the part's exact faces and the tool: the planner's checks of the options, and the reach of
/// the ball into the roots (analytic: nothing is planned). A tool that reaches no part of a selected flank is bad
/// input, found before any planning.
void check_against_part(TableReader& t, const toml::table& table, const Job& job, const Operation& op,
                        const NamedTool& tool) {
  const surface::PartFaces part = part_faces(job, op.part);
  std::vector<Diagnostic> found;
  toolpath::PlanOptions planned = op.plan;  // as the run plans it: with the operation's gouge tolerance
  if (op.check.gouge_tolerance_mm > 0.0) planned.gouge_tolerance_mm = op.check.gouge_tolerance_mm;  // else reported above
  for (Diagnostic d : toolpath::validate(planned, tool.tool, part)) {
    if (d.key.rfind("tool.", 0) == 0) continue;  // reported with the [[tool]] itself
    d.key = operation_key(d.key);
    found.push_back(std::move(d));
  }
  t.add_located(found);
  const toolpath::ReachabilityReport reach = toolpath::reachability(part, tool.tool.radius_mm);
  int unreachable = 0;
  std::string first;
  for (std::size_t k = 0; k < reach.flanks.size(); ++k) {
    if (!toolpath::selected(part, static_cast<int>(k), op.plan.flanks) || reach.flanks[k].reachable_anywhere) continue;
    ++unreachable;
    for (const Diagnostic& d : reach.problems) {
      if (first.empty() && d.flank == static_cast<int>(k)) first = d.message;
    }
  }
  if (unreachable > 0 && table.get("tool")) {
    t.reject("tool", fmt::format("tool \"{}\" cannot cut {} of the selected flanks: {}", op.tool, unreachable,
                                 first.empty() ? "its ball is too large for the roots" : first));
  }
}

/// [[operation]] tables. The planner's own checks of the options need the part and the tool: check_against_part.
std::vector<Operation> read_operations(const toml::array* tables, const Job& job, std::string_view text,
                                       const std::string& source, std::vector<Diagnostic>& problems) {
  std::vector<Operation> ops;
  if (!tables) return ops;
  for (std::size_t i = 0; i < tables->size(); ++i) {
    const toml::table* table = (*tables)[i].as_table();
    if (!table) continue;
    TableReader t(*table, fmt::format("operation[{}]", i), text, source, problems);
    t.reject_unknown(kOperationKeys);
    t.require("name", "names the operation's output files");
    t.require("part", "\"wave_generator\", \"end_face_gear\", \"tooth_front_end\" or \"tooth_rear_end\"");
    t.require("tool", "the name of a [[tool]]");
    Operation op;
    op.name = t.text("name", "the operation's name").value_or("");
    if (table->get("name") && table->get("name")->is_string() && !valid_name(op.name)) {
      t.reject("name", std::string(kNameRule) + " (it names the output files)");
    }
    if (const auto part = t.choice("part", kPartChoices)) {
      op.part = *surface::part_kind(*part);
    }
    op.tool = t.text("tool", "the name of a [[tool]]").value_or("");
    const NamedTool* tool = nullptr;
    for (const NamedTool& candidate : job.tools) {
      if (candidate.name == op.tool) tool = &candidate;
    }
    if (!op.tool.empty() && !tool) {
      std::string names;
      for (const NamedTool& candidate : job.tools) names += (names.empty() ? "\"" : ", \"") + candidate.name + "\"";
      t.reject("tool", fmt::format("no [[tool]] has this name; the job's tools: {}", names.empty() ? "none" : names));
    }
    if (const auto kind = t.choice("kind", {"finish", "rough", "semi_finish"})) {
      op.kind = *kind == "rough" ? OperationKind::Rough : *kind == "finish" ? OperationKind::Finish : OperationKind::SemiFinish;
    }
    // A finishing and a semi-finishing plan ball passes on the flanks (the semi-finishing on the design offset by its
    // stock to leave); a roughing plans layers.
    const bool finish = op.kind != OperationKind::Rough;
    const bool semi = op.kind == OperationKind::SemiFinish;
    // A finishing plans ball contacts (toolpath::plan_finishing): a flat or bull end is refused; a roughing takes any.
    const bool ball = tool && tool->tool.shape == toolpath::ToolShape::Ball;
    if (finish && tool && !ball) {
      t.reject("tool", fmt::format("tool \"{}\" has shape = \"{}\"; a {} operation (strategy \"helix\" or "
                                   "\"radial\") plans ball contacts: allowed: a [[tool]] with shape = \"ball\", or "
                                   "kind = \"rough\"",
                                   tool->name, toolpath::shape_name(tool->tool.shape), semi ? "semi-finishing" : "finishing"));
    }
    if (finish) {
      for (const std::string& key : kRoughKeys) {
        if (semi && key == "stock_to_leave_mm") continue;
        if (table->get(key)) {
          t.reject(key.c_str(), key == "stock_to_leave_mm"
                                    ? "a finishing leaves none; allowed with kind = \"rough\" or \"semi_finish\""
                                    : "applies only with kind = \"rough\"");
        }
      }
      if (semi) {
        op.plan.scallop_mm = kDefaultSemiScallop_mm;
        op.plan.chord_tolerance_mm = kDefaultSemiChordTolerance_mm;
        op.check.gouge_tolerance_mm = kDefaultSemiGougeTolerance_mm;
        op.check.stock_to_leave_mm = t.number_in("stock_to_leave_mm", "the material left above the design for the finish",
                                                 toolpath::kMinTolerance_mm, kMaxStockAllowance_mm, "mm")
                                         .value_or(kDefaultSemiStock_mm);
      }
      read_plan_keys(t, *table, job, op);
    } else {
      read_rough_keys(t, *table, op);
      op.check.gouge_tolerance_mm = kDefaultRoughGougeTolerance_mm;
    }
    op.feed_mm_per_min = t.number_in("feed_mm_per_min", "the cutting feed", kMinFeed_mm_per_min, kMaxFeed_mm_per_min,
                                     "mm/min")
                             .value_or(op.feed_mm_per_min);
    op.rapid_mm_per_min = t.number_in("rapid_mm_per_min", "the rapid speed", kMinFeed_mm_per_min, kMaxRapid_mm_per_min,
                                      "mm/min")
                              .value_or(op.rapid_mm_per_min);
    if (const auto v = t.choice("on_gouge", {"fail", "trim", "retract"})) {
      op.response.kind = *v == "fail"   ? collision::ResponseKind::Fail
                         : *v == "trim" ? collision::ResponseKind::Trim
                                        : collision::ResponseKind::Retract;
    }
    op.check.gouge_tolerance_mm = t.number("gouge_tolerance_mm", "mm").value_or(op.check.gouge_tolerance_mm);
    if (!finish) op.check.motion_miss_mm = op.check.gouge_tolerance_mm;  // a flat end's samples 2 tolerances apart
    if (ball && table->get("gouge_tolerance_mm") && std::isfinite(op.check.gouge_tolerance_mm) &&
        !(op.check.gouge_tolerance_mm < tool->tool.radius_mm)) {
      t.reject("gouge_tolerance_mm", fmt::format("must be below the ball radius {} mm of tool \"{}\"",
                                                 core::format_number(tool->tool.radius_mm), tool->name));
    }
    op.check.clearance_mm = t.number_in("body_clearance_mm", "the gap of neck, shank and holder to the part", 0.0,
                                        kMaxBodyClearance_mm, "mm")
                                .value_or(op.check.clearance_mm);
    read_machine_key(t, *table, source, i, problems, op);
    op.post_tolerance_mm = t.number_in("post_tolerance_mm", "the tool-tip deviation allowed", kMinPostTolerance_mm,
                                       kMaxPostTolerance_mm, "mm")
                               .value_or(kDefaultTrajectoryShare * op.check.gouge_tolerance_mm);  // half the budget
    op.path_tolerance_mm = t.number_in("path_tolerance_mm", "the deviation the controller's blending may add",
                                       kMinPathTolerance_mm, kMaxPathTolerance_mm, "mm")
                               .value_or(kDefaultTrajectoryShare * op.check.gouge_tolerance_mm);
    op.spindle_rpm =
        t.number_in("spindle_rpm", "the spindle speed", kMinSpindle_rpm, kMaxSpindle_rpm, "1/min").value_or(op.spindle_rpm);
    // Default: the tool's place among the [[tool]] tables, so that each tool has its own T number.
    const int default_number = tool ? static_cast<int>(tool - job.tools.data()) + 1 : op.tool_number;
    op.tool_number = t.integer_in("tool_number", "the T and H number", 1, kMaxToolNumber).value_or(default_number);
    if (op.kind != OperationKind::Finish) op.simulation.cell_mm = kDefaultRoughCell_mm;  // measured against a target
    read_verify_keys(t, *table, job, op);
    std::vector<Diagnostic> check_problems = collision::validate(op.check);
    for (auto& d : check_problems) {
      if (d.key == "clearance_mm") d.key = "body_clearance_mm";
    }
    t.add_located(check_problems);
    for (const Operation& other : ops) {
      if (!op.name.empty() && other.name == op.name) {
        t.reject("name", fmt::format("another [[operation]] is already called \"{}\"; names must be unique", op.name));
      }
      if (other.tool_number == op.tool_number && other.tool != op.tool) {  // one line per T in tool.tbl
        t.reject("tool_number", fmt::format("operation \"{}\" gives T{} to tool \"{}\"; one tool per T number",
                                            other.name, op.tool_number, other.tool));
      }
    }
    if (finish && ball) check_against_part(t, *table, job, op, *tool);
    ops.push_back(std::move(op));
  }
  return ops;
}

/// [[stock]] tables: at most one per part, each holding its part (the part's exact extent inside the stock).
std::vector<PartStock> read_stocks(const toml::array* tables, const Job& job, std::string_view text,
                                   const std::string& source, std::vector<Diagnostic>& problems) {
  std::vector<PartStock> stocks;
  if (!tables) return stocks;
  for (std::size_t i = 0; i < tables->size(); ++i) {
    const toml::table* table = (*tables)[i].as_table();
    if (!table) continue;
    TableReader t(*table, fmt::format("stock[{}]", i), text, source, problems);
    t.reject_unknown(kStockKeys);
    t.require("part", "\"wave_generator\", \"end_face_gear\", \"tooth_front_end\" or \"tooth_rear_end\"");
    t.require("kind", "\"annulus\" or \"offset\"");
    PartStock s;
    const std::optional<std::string> part = t.choice("part", kPartChoices);
    if (part) s.part = *surface::part_kind(*part);
    if (const toml::node* node = table->get("part")) s.line = static_cast<int>(node->source().begin.line);
    const std::optional<std::string> kind = t.choice("kind", {"annulus", "offset"});
    if (!kind) continue;
    const std::vector<std::string> annulus_keys = {"r_inner_mm", "r_outer_mm", "z_min_mm", "z_max_mm"};
    bool read = true;
    const auto value = [&](const char* key, const char* what, double lo, double hi, double& field) {
      const std::optional<double> v = t.number_in(key, what, lo, hi, "mm");
      if (v) field = *v;
      read = read && v.has_value();
    };
    if (*kind == "annulus") {
      s.stock.kind = surface::StockKind::Annulus;
      if (table->get("allowance_mm")) t.reject("allowance_mm", "applies only with kind = \"offset\"");
      for (const std::string& key : annulus_keys) t.require(key.c_str(), "a length in mm");
      value("r_inner_mm", "the stock's inner radius, 0 for a full cylinder", 0.0, kMaxDriveLength_mm, s.stock.r_inner_mm);
      value("r_outer_mm", "the stock's outer radius", 0.0, kMaxDriveLength_mm, s.stock.r_outer_mm);
      value("z_min_mm", "the stock's bottom", -kMaxDriveLength_mm, kMaxDriveLength_mm, s.stock.z_min_mm);
      value("z_max_mm", "the stock's top", -kMaxDriveLength_mm, kMaxDriveLength_mm, s.stock.z_max_mm);
    } else {
      s.stock.kind = surface::StockKind::Offset;
      for (const std::string& key : annulus_keys) {
        if (table->get(key)) t.reject(key.c_str(), "applies only with kind = \"annulus\"");
      }
      t.require("allowance_mm", "the allowance over every face in mm");
      value("allowance_mm", "the allowance over every face of the part", kMinStockAllowance_mm, kMaxStockAllowance_mm,
            s.stock.allowance_mm);
    }
    if (!part) continue;
    if (read) t.add_located(surface::check_stock(s.stock, part_faces(job, s.part)));
    for (const PartStock& other : stocks) {
      if (other.part == s.part) {
        t.reject("part", fmt::format("a second [[stock]] for \"{}\" (the first is at line {}); one stock per part",
                                     *part, other.line));
      }
    }
    stocks.push_back(s);
  }
  return stocks;
}

/// The TOML value of an override: as TOML reads it, else a bare word as a string (axis=bisector); none when it is
/// neither.
std::optional<toml::node_view<toml::node>> parsed_value(toml::table& holder, const KeyOverride& o) {
  try {
    holder = toml::parse("v = " + o.value);
    return holder["v"];
  } catch (const toml::parse_error&) {
  }
  if (o.value.find_first_of("\"'\\ \t\r\n#=[]{}") != std::string::npos) return std::nullopt;
  try {
    holder = toml::parse("v = \"" + o.value + "\"");
    return holder["v"];
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
}

/// Sets the overridden keys in the parsed job; returns, for each key as the readers name it ("design.lambda",
/// "operation[1].scallop_mm"), where its value came from. Throws core::InvalidInput for keys the job file
/// does not allow or cannot take, naming the option they came from.
std::map<std::string, std::string> apply_overrides(toml::table& root, const std::vector<KeyOverride>& overrides) {
  std::map<std::string, std::string> origin;
  std::vector<Diagnostic> problems;
  for (const KeyOverride& o : overrides) {
    const std::string said = o.origin + " " + o.key + "=" + o.value;
    const auto fail = [&](std::string message) { problems.push_back({o.origin, o.key, 0, 0, o.value, std::move(message)}); };
    std::vector<std::string> path;
    for (std::size_t begin = 0;;) {
      const std::size_t dot = o.key.find('.', begin);
      path.push_back(o.key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
      if (dot == std::string::npos) break;
      begin = dot + 1;
    }
    toml::table* table = nullptr;
    std::string reader_key;
    const std::vector<std::string>* allowed = nullptr;
    static const std::vector<std::string> parts_names = parts_key_names();
    if ((path[0] == "design" || path[0] == "parts") && path.size() == 2) {
      if (!root.contains(path[0])) root.insert(path[0], toml::table{});
      table = root[path[0]].as_table();
      allowed = path[0] == "design" ? &kDesignKeys : &parts_names;
      reader_key = path[0] + "." + path[1];
    } else if ((path[0] == "tool" || path[0] == "operation") && path.size() == 3) {
      allowed = path[0] == "tool" ? &kToolKeys : &kOperationKeys;
      std::string names;
      if (toml::array* tables = root[path[0]].as_array()) {
        for (std::size_t i = 0; i < tables->size(); ++i) {
          toml::table* t = (*tables)[i].as_table();
          const std::optional<std::string> name = t ? (*t)["name"].value<std::string>() : std::nullopt;
          if (!name) continue;
          names += (names.empty() ? "\"" : ", \"") + *name + "\"";
          if (*name == path[1]) {
            table = t;
            reader_key = fmt::format("{}[{}].{}", path[0], i, path[2]);
          }
        }
      }
      if (!table) {
        fail(fmt::format("the job has no [[{}]] named \"{}\"; its {}s: {}", path[0], path[1], path[0],
                         names.empty() ? "none" : names));
        continue;
      }
    } else {
      fail("allowed keys: design.<key>, parts.<key>, tool.<tool name>.<key> or operation.<operation name>.<key>");
      continue;
    }
    const std::string& key = path.back();
    if (!table) {
      fail(fmt::format("[{}] must be a table", path[0]));
      continue;
    }
    if (std::find(allowed->begin(), allowed->end(), key) == allowed->end() || key == "name" || key == "holder") {
      std::string keys;
      for (const std::string& k : *allowed) {
        if (k != "name" && k != "holder") keys += (keys.empty() ? "" : ", ") + k;
      }
      fail(fmt::format("unknown key; allowed in {}: {}", path[0], keys));
      continue;
    }
    toml::table holder;
    const auto value = parsed_value(holder, o);
    if (!value || !value->node()) {
      fail("not a value: write a number (0.65, 40), true/false, a word (fixed) or a quoted string (\"fixed\")");
      continue;
    }
    table->insert_or_assign(key, *value->node());
    origin[reader_key] = said;
  }
  if (!problems.empty()) throw core::InvalidInput(std::move(problems));
  return origin;
}

}  // namespace

KeyOverride parse_override(std::string_view text, const std::string& origin) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == text.size()) {
    throw core::InvalidInput({{origin, "", 0, 0, std::string(text),
                               "expected KEY=VALUE, e.g. design.lambda=0.65 or operation.cam_finish.scallop_mm=0.001"}});
  }
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1)), origin};
}

Job parse_job(std::string_view text, const std::string& source, const std::vector<KeyOverride>& overrides) {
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
  const std::map<std::string, std::string> overridden = apply_overrides(root, overrides);

  std::vector<Diagnostic> problems;
  for (const auto& [key, node] : root) {
    if (std::find(kTables.begin(), kTables.end(), key.str()) == kTables.end()) {
      problems.push_back(file_problem(source, std::string(key.str()), &node,
                                      "unknown top-level key; allowed: the tables [design], [parts], [[tool]], [[operation]], [[stock]] and [limits]"));
    } else if ((key.str() == "tool" || key.str() == "operation" || key.str() == "stock") ? !node.is_array_of_tables()
                                                                                          : !node.is_table()) {
      const bool array = key.str() == "tool" || key.str() == "operation" || key.str() == "stock";
      problems.push_back(file_problem(source, std::string(key.str()), &node,
                                      array ? fmt::format("must be an array of tables ([[{}]])", key.str())
                                            : fmt::format("must be a table ([{}])", key.str())));
    }
  }
  const toml::table* design_table = root["design"].as_table();
  if (!design_table) {
    if (!root.contains("design")) {
      problems.push_back(file_problem(source, "design", nullptr, "missing: the job needs a [design] table"));
    }
    throw core::InvalidInput(std::move(problems));
  }

  TableReader design_reader(*design_table, "design", text, source, problems);
  const drive::DesignSpec spec = read_design(design_reader);
  const drive::DesignResult result = drive::make_design(spec);
  design_reader.add_located(result.problems);

  static const toml::table no_parts;
  const toml::table* parts_table = root["parts"].as_table();
  TableReader parts_reader(parts_table ? *parts_table : no_parts, "parts", text, source, problems);
  cad::CarrierOptions carrier;
  const surface::PartBodyOptions parts = read_parts(parts_reader, carrier);
  if (result.design) {
    parts_reader.add_located(surface::check_part_options(*result.design, parts));
    std::vector<Diagnostic> carrier_problems;
    if (!(std::isfinite(carrier.thickness_mm) && carrier.thickness_mm > 0.0)) {
      carrier_problems.push_back(core::problem("carrier_thickness_mm", carrier.thickness_mm, "must be a length > 0 mm"));
    }
    if (!(std::isfinite(carrier.inner_rim_mm) && carrier.inner_rim_mm > 0.0 && carrier.inner_rim_mm < result.design->R_f_mm)) {
      carrier_problems.push_back(core::problem("carrier_inner_rim_mm", carrier.inner_rim_mm,
                                               fmt::format("must be > 0 mm and < R_f_mm = {}", result.design->R_f_mm)));
    }
    if (!(std::isfinite(carrier.outer_rim_mm) && carrier.outer_rim_mm > 0.0)) {
      carrier_problems.push_back(core::problem("carrier_outer_rim_mm", carrier.outer_rim_mm, "must be a length > 0 mm"));
    }
    const double max_corner = cad::max_slot_corner_radius_mm(*result.design);
    if (!(carrier.slot_corner_radius_mm >= 0.0 && carrier.slot_corner_radius_mm < max_corner)) {
      carrier_problems.push_back(core::problem(
          "carrier_slot_corner_radius_mm", carrier.slot_corner_radius_mm,
          fmt::format("must be 0 (sharp slot corners) or a radius > 0 and < {} mm, the largest corner radius the slots hold",
                      core::format_number(max_corner))));
    }
    parts_reader.add_located(carrier_problems);
  }

  Job job{source, result.design.value_or(drive::DriveDesign{}), parts, carrier, {}, {}, {}, {}};
  if (const toml::table* limits_table = root["limits"].as_table()) {
    job.limits = read_limits(*limits_table, text, source, problems);
  }
  job.limits.source = source;
  job.tools = read_tools(root["tool"].as_array(), text, source, problems);
  if (result.design && !parts_reader.any_problem()) {
    job.operations = read_operations(root["operation"].as_array(), job, text, source, problems);
    job.stocks = read_stocks(root["stock"].as_array(), job, text, source, problems);
    const toml::array* op_tables = root["operation"].as_array();
    for (std::size_t i = 0; i < job.operations.size(); ++i) {
      const Operation& op = job.operations[i];
      if (op.kind != OperationKind::Rough || job.stock_of(op.part)) continue;
      const toml::table* table = op_tables ? (*op_tables)[i].as_table() : nullptr;
      problems.push_back(file_problem(source, fmt::format("operation[{}].part", i), table ? table->get("part") : nullptr,
                                      fmt::format("a roughing starts from its part's blank: add a [[stock]] with part = "
                                                  "\"{}\"",
                                                  surface::part_name(op.part))));
    }
  }
  if (!problems.empty() || !result.design) {
    for (Diagnostic& d : problems) {  // a value that came from the command line says so
      if (const auto it = overridden.find(d.key); it != overridden.end()) d.message += " (set by " + it->second + ")";
    }
    throw core::InvalidInput(std::move(problems));
  }
  return job;
}

std::string operation_kind_name(OperationKind kind) {
  switch (kind) {
    case OperationKind::Rough: return "rough";
    case OperationKind::SemiFinish: return "semi_finish";
    case OperationKind::Finish: break;
  }
  return "finish";
}

bool valid_name(const std::string& name) {
  return !name.empty() && name.size() <= 100 && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
         });
}

std::filesystem::path postprocessors_dir() {
  if (const char* env = std::getenv("HELICAM_POSTPROCESSORS"); env && *env) return env;
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  // Installed: P/bin/helicam beside P/share/helicam/postprocessors.
  const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "helicam" / "postprocessors";
  if (std::filesystem::is_directory(installed)) return installed;
  // A program of the build tree (helicam or a test) reads the files of the source tree it was built from.
  const std::string build_tree = HELICAM_BINARY_DIR;
  if (!error && exe.string().rfind(build_tree + "/", 0) == 0) return HELICAM_POSTPROCESSORS_DIR;
  return installed;
}

surface::PartFaces part_faces(const Job& job, surface::PartKind kind) {
  return surface::part_faces(job.design, kind, job.parts);
}

const surface::Stock* Job::stock_of(surface::PartKind part) const {
  for (const PartStock& s : stocks) {
    if (s.part == part) return &s.stock;
  }
  return nullptr;
}

const toolpath::Tool& Job::tool_of(const Operation& op) const {
  for (const NamedTool& t : tools) {
    if (t.name == op.tool) return t.tool;
  }
  throw std::logic_error("operation " + op.name + " names an unknown tool " + op.tool);
}

namespace {

std::string read_job_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw core::InvalidInput({{path.string(), "", 0, 0, "", "no such job file"}});
  }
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
  return text;
}

}  // namespace

void check_overrides(const std::filesystem::path& path, const std::vector<KeyOverride>& overrides) {
  const std::string text = read_job_text(path);
  toml::table root;
  try {
    root = toml::parse(text, path.string());
  } catch (const toml::parse_error&) {
    parse_job(text, path.string());  // reports the syntax error as parse_job does
  }
  apply_overrides(root, overrides);
}

Job read_job_file(const std::filesystem::path& path, const std::vector<KeyOverride>& overrides) {
  return parse_job(read_job_text(path), path.string(), overrides);
}

}  // namespace helicam::job
