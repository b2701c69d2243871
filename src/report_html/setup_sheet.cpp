#include "helicam/report_html/setup_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "assets.hpp"
#include "helicam/core/error.hpp"
#include "html.hpp"

namespace helicam::report_html {

using nlohmann::json;

namespace {

/// A JSON number as the sheet prints it: integers whole, others to `digits` significant digits; "-" for null.
std::string number(const json& v, int digits = 4) {
  if (v.is_null()) return "-";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (!std::isfinite(x)) return "-";
    return fmt::format("{:.{}g}", x, digits);
  }
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string um(const json& v) { return v.is_number() ? fmt::format("{:.3f}", 1e3 * v.get<double>()) : "-"; }

std::string base64(const void* data, std::size_t size) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned v = (b[i] << 16) | (i + 1 < size ? b[i + 1] << 8 : 0) | (i + 2 < size ? b[i + 2] : 0);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < size ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[v & 63] : '=';
  }
  return out;
}
template <class T>
std::string base64(const std::vector<T>& v) {
  return base64(v.data(), v.size() * sizeof(T));
}

/// A mesh as the viewer reads it: Float32 positions and Uint32 triangle indices.
json mesh_json(const mesh::TriMesh& m) {
  std::vector<float> positions;
  positions.reserve(3 * m.vertices.size());
  for (const auto& v : m.vertices) {
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(v[k]));
  }
  std::vector<std::uint32_t> triangles;
  triangles.reserve(3 * m.triangles.size());
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) triangles.push_back(static_cast<std::uint32_t>(t[k]));
  }
  return {{"positions", base64(positions)}, {"triangles", base64(triangles)}};
}

/// The scene as the viewer reads it.
json scene_json(const Scene& scene) {
  std::set<std::string> names;
  json setups = json::array();
  for (const SetupScene& s : scene.setups) {
    names.insert(s.name);
    setups.push_back({{"name", s.name}, {"mesh", mesh_json(s.part)}, {"stock", mesh_json(s.stock_mesh)}});
  }
  json ops = json::array();
  for (const OperationScene& o : scene.operations) {
    if (!names.contains(o.setup)) {
      throw core::InvalidInput({{"", "setup", 0, 0, o.setup, "operation " + o.name + " names a setup the scene lacks"}});
    }
    json op = {{"name", o.name},
               {"setup", o.setup},
               {"path",
                {{"points", base64(o.path.points_mm)}, {"kinds", base64(o.path.kinds)}, {"tilt_deg", base64(o.path.tilt_deg)}}},
               {"tool",
                {{"profile", o.tool_profile_mm},
                 {"tip_mm", {o.tool_tip_mm.x(), o.tool_tip_mm.y(), o.tool_tip_mm.z()}},
                 {"axis", {o.tool_axis.x(), o.tool_axis.y(), o.tool_axis.z()}}}}};
    if (o.deviation) {
      const DrawnDeviation& d = *o.deviation;
      op["deviation"] = {{"points", base64(d.points_mm)},
                         {"deviation_mm", base64(d.deviation_mm)},
                         {"point_size_mm", d.cell_mm},
                         {"gouge_limit_mm", d.gouge_limit_mm},
                         {"scallop_limit_mm", d.scallop_limit_mm}};
    }
    ops.push_back(std::move(op));
  }
  return {{"setups", setups}, {"operations", ops}};
}

/// The design figures: scalars by dotted key, the flank angles table left out.
void design_rows(const json& v, const std::string& prefix, Table& t) {
  for (const auto& [k, x] : v.items()) {
    if (k == "angles_deg") continue;
    if (x.is_object()) {
      design_rows(x, prefix + k + ".", t);
    } else {
      t.row({prefix + k, number(x, 6)});
    }
  }
}

std::string design_section(const json& design) {
  Table t({"figure", "value"});
  design_rows(design, "", t);
  Table angles({"r [mm]", "theta1 [deg]", "theta2 [deg]", "alpha1 [deg]", "alpha2 [deg]"});
  for (const json& row : design.value("angles_deg", json::array())) {
    angles.row({number(row.at("r_mm")), number(row.at("theta1")), number(row.at("theta2")), number(row.at("alpha1")),
                number(row.at("alpha2"))});
  }
  return section("design", "Design", t.html() + "<h3>Flank angles</h3>" + angles.html());
}

