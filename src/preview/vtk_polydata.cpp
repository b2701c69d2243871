#include "vtk_polydata.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <variant>

#include <Eigen/Geometry>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedIntArray.h>
#include <vtkXMLPolyDataWriter.h>

#include "helicam/core/error.hpp"

namespace helicam::preview::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string last_line(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  const std::size_t nl = text.find_last_of('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

template <class Array>
vtkSmartPointer<Array> named(const char* name, int components = 1) {
  auto a = vtkSmartPointer<Array>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  return a;
}

void invalid(std::string key, double value, std::string message) {
  throw core::InvalidInput({core::problem(std::move(key), value, std::move(message))});
}

}  // namespace

void VtkErrorCatcher::Execute(vtkObject* /*caller*/, unsigned long event, void* data) {
  const std::string text = data != nullptr ? last_line(static_cast<const char*>(data)) : std::string("(no message)");
  if (event == vtkCommand::ErrorEvent) {
    errors.push_back(text);
  } else {
    warnings.push_back(text);
  }
}

void VtkErrorCatcher::watch(vtkObject* object) {
  object->AddObserver(vtkCommand::ErrorEvent, this);
  object->AddObserver(vtkCommand::WarningEvent, this);
}

void check_options(const PreviewOptions& o) {
  std::vector<core::Diagnostic> problems;
  if (!(o.display_chord_mm > 0.0) || !std::isfinite(o.display_chord_mm)) {
    problems.push_back(core::problem("display_chord_mm", o.display_chord_mm, "the display chord tolerance must be > 0 mm"));
  }
  if (!(o.display_axis_step_rad > 0.0) || !std::isfinite(o.display_axis_step_rad)) {
    problems.push_back(
        core::problem("display_axis_step_rad", o.display_axis_step_rad, "the display axis step must be > 0 rad"));
  }
  if (o.tool_segments < 3) {
    problems.push_back(core::problem("tool_segments", o.tool_segments, "the tool needs >= 3 facets around its axis"));
  }
  if (o.ball_intervals < 1) {
    problems.push_back(core::problem("ball_intervals", o.ball_intervals, "the ball needs >= 1 latitude interval"));
  }
  if (!problems.empty()) throw core::InvalidInput(std::move(problems));
}

// ---------------------------------------------------------------------------------------------- part

vtkSmartPointer<vtkPolyData> part_polydata(const mesh::TriMesh& mesh, const std::vector<mesh::FaceRef>& faces) {
  if (!faces.empty() && faces.size() != mesh.triangles.size()) {
    invalid("faces", static_cast<double>(faces.size()),
            "the face list must be empty or have one entry per triangle (" + std::to_string(mesh.triangles.size()) + ")");
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    points->SetPoint(static_cast<vtkIdType>(i), v.x(), v.y(), v.z());
  }
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->AllocateExact(static_cast<vtkIdType>(mesh.triangles.size()), static_cast<vtkIdType>(3 * mesh.triangles.size()));
  const auto n = static_cast<int>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    std::array<vtkIdType, 3> ids{};
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][static_cast<std::size_t>(k)];
      if (v < 0 || v >= n) {
        invalid("triangles[" + std::to_string(t) + "]", v,
                "a vertex index must be in [0, " + std::to_string(n) + ")");
      }
      ids[static_cast<std::size_t>(k)] = v;
    }
    cells->InsertNextCell(3, ids.data());
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetPolys(cells);
  if (!faces.empty()) {
    auto kind = named<vtkIntArray>("face_kind");
    auto flank = named<vtkIntArray>("flank");
    kind->SetNumberOfTuples(static_cast<vtkIdType>(faces.size()));
    flank->SetNumberOfTuples(static_cast<vtkIdType>(faces.size()));
    for (std::size_t t = 0; t < faces.size(); ++t) {
      kind->SetValue(static_cast<vtkIdType>(t), static_cast<int>(faces[t].kind));
      flank->SetValue(static_cast<vtkIdType>(t), faces[t].kind == mesh::FaceKind::Flank ? faces[t].flank : -1);
    }
    data->GetCellData()->AddArray(kind);
    data->GetCellData()->AddArray(flank);
  }
  return data;
}

