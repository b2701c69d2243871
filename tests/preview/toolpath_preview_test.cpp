#include "helicam/preview/toolpath_preview.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkPointData.h>

#include "helicam/core/error.hpp"
#include "preview_test_support.hpp"

namespace helicam::preview {
namespace {

using testing::read_vtp;
using testing::scratch_dir;
using testing::small_toolpath;

/// Display points each move contributes beyond its start: screw sub-steps, or 1.
std::vector<int> move_points(const toolpath::Toolpath& t, const PreviewOptions& o) {
  std::vector<int> out;
  for (std::size_t i = 0; i < t.moves.size(); ++i) {
    const auto* s = std::get_if<toolpath::ScrewMove>(&t.moves[i]);
    out.push_back(s ? toolpath::screw_substeps(t.poses[i], *s, o.display_chord_mm, o.display_axis_step_rad) : 1);
  }
  return out;
}

TEST(ToolpathPreview, OnePolylinePerRunWithEveryArray) {
  const toolpath::Toolpath t = small_toolpath();
  ASSERT_EQ(t.poses.size(), 9u);
  const std::filesystem::path dir = scratch_dir("toolpath");
  const std::filesystem::path file = dir / "finish_toolpath.vtp";
  const PreviewOptions o;
  write_toolpath_vtp(file, t, {}, o);
  vtkSmartPointer<vtkPolyData> data = read_vtp(file);

  // Every move arrives with another (feed kind, pass) than the one before: one polyline per move.
  const std::vector<int> steps = move_points(t, o);
  vtkIdType expected_points = 0;
  for (int s : steps) expected_points += s + 1;
  ASSERT_EQ(data->GetNumberOfLines(), static_cast<vtkIdType>(t.moves.size()));
  ASSERT_EQ(data->GetNumberOfPoints(), expected_points);
  EXPECT_GT(steps[1], 10);  // a 0.6 rad screw at r = 30 to 10 um needs many chords

  vtkPointData* pd = data->GetPointData();
  const std::vector<std::pair<const char*, int>> arrays = {
      {"axis", 3}, {"feed_kind", 1}, {"move_kind", 1}, {"pass", 1}, {"contact_r_mm", 1}, {"contact_phi_rad", 1},
      {"flank", 1}, {"flags", 1}, {"pose", 1}, {"interpolated", 1}};
  for (const auto& [name, components] : arrays) {
    vtkDataArray* a = pd->GetArray(name);
    ASSERT_NE(a, nullptr) << name;
    EXPECT_EQ(a->GetNumberOfComponents(), components) << name;
    EXPECT_EQ(a->GetNumberOfTuples(), expected_points) << name;
  }
  EXPECT_EQ(pd->GetArray("gouge"), nullptr);
  EXPECT_EQ(pd->GetArray("clearance_mm"), nullptr);
  ASSERT_NE(data->GetCellData()->GetArray("feed_kind"), nullptr);
  ASSERT_NE(data->GetCellData()->GetArray("pass"), nullptr);
  vtkDataArray* ball = data->GetFieldData()->GetArray("ball_radius_mm");
  ASSERT_NE(ball, nullptr);
  EXPECT_DOUBLE_EQ(ball->GetTuple1(0), 1.0);

  // Cell k is move k: its feed kind and pass are those of the pose it arrives at.
  vtkDataArray* cell_feed = data->GetCellData()->GetArray("feed_kind");
  vtkDataArray* cell_pass = data->GetCellData()->GetArray("pass");
  auto ids = vtkSmartPointer<vtkIdList>::New();
  vtkDataArray* pose = pd->GetArray("pose");
  vtkDataArray* interp = pd->GetArray("interpolated");
  vtkDataArray* move = pd->GetArray("move_kind");
  vtkDataArray* r = pd->GetArray("contact_r_mm");
  vtkDataArray* phi = pd->GetArray("contact_phi_rad");
  vtkDataArray* axis = pd->GetArray("axis");
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c) {
    const toolpath::Pose& end = t.poses[static_cast<std::size_t>(c) + 1];
    EXPECT_EQ(static_cast<int>(cell_feed->GetTuple1(c)), static_cast<int>(end.feed));
    EXPECT_EQ(static_cast<int>(cell_pass->GetTuple1(c)), end.pass);
    data->GetCellPoints(c, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), steps[static_cast<std::size_t>(c)] + 1);
    const vtkIdType first = ids->GetId(0), last = ids->GetId(ids->GetNumberOfIds() - 1);
    EXPECT_EQ(static_cast<long>(pose->GetTuple1(first)), static_cast<long>(c));
    EXPECT_EQ(static_cast<long>(pose->GetTuple1(last)), static_cast<long>(c) + 1);
    EXPECT_EQ(interp->GetTuple1(first), 0.0);
    EXPECT_EQ(interp->GetTuple1(last), 0.0);
    double x[3];
    data->GetPoint(last, x);
    EXPECT_NEAR(x[0], end.center_mm.x(), 1e-12);
    EXPECT_NEAR(x[2], end.center_mm.z(), 1e-12);
    EXPECT_NEAR(axis->GetComponent(last, 0), end.axis.x(), 1e-12);
    const bool screw = std::holds_alternative<toolpath::ScrewMove>(t.moves[static_cast<std::size_t>(c)]);
    EXPECT_EQ(static_cast<int>(move->GetTuple1(last)), screw ? 2 : 1);
    if (screw) {
      // The inner samples lie on the helix: constant distance to the axis and contact r, phi in between.
      const vtkIdType mid = ids->GetId(ids->GetNumberOfIds() / 2);
      EXPECT_EQ(interp->GetTuple1(mid), 1.0);
      data->GetPoint(mid, x);
      EXPECT_NEAR(std::hypot(x[0], x[1]), std::hypot(end.center_mm.x(), end.center_mm.y()), 1e-9);
      EXPECT_NEAR(r->GetTuple1(mid), end.r_mm, 1e-12);
      const double a = t.poses[static_cast<std::size_t>(c)].phi_rad, b = end.phi_rad;
      EXPECT_GT(phi->GetTuple1(mid), std::min(a, b));
      EXPECT_LT(phi->GetTuple1(mid), std::max(a, b));
    }
  }
  // The first point of the path has no move arriving.
  EXPECT_EQ(move->GetTuple1(0), 0.0);
  std::filesystem::remove_all(dir);
}