std::string setups_section(const json& setups) {
  Table t({"setup", "part", "stock (blank) [mm]", "allowance [mm]", "fixture frame", "machine", "work offset [mm]",
           "rotary zero"});
  for (const json& s : setups) {
    const json& k = s.at("stock");
    const std::string ring = fmt::format("ring r {} .. {}, z {} .. {}", number(k.at("r_inner_mm")),
                                         number(k.at("r_outer_mm")), number(k.at("z_min_mm")), number(k.at("z_max_mm")));
    const std::string shape = k.value("kind", "annulus") == "offset"
                                  ? fmt::format("design offset by {}, within {}", number(k.at("allowance_mm")), ring)
                                  : ring;
    const std::string stock =
        k.contains("volume_mm3")
            ? fmt::format("{}; {:.1f} cm³ ({})", shape, 1e-3 * k.at("volume_mm3").get<double>(),
                          k.value("given", false) ? "given" : "derived")
            : shape;
    for (const json& f : s.at("fixtures")) {
      const json& w = f.at("work_offset_mm");
      std::string rotary;
      for (const json& r : f.at("rotary")) rotary += (rotary.empty() ? "" : "; ") + r.get<std::string>();
      t.row({s.at("name").get<std::string>(), s.at("part").get<std::string>(), stock, number(s.at("allowance_mm")),
             s.at("face").get<std::string>(), f.at("machine").get<std::string>(),
             fmt::format("{} ({}, {}, {})", f.at("work_offset_code").get<std::string>(), number(w[0]), number(w[1]),
                         number(w[2])),
             rotary.empty() ? "-" : rotary},
            {{"setup", s.at("name").get<std::string>()}});
    }
  }
  return section("setups", "Setups: stock and fixture", t.html());
}

std::string tools_section(const json& tools) {
  Table t({"tool", "T", "shape", "radius [mm]", "corner radius [mm]", "flute length [mm]", "neck r x length [mm]",
           "shank r x length [mm]", "stick-out [mm]", "overall length [mm]"});
  for (const json& x : tools) {
    std::string numbers;
    for (const json& n : x.at("numbers")) numbers += (numbers.empty() ? "" : ", ") + n.dump();
    t.row({x.at("name").get<std::string>(), numbers, x.at("description").get<std::string>(), number(x.at("radius_mm")),
           number(x.at("corner_radius_mm")), number(x.at("flute_length_mm")),
           number(x.at("neck_radius_mm")) + " x " + number(x.at("neck_length_mm")),
           number(x.at("shank_radius_mm")) + " x " + number(x.at("shank_length_mm")), number(x.at("stick_out_mm")),
           number(x.at("overall_length_mm"))},
          {{"tool", x.at("name").get<std::string>()}});
  }
  return section("tools", "Tools", t.html());
}

std::string program_of(const json& op) {
  const std::string ext = op.at("settings").at("program_extension").get<std::string>();
  for (const json& f : op.at("files")) {
    const std::string p = f.at("path").get<std::string>();
    if (p.size() > ext.size() && p.compare(p.size() - ext.size() - 1, std::string::npos, "." + ext) == 0) return p;
  }
  return "";
}