// ------------------------------------------------------------------------------------------ toolpath

namespace {

struct Sample {
  toolpath::Pose pose;
  std::int64_t source = 0;  // pose index (the screw's start for interpolated samples)
  bool interpolated = false;
  int move_kind = 0;        // 0 none, 1 linear, 2 screw
  double clearance_mm = std::numeric_limits<double>::quiet_NaN();
};

/// Every display point of the path once, in path order: the poses and the inner samples of screw moves (at the
/// display chord and axis step). index[i]: the sample of pose i.
std::vector<Sample> display_samples(const toolpath::Toolpath& path, const ToolpathAnnotations& notes,
                                    const PreviewOptions& options, std::vector<std::size_t>& index) {
  std::vector<Sample> samples;
  const std::size_t np = path.poses.size();
  const bool with_clearance = !notes.clearance_mm.empty();
  index.assign(np, 0);
  for (std::size_t i = 0; i < np; ++i) {
    if (i > 0) {
      const toolpath::Pose& a = path.poses[i - 1];
      const toolpath::Pose& b = path.poses[i];
      const toolpath::Move& m = path.moves[i - 1];
      if (const auto* screw = std::get_if<toolpath::ScrewMove>(&m)) {
        const int steps = toolpath::screw_substeps(a, *screw, options.display_chord_mm, options.display_axis_step_rad);
        const std::vector<toolpath::Pose> inner = toolpath::sample_screw(a, *screw, steps);
        for (std::size_t k = 0; k + 1 < inner.size(); ++k) {
          Sample s;
          s.pose = inner[k];
          s.pose.feed = b.feed;
          s.pose.pass = b.pass;
          s.source = static_cast<std::int64_t>(i - 1);
          s.interpolated = true;
          s.move_kind = 2;
          if (with_clearance) s.clearance_mm = std::min(notes.clearance_mm[i - 1], notes.clearance_mm[i]);
          samples.push_back(std::move(s));
        }
      }
    }
    Sample s;
    s.pose = path.poses[i];
    s.source = static_cast<std::int64_t>(i);
    s.move_kind = i == 0 ? 0 : (std::holds_alternative<toolpath::ScrewMove>(path.moves[i - 1]) ? 2 : 1);
    if (with_clearance) s.clearance_mm = notes.clearance_mm[i];
    index[i] = samples.size();
    samples.push_back(std::move(s));
  }
  return samples;
}

/// A run of moves with the same arrival feed kind and pass: [first sample, last sample], one polyline cell.
struct Run {
  std::size_t first = 0, last = 0;
  int feed = 0, pass = -1;
};

/// The runs of the path, in order; `index`: the sample of each pose.
std::vector<Run> runs_of(const toolpath::Toolpath& path, const std::vector<std::size_t>& index) {
  std::vector<Run> runs;
  const std::size_t np = path.poses.size();
  if (np == 1) runs.push_back({0, 0, static_cast<int>(path.poses[0].feed), path.poses[0].pass});
  for (std::size_t m = 0; m + 1 < np; ++m) {
    const toolpath::Pose& b = path.poses[m + 1];
    const int feed = static_cast<int>(b.feed);
    if (!runs.empty() && runs.back().feed == feed && runs.back().pass == b.pass) {
      runs.back().last = index[m + 1];
    } else {
      runs.push_back({index[m], index[m + 1], feed, b.pass});
    }
  }
  return runs;
}

}  // namespace