TEST(ToolpathPreview, ConsecutiveMovesOfOneRunShareAPolyline) {
  toolpath::Toolpath t;
  for (int i = 0; i < 4; ++i) t.poses.push_back(testing::pose_at(30.0 + i, 0.0, 6.0, toolpath::FeedKind::Feed, 0));
  t.moves.assign(3, toolpath::LinearMove{});
  const std::filesystem::path dir = scratch_dir("toolpath_run");
  write_toolpath_vtp(dir / "t.vtp", t);
  vtkSmartPointer<vtkPolyData> data = read_vtp(dir / "t.vtp");
  EXPECT_EQ(data->GetNumberOfLines(), 1);
  EXPECT_EQ(data->GetNumberOfPoints(), 4);
  std::filesystem::remove_all(dir);
}

TEST(ToolpathPreview, GougeFlagsAndClearances) {
  const toolpath::Toolpath t = small_toolpath();
  collision::GougeReport report;
  collision::GougeEvent g;
  g.kind = collision::EventKind::Gouge;
  g.pose = 2;
  g.depth_mm = 0.005;
  report.events.push_back(g);
  collision::GougeEvent c;
  c.kind = collision::EventKind::Collision;
  c.pose = 3;  // on the screw 3 -> 4, half way
  c.on_move = true;
  c.move_parameter = 0.5;
  c.body = toolpath::ToolPart::Holder;
  c.depth_mm = -0.2;
  report.events.push_back(c);
  ToolpathAnnotations notes;
  notes.report = &report;
  for (std::size_t i = 0; i < t.poses.size(); ++i) notes.clearance_mm.push_back(0.1 * static_cast<double>(i));

  const std::filesystem::path dir = scratch_dir("toolpath_gouge");
  write_toolpath_vtp(dir / "t.vtp", t, notes);
  vtkSmartPointer<vtkPolyData> data = read_vtp(dir / "t.vtp");
  vtkPointData* pd = data->GetPointData();
  vtkDataArray* gouge = pd->GetArray("gouge");
  vtkDataArray* coll = pd->GetArray("collision");
  vtkDataArray* depth = pd->GetArray("event_depth_mm");
  vtkDataArray* clearance = pd->GetArray("clearance_mm");
  vtkDataArray* pose = pd->GetArray("pose");
  vtkDataArray* interp = pd->GetArray("interpolated");
  ASSERT_NE(gouge, nullptr);
  ASSERT_NE(coll, nullptr);
  ASSERT_NE(depth, nullptr);
  ASSERT_NE(clearance, nullptr);
  int gouges = 0, collisions = 0;
  for (vtkIdType p = 0; p < data->GetNumberOfPoints(); ++p) {
    const auto source = static_cast<std::size_t>(pose->GetTuple1(p));
    const bool inner = interp->GetTuple1(p) != 0.0;
    if (gouge->GetTuple1(p) != 0.0) {
      ++gouges;
      EXPECT_EQ(source, 2u);
      EXPECT_FALSE(inner);
      EXPECT_DOUBLE_EQ(depth->GetTuple1(p), 0.005);
    }
    if (coll->GetTuple1(p) != 0.0) {
      ++collisions;
      EXPECT_EQ(source, 3u);
      EXPECT_TRUE(inner);
      EXPECT_DOUBLE_EQ(depth->GetTuple1(p), -0.2);
    }
    if (gouge->GetTuple1(p) == 0.0 && coll->GetTuple1(p) == 0.0) {
      EXPECT_TRUE(std::isnan(depth->GetTuple1(p)));
    }
    // Poses carry their clearance, screw samples the smaller of their two poses'.
    EXPECT_NEAR(clearance->GetTuple1(p), 0.1 * static_cast<double>(source), 1e-12);
  }
  EXPECT_EQ(gouges, 2);      // pose 2 ends one polyline and starts the next
  EXPECT_EQ(collisions, 1);  // the middle sample of the screw
  std::filesystem::remove_all(dir);
}

TEST(ToolpathPreview, BrokenInputIsInvalidInput) {
  toolpath::Toolpath t = small_toolpath();
  const std::filesystem::path dir = scratch_dir("toolpath_bad");
  ToolpathAnnotations wrong;
  wrong.clearance_mm = {1.0, 2.0};
  EXPECT_THROW(write_toolpath_vtp(dir / "a.vtp", t, wrong), core::InvalidInput);
  collision::GougeReport report;
  report.events.emplace_back();
  report.events.back().pose = 99;
  ToolpathAnnotations far;
  far.report = &report;
  EXPECT_THROW(write_toolpath_vtp(dir / "b.vtp", t, far), core::InvalidInput);
  PreviewOptions o;
  o.display_chord_mm = 0.0;
  EXPECT_THROW(write_toolpath_vtp(dir / "c.vtp", t, {}, o), core::InvalidInput);
  t.moves.pop_back();
  EXPECT_THROW(write_toolpath_vtp(dir / "d.vtp", t), core::InvalidInput);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace helicam::preview