std::string operations_section(const json& ops) {
  Table t({"operation", "setup", "program", "machine", "tool", "feed [mm/min]", "spindle [1/min]",
           "scallop / chord / gouge / post tol. [um]", "passes", "poses", "cut length [m]", "machining time [min]",
           "blocks", "worst gouge [um]", "collisions", "body clearance [mm]", "simulated gouge / scallop [um]",
           "result"});
  std::string notes;
  for (const json& op : ops) {
    const json& s = op.at("settings");
    const std::string name = op.at("name").get<std::string>();
    const std::string program = program_of(op);
    const bool ok = op.at("ok").get<bool>();
    const double gouge = op.value("worst_gouge_mm", 0.0);
    Row r({{"operation", name}, {"ok", ok ? "yes" : "no"}});
    r.cell(name, "name");
    r.cell(op.at("part").get<std::string>(), "setup");
    r.cell(program.empty() ? "none" : program, "program", program.empty() ? "" : program);
    r.cell(op.value("machine", s.at("machine").get<std::string>()), "machine");
    r.cell(fmt::format("{} (T{})", s.at("tool").get<std::string>(), s.at("tool_number").get<int>()), "tool");
    r.cell(number(s.at("feed_mm_per_min"), 8), "feed_mm_per_min");
    r.cell(number(s.at("spindle_rpm"), 8), "spindle_rpm");
    r.cell(fmt::format("{} / {} / {} / {}", um(s.at("scallop_mm")), um(s.at("chord_tolerance_mm")),
                       um(s.at("gouge_tolerance_mm")), um(s.at("post_tolerance_mm"))),
           "tolerances");
    r.cell(number(op.at("passes")), "passes");
    r.cell(number(op.at("poses")), "poses");
    r.cell(fmt::format("{:.2f}", op.at("cut_length_mm").get<double>() / 1000.0), "cut_length_m");
    r.cell(fmt::format("{:.1f}", op.at("machining_time_min").get<double>()), "machining_time_min");
    r.cell(number(op.value("blocks", json(0))), "blocks");
    r.cell(gouge > 0.0 ? um(op.at("worst_gouge_mm")) : "none", "worst_gouge_um");
    r.cell(number(op.at("collision_events")), "collisions");
    r.cell(number(op.at("min_body_clearance_mm")), "min_body_clearance_mm");
    r.cell(op.value("verified", false)
               ? um(op.at("simulated_max_gouge_mm")) + " / " + um(op.at("simulated_max_scallop_mm"))
               : "not simulated",
           "simulated");
    r.cell(ok ? "ok" : "FAILED", "result");
    t.add(r);
    std::string items;
    if (!ok && !op.at("error").get<std::string>().empty()) items += li("error", op.at("error").get<std::string>());
    for (const json& f : op.at("findings")) items += li("finding", f.get<std::string>());
    if (!items.empty()) notes += fmt::format("<h3>{}</h3><ul data-notes=\"{}\">{}</ul>", escape(name), escape(name), items);
  }
  return section("operations", "Operations", t.html() + (notes.empty() ? "" : "<h3>Findings and warnings</h3>" + notes));
}

/// Machining time summed by setup and by part (a tooth's end setups make one part).
std::string times_section(const json& ops, const json& setups) {
  std::map<std::string, std::string> part_of;
  for (const json& s : setups) part_of[s.at("name").get<std::string>()] = s.at("part").get<std::string>();
  std::map<std::string, double> by_setup, by_part;
  std::map<std::string, int> count;
  double total = 0.0;
  for (const json& op : ops) {
    const std::string setup = op.at("part").get<std::string>();
    const double t = op.at("machining_time_min").get<double>();
    by_setup[setup] += t;
    by_part[part_of.contains(setup) ? part_of.at(setup) : setup] += t;
    ++count[setup];
    total += t;
  }
  Table t({"setup or part", "operations", "machining time [min]"});
  for (const auto& [setup, minutes] : by_setup) {
    t.row({"setup " + setup, std::to_string(count[setup]), fmt::format("{:.1f}", minutes)}, {{"setup-time", setup}});
  }
  for (const auto& [part, minutes] : by_part) {
    t.row({"part " + part, "", fmt::format("{:.1f}", minutes)}, {{"part-time", part}});
  }
  t.row({"job", std::to_string(ops.size()), fmt::format("{:.1f}", total)}, {{"job-time", "total"}});
  return section("times", "Machining time (feed and rapid lengths at the programmed speeds)", t.html());
}