vtkSmartPointer<vtkPolyData> toolpath_polydata(const toolpath::Toolpath& path, const ToolpathAnnotations& notes,
                                               const PreviewOptions& options) {
  check_options(options);
  const std::size_t np = path.poses.size();
  if (path.moves.size() + (np > 0 ? 1 : 0) != np) {
    invalid("moves", static_cast<double>(path.moves.size()),
            "a toolpath needs one move between consecutive poses (" + std::to_string(np) + " poses)");
  }
  const bool with_clearance = !notes.clearance_mm.empty();
  if (with_clearance && notes.clearance_mm.size() != np) {
    invalid("clearance_mm", static_cast<double>(notes.clearance_mm.size()),
            "the clearances must be empty or one per pose (" + std::to_string(np) + ")");
  }

  std::vector<std::size_t> index;  // index[i] = the sample of pose i
  const std::vector<Sample> samples = display_samples(path, notes, options, index);

  // Events of the report on their samples.
  const std::size_t ns = samples.size();
  std::vector<unsigned char> gouge(ns, 0), collision(ns, 0);
  std::vector<double> depth(ns, std::numeric_limits<double>::quiet_NaN());
  if (notes.report != nullptr) {
    for (const collision::GougeEvent& e : notes.report->events) {
      if (e.pose >= np || (e.on_move && e.pose + 1 >= np)) {
        invalid("report.events.pose", static_cast<double>(e.pose),
                "a report event must name a pose (or move start) of the path (" + std::to_string(np) + " poses)");
      }
      std::size_t at = index[e.pose];
      if (e.on_move) {
        const double span = static_cast<double>(index[e.pose + 1] - index[e.pose]);
        at += static_cast<std::size_t>(std::lround(std::clamp(e.move_parameter, 0.0, 1.0) * span));
      }
      (e.kind == collision::EventKind::Gouge ? gouge : collision)[at] = 1;
      if (std::isnan(depth[at]) || e.depth_mm > depth[at]) depth[at] = e.depth_mm;
    }
  }

  const std::vector<Run> runs = runs_of(path, index);

  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto axis = named<vtkDoubleArray>("axis", 3);
  auto feed = named<vtkIntArray>("feed_kind");
  auto move = named<vtkIntArray>("move_kind");
  auto pass = named<vtkIntArray>("pass");
  auto r = named<vtkDoubleArray>("contact_r_mm");
  auto phi = named<vtkDoubleArray>("contact_phi_rad");
  auto flank = named<vtkIntArray>("flank");
  auto flags = named<vtkUnsignedIntArray>("flags");
  auto pose = named<vtkTypeInt64Array>("pose");
  auto interpolated = named<vtkUnsignedCharArray>("interpolated");
  auto gouge_a = named<vtkUnsignedCharArray>("gouge");
  auto collision_a = named<vtkUnsignedCharArray>("collision");
  auto depth_a = named<vtkDoubleArray>("event_depth_mm");
  auto clearance = named<vtkDoubleArray>("clearance_mm");
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  auto cell_feed = named<vtkIntArray>("feed_kind");
  auto cell_pass = named<vtkIntArray>("pass");

  vtkIdType next = 0;
  for (const Run& run : runs) {
    cells->InsertNextCell(static_cast<int>(run.last - run.first + 1));
    for (std::size_t k = run.first; k <= run.last; ++k) {
      const Sample& s = samples[k];
      const toolpath::Pose& p = s.pose;
      points->InsertNextPoint(p.center_mm.x(), p.center_mm.y(), p.center_mm.z());
      axis->InsertNextTuple3(p.axis.x(), p.axis.y(), p.axis.z());
      feed->InsertNextValue(static_cast<int>(p.feed));
      move->InsertNextValue(s.move_kind);
      pass->InsertNextValue(p.pass);
      r->InsertNextValue(p.r_mm);
      phi->InsertNextValue(p.phi_rad);
      flank->InsertNextValue(p.flank);
      flags->InsertNextValue(p.flags);
      pose->InsertNextValue(s.source);
      interpolated->InsertNextValue(s.interpolated ? 1 : 0);
      if (notes.report != nullptr) {
        gouge_a->InsertNextValue(gouge[k]);
        collision_a->InsertNextValue(collision[k]);
        depth_a->InsertNextValue(depth[k]);
      }
      if (with_clearance) clearance->InsertNextValue(s.clearance_mm);
      cells->InsertCellPoint(next++);
    }
    cell_feed->InsertNextValue(run.feed);
    cell_pass->InsertNextValue(run.pass);
  }

  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetLines(cells);
  vtkPointData* pd = data->GetPointData();
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{axis, feed, move, pass, r, phi, flank, flags, pose, interpolated}) {
    pd->AddArray(a);
  }
  if (notes.report != nullptr) {
    pd->AddArray(gouge_a);
    pd->AddArray(collision_a);
    pd->AddArray(depth_a);
  }
  if (with_clearance) pd->AddArray(clearance);
  data->GetCellData()->AddArray(cell_feed);
  data->GetCellData()->AddArray(cell_pass);
  auto ball = named<vtkDoubleArray>("ball_radius_mm");
  ball->InsertNextValue(path.ball_radius_mm);
  data->GetFieldData()->AddArray(ball);
  return data;
}