std::string viewer_section(const json& setups) {
  std::string options;
  for (const json& s : setups) {
    options += fmt::format("<option value=\"{0}\">{0}</option>", escape(s.at("name").get<std::string>()));
  }
  std::string boxes;
  for (const auto& [layer, label] : std::vector<std::pair<std::string, std::string>>{
           {"part", "part"}, {"stock", "stock"}, {"path", "toolpaths"}, {"rapid", "rapids"}, {"tool", "tool"},
           {"deviation", "deviation map"}}) {
    boxes += fmt::format("<label><input type=\"checkbox\" data-layer=\"{}\" checked> {}</label> ", layer, label);
  }
  return section("viewer", "3D view",
                 "<div class=\"controls\">setup <select id=\"view-setup\">" + options + "</select> " + boxes +
                     " colour by <select id=\"view-color\"><option value=\"kind\">move kind</option>"
                     "<option value=\"tilt\">tool tilt</option></select></div>"
                     "<canvas id=\"view\"></canvas><p id=\"view-status\" class=\"legend\">"
                     "<span style=\"color:#1f77b4\">&#9632; cut</span> <span style=\"color:#2ca02c\">&#9632; link</span> "
                     "<span style=\"color:#ff7f0e\">&#9632; plunge</span> <span style=\"color:#9467bd\">&#9632; retract</span> "
                     "<span style=\"color:#d62728\">&#9632; rapid</span>; tilt: blue 0&deg; to red 60&deg;; deviation: "
                     "green on target, yellow near the scallop limit, magenta above it, red gouge. Drag to orbit, "
                     "wheel to zoom, right-drag to pan.</p>");
}

}  // namespace

std::string setup_sheet_html(const json& report, const Scene& scene) {
  const json& ops = report.at("operations");
  const json& setups = report.at("setups");
  const bool ok = report.at("ok").get<bool>();
  std::string body = fmt::format(
      "<h1>helicam setup sheet: {}</h1><p class=\"summary\">helicam {} &middot; {} operations &middot; "
      "<span data-key=\"job-ok\" class=\"{}\">{}</span></p>",
      escape(report.at("job").get<std::string>()), escape(report.at("helicam_version").get<std::string>()),
      ops.size(), ok ? "ok" : "failed", ok ? "every operation passed its checks" : "an operation FAILED its checks");
  body += viewer_section(setups);
  body += operations_section(ops);
  body += times_section(ops, setups);
  body += setups_section(setups);
  body += tools_section(report.at("tools"));
  body += design_section(report.at("design"));
  std::string html = page_head("helicam setup sheet: " + report.at("job").get<std::string>());
  html += "<body>" + body;
  html += "<script type=\"application/json\" id=\"helicam-scene\">" + script_safe(scene_json(scene).dump()) + "</script>\n";
  html += "<script>" + std::string(kThreeJs) + "</script>\n";
  html += "<script>" + std::string(kOrbitControlsJs) + "</script>\n";
  html += "<script>" + std::string(kViewerJs) + "</script>\n";
  html += "</body></html>\n";
  return html;
}

std::string batch_index_html(const json& summary) {
  std::vector<std::string> params;
  for (const json& row : summary.at("rows")) {
    for (const auto& [k, v] : row.at("parameters").items()) {
      if (std::find(params.begin(), params.end(), k) == params.end()) params.push_back(k);
    }
  }
  std::vector<std::string> head = {"job", "id", "status"};
  head.insert(head.end(), params.begin(), params.end());
  head.insert(head.end(), {"machining time [min]", "blocks", "errors"});
  Table t(head);
  for (const json& row : summary.at("rows")) {
    const std::string id = row.at("id").get<std::string>();
    const json& results = row.at("results");
    Row r({{"job-id", id}, {"status", row.at("status").get<std::string>()}});
    r.cell(row.at("job").get<std::string>(), "job");
    r.cell(id, "id", row.at("exit_code").get<int>() == 0 || results.contains("total.machining_time_min")
                         ? id + "/report.html" : "");
    r.cell(row.at("status").get<std::string>(), "status");
    for (const auto& p : params) r.cell(number(row.at("parameters").value(p, json())), "parameter");
    r.cell(results.contains("total.machining_time_min")
               ? fmt::format("{:.1f}", results.at("total.machining_time_min").get<double>()) : "-",
           "machining_time_min");
    r.cell(number(results.value("total.blocks", json())), "blocks");
    std::string errors;
    for (const json& e : row.at("errors")) errors += (errors.empty() ? "" : " | ") + e.get<std::string>();
    r.cell(errors, "errors");
    t.add(r);
  }
  const int failed = summary.at("failed").get<int>();
  std::string body = fmt::format("<h1>helicam batch</h1><p class=\"summary\">{} jobs &middot; <span data-key=\"failed\">{}"
                                 "</span> failed</p>",
                                 summary.at("rows").size(), failed);
  body += section("jobs", "Jobs (each links to its setup sheet)", t.html());
  return page_head("helicam batch") + "<body>" + body + "</body></html>\n";
}

}  // namespace helicam::report_html