// ---------------------------------------------------------------------------------------------- tool

namespace {

struct Profile {
  std::vector<std::array<double, 2>> stations;  // (z from tip, r) [mm]
  std::vector<toolpath::ToolPart> part;         // per segment stations[k] -> stations[k + 1]
  std::vector<int> holder;
};

bool on_axis(double r) { return r <= 1e-12; }

Profile tool_profile(const toolpath::Tool& tool, const PreviewOptions& options) {
  if (std::vector<core::Diagnostic> problems = toolpath::validate(tool); !problems.empty()) {
    for (core::Diagnostic& d : problems) d.key = "tool." + d.key;
    throw core::InvalidInput(std::move(problems));
  }
  Profile p;
  const double corner = toolpath::corner_radius_of(tool);
  const double bottom = tool.radius_mm - corner;  // radius of the flat bottom: 0 for a ball
  p.stations.push_back({0.0, 0.0});
  const auto add = [&p](double z, double r, const toolpath::ToolSection& s) {
    p.stations.push_back({z, r});
    p.part.push_back(s.part);
    p.holder.push_back(s.holder_index);
  };
  for (const toolpath::ToolSection& s : toolpath::envelope(tool)) {
    if (s.part == toolpath::ToolPart::End) {
      // The flat bottom disc, then the corner: the circle of radius r about (z r, radius R - r) from the bottom up
      // to the section's top (the ball's sphere, the bull's torus; none for a flat end).
      if (bottom > 0.0) add(0.0, bottom, s);
      if (corner > 0.0) {
        const double theta_end = std::acos(std::clamp(1.0 - s.z_end_mm / corner, -1.0, 1.0));
        const int n = std::max(1, static_cast<int>(std::ceil(options.ball_intervals * theta_end / (kPi / 2) - 1e-9)));
        for (int k = 1; k <= n; ++k) {
          const double theta = theta_end * k / n;
          add(corner * (1.0 - std::cos(theta)), bottom + corner * std::sin(theta), s);
        }
      }
      continue;
    }
    if (std::abs(p.stations.back()[1] - s.r_begin_mm) > 1e-12) add(s.z_begin_mm, s.r_begin_mm, s);  // shoulder
    add(s.z_end_mm, s.r_end_mm, s);
  }
  const toolpath::ToolPart top = p.part.back();
  const int top_holder = p.holder.back();
  p.stations.push_back({p.stations.back()[0], 0.0});  // cap
  p.part.push_back(top);
  p.holder.push_back(top_holder);
  return p;
}

std::size_t profile_triangles(const Profile& p, int segments) {
  std::size_t count = 0;
  for (std::size_t k = 0; k + 1 < p.stations.size(); ++k) {
    const bool a = on_axis(p.stations[k][1]), b = on_axis(p.stations[k + 1][1]);
    if (!(a && b)) count += static_cast<std::size_t>(segments) * ((a || b) ? 1u : 2u);
  }
  return count;
}

}  // namespace

vtkSmartPointer<vtkPolyData> tool_polydata(const toolpath::Tool& tool, const toolpath::Toolpath& path,
                                           const std::vector<std::size_t>& poses, const PreviewOptions& options) {
  check_options(options);
  const Profile profile = tool_profile(tool, options);
  for (std::size_t i : poses) {
    if (i >= path.poses.size()) {
      invalid("tool_poses", static_cast<double>(i),
              "a tool pose must be an index into the toolpath's poses (" + std::to_string(path.poses.size()) + ")");
    }
  }
  const int n = options.tool_segments;
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  auto part = named<vtkIntArray>("tool_part");
  auto holder = named<vtkIntArray>("holder_index");
  auto pose_a = named<vtkTypeInt64Array>("pose");

  for (std::size_t pi : poses) {
    const toolpath::Pose& pose = path.poses[pi];
    const Eigen::Vector3d a = pose.axis.normalized();
    const Eigen::Vector3d helper = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = (helper - helper.dot(a) * a).normalized();
    const Eigen::Vector3d v = a.cross(u);
    const Eigen::Vector3d tip = pose.center_mm - toolpath::corner_radius_of(tool) * a;

    std::vector<vtkIdType> first(profile.stations.size());
    for (std::size_t k = 0; k < profile.stations.size(); ++k) {
      const double z = profile.stations[k][0], r = profile.stations[k][1];
      first[k] = points->GetNumberOfPoints();
      if (on_axis(r)) {
        const Eigen::Vector3d x = tip + z * a;
        points->InsertNextPoint(x.x(), x.y(), x.z());
        continue;
      }
      for (int j = 0; j < n; ++j) {
        const double t = 2.0 * kPi * j / n;
        const Eigen::Vector3d x = tip + z * a + r * (std::cos(t) * u + std::sin(t) * v);
        points->InsertNextPoint(x.x(), x.y(), x.z());
      }
    }
    const auto id = [&](std::size_t k, int j) {
      return on_axis(profile.stations[k][1]) ? first[k] : first[k] + j % n;
    };
    const auto tri = [&](vtkIdType p0, vtkIdType p1, vtkIdType p2, std::size_t k) {
      const vtkIdType ids[3] = {p0, p1, p2};
      cells->InsertNextCell(3, ids);
      part->InsertNextValue(static_cast<int>(profile.part[k]));
      holder->InsertNextValue(profile.holder[k]);
      pose_a->InsertNextValue(static_cast<std::int64_t>(pi));
    };
    for (std::size_t k = 0; k + 1 < profile.stations.size(); ++k) {
      const bool lo = on_axis(profile.stations[k][1]), hi = on_axis(profile.stations[k + 1][1]);
      if (lo && hi) continue;
      for (int j = 0; j < n; ++j) {
        // Counter-clockwise seen from outside: (k, j) -> (k, j + 1) runs along +t, k -> k + 1 up the profile.
        if (lo) {
          tri(id(k, j), id(k + 1, j + 1), id(k + 1, j), k);
        } else if (hi) {
          tri(id(k, j), id(k, j + 1), id(k + 1, j), k);
        } else {
          tri(id(k, j), id(k, j + 1), id(k + 1, j + 1), k);
          tri(id(k, j), id(k + 1, j + 1), id(k + 1, j), k);
        }
      }
    }
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetPolys(cells);
  data->GetCellData()->AddArray(part);
  data->GetCellData()->AddArray(holder);
  data->GetCellData()->AddArray(pose_a);
  return data;
}

std::size_t tool_triangle_count_of(const toolpath::Tool& tool, const PreviewOptions& options) {
  check_options(options);
  return profile_triangles(tool_profile(tool, options), options.tool_segments);
}

// --------------------------------------------------------------------------------------------- write

void write_vtp(const vtkSmartPointer<vtkPolyData>& data, const std::filesystem::path& file,
               const std::filesystem::path& target, const PreviewOptions& options) {
  auto catcher = vtkSmartPointer<VtkErrorCatcher>::New();
  auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  catcher->watch(writer);
  writer->SetInputData(data);
  writer->SetFileName(file.c_str());
  writer->SetHeaderTypeToUInt64();
  if (options.binary) {
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
  } else {
    writer->SetDataModeToAscii();
    writer->SetCompressorTypeToNone();
  }
  const int ok = writer->Write();
  if (ok == 0 || writer->GetErrorCode() != 0 || catcher->has_error()) {
    throw core::IoError(target.string() + ": cannot write VTK PolyData" +
                        (catcher->has_error() ? ": " + catcher->first_error() : std::string()));
  }
}

}  // namespace helicam::preview::detail
