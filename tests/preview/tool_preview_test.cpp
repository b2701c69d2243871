#include "helicam/preview/tool_preview.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>

#include <Eigen/Geometry>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>

#include "helicam/core/error.hpp"
#include "preview_test_support.hpp"

namespace helicam::preview {
namespace {

using testing::read_vtp;
using testing::scratch_dir;
using testing::small_toolpath;

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d point(vtkPolyData* d, vtkIdType id) {
  double x[3];
  d->GetPoint(id, x);
  return {x[0], x[1], x[2]};
}

/// The signed volume of the cone of cell c (a triangle) from o: summed over a closed outward surface, its volume.
double cone_volume(vtkPolyData* d, vtkIdType c, const Eigen::Vector3d& o) {
  auto ids = vtkSmartPointer<vtkIdList>::New();
  d->GetCellPoints(c, ids);
  EXPECT_EQ(ids->GetNumberOfIds(), 3);
  const Eigen::Vector3d a = point(d, ids->GetId(0)), b = point(d, ids->GetId(1)), e = point(d, ids->GetId(2));
  return (a - o).dot((b - o).cross(e - o)) / 6.0;
}

/// The volume of neck, shank and the default holder (8 x 20 mm) of a tool [mm^3].
double body_volume(const toolpath::Tool& tool) {
  return kPi * std::pow(tool.neck_radius_mm, 2) * tool.neck_length_mm +
         kPi * std::pow(tool.shank_radius_mm, 2) * tool.shank_length_mm + kPi * 64.0 * 20.0;
}

TEST(ToolPreview, SurfaceOfRevolutionAtThePoses) {
  const toolpath::Toolpath t = small_toolpath();
  toolpath::Tool tool;  // R 1, flutes 6, neck 0.9 x 10, shank 3 x 30, holder 8 x 20
  const std::vector<std::size_t> poses = {2, 4};
  const std::filesystem::path dir = scratch_dir("tool");
  const PreviewOptions o;
  write_tool_vtp(dir / "tool.vtp", tool, t, poses, o);
  vtkSmartPointer<vtkPolyData> data = read_vtp(dir / "tool.vtp");

  const std::size_t per_copy = tool_triangle_count(tool, o);
  ASSERT_EQ(data->GetNumberOfPolys(), static_cast<vtkIdType>(2 * per_copy));
  vtkDataArray* part = data->GetCellData()->GetArray("tool_part");
  vtkDataArray* holder = data->GetCellData()->GetArray("holder_index");
  vtkDataArray* pose = data->GetCellData()->GetArray("pose");
  ASSERT_NE(part, nullptr);
  ASSERT_NE(holder, nullptr);
  ASSERT_NE(pose, nullptr);

  std::set<int> parts;
  std::array<double, 2> volume{0.0, 0.0};
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c) {
    const int k = static_cast<int>(part->GetTuple1(c));
    parts.insert(k);
    const auto p = static_cast<std::size_t>(pose->GetTuple1(c));
    ASSERT_TRUE(p == 2 || p == 4);
    EXPECT_EQ(static_cast<int>(holder->GetTuple1(c)), k == static_cast<int>(toolpath::ToolPart::Holder) ? 0 : -1);
    data->GetCellPoints(c, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 3);
    const Eigen::Vector3d a = point(data, ids->GetId(0)), b = point(data, ids->GetId(1)), d = point(data, ids->GetId(2));
    const Eigen::Vector3d& centre = t.poses[p].center_mm;
    volume[p == 2 ? 0 : 1] += cone_volume(data, c, centre);
    if (k == static_cast<int>(toolpath::ToolPart::End)) {
      for (const Eigen::Vector3d& x : {a, b, d}) EXPECT_NEAR((x - centre).norm(), tool.radius_mm, 1e-9);
    }
  }
  EXPECT_EQ(parts, (std::set<int>{0, 1, 2, 3, 4}));

  // Closed and outward oriented: the enclosed volume is that of the solid of revolution, less the
  // faceting (48 facets: factor sin(2 pi / 48) 48 / (2 pi) = 0.99715).
  const double R = tool.radius_mm;
  const double exact = 2.0 / 3.0 * kPi * R * R * R + kPi * R * R * (tool.flute_length_mm - R) + body_volume(tool);
  for (double v : volume) EXPECT_NEAR(v / exact, 0.99715, 0.002);

  // The lowest point along the axis of the copy at pose 2 is the tip, centre - R axis.
  const toolpath::Pose& p2 = t.poses[2];
  double lowest = 1e9;
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i) {
    const Eigen::Vector3d x = point(data, i);
    if ((x - p2.center_mm).norm() < 100.0 && (x - t.poses[4].center_mm).norm() > (x - p2.center_mm).norm()) {
      lowest = std::min(lowest, (x - p2.center_mm).dot(p2.axis));
    }
  }
  EXPECT_NEAR(lowest, -R, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(ToolPreview, FlatAndBullEndsStandOnTheirTipWithTheirCornerAbove) {
  const toolpath::Toolpath t = small_toolpath();
  toolpath::Tool flat;  // R 1, flutes 6, neck 0.9 x 10, shank 3 x 30, holder 8 x 20
  flat.shape = toolpath::ToolShape::Flat;
  toolpath::Tool bull = flat;
  bull.shape = toolpath::ToolShape::Bull;
  bull.corner_radius_mm = 0.25;
  const std::filesystem::path dir = scratch_dir("tool_ends");
  const PreviewOptions o;
  for (const toolpath::Tool& tool : {flat, bull}) {
    const double R = tool.radius_mm, r = toolpath::corner_radius_of(tool), e = R - r;
    write_tool_vtp(dir / "end.vtp", tool, t, {2}, o);
    vtkSmartPointer<vtkPolyData> data = read_vtp(dir / "end.vtp");
    ASSERT_EQ(data->GetNumberOfPolys(), static_cast<vtkIdType>(tool_triangle_count(tool, o)));
    // Both have the fan of the bottom disc; the bull's corner adds the ball's 12 latitude bands of a quarter.
    EXPECT_EQ(tool_triangle_count(tool, o) - tool_triangle_count(flat, o),
              tool.shape == toolpath::ToolShape::Bull ? 12u * 2u * 48u : 0u);
    vtkDataArray* part = data->GetCellData()->GetArray("tool_part");
    const toolpath::Pose& pose = t.poses[2];
    const Eigen::Vector3d a = pose.axis.normalized();
    const Eigen::Vector3d tip = pose.center_mm - r * a;
    double lowest = 1e9, widest = 0.0, widest_at = -1.0, volume = 0.0;
    std::set<int> parts;
    auto ids = vtkSmartPointer<vtkIdList>::New();
    for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c) {
      const int k = static_cast<int>(part->GetTuple1(c));
      parts.insert(k);
      volume += cone_volume(data, c, pose.center_mm);
      if (k != static_cast<int>(toolpath::ToolPart::End)) continue;
      data->GetCellPoints(c, ids);
      for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i) {
        const Eigen::Vector3d x = point(data, ids->GetId(i)) - tip;
        const double h = x.dot(a), rho = (x - h * a).norm();
        lowest = std::min(lowest, h);
        if (rho > widest + 1e-12) {
          widest = rho;
          widest_at = h;
        }
        if (std::abs(h) < 1e-12) {
          EXPECT_LE(rho, e + 1e-9);  // on the flat bottom
        } else {
          EXPECT_NEAR(std::pow(rho - e, 2) + std::pow(h - r, 2), r * r, 1e-9);  // on the corner's torus
          EXPECT_LE(h, r + 1e-12);
        }
      }
    }
    EXPECT_EQ(parts, (std::set<int>{0, 1, 2, 3, 4}));
    EXPECT_NEAR(lowest, 0.0, 1e-12);     // the tip, r below the CL point
    EXPECT_NEAR(widest, R, 1e-12);       // the end is R wide ...
    EXPECT_NEAR(widest_at, r, 1e-12);    // ... where the corner ends: at the tip for a flat end
    // Closed and outward oriented (faceting factor as above): the corner's solid of revolution
    // pi (e^2 r + pi e r^2 / 2 + 2 r^3 / 3), then the cylinder of the flutes above it.
    const double end = kPi * (e * e * r + kPi * e * r * r / 2.0 + 2.0 / 3.0 * r * r * r);
    const double exact = end + kPi * R * R * (tool.flute_length_mm - r) + body_volume(tool);
    EXPECT_NEAR(volume / exact, 0.99715, 0.002);
  }
  std::filesystem::remove_all(dir);
}

TEST(ToolPreview, TaperedToolAndBadInput) {
  const toolpath::Toolpath t = small_toolpath();
  toolpath::Tool tool;
  tool.taper_angle_rad = 0.1;
  tool.neck_radius_mm = 1.2;
  tool.holder.clear();
  const std::filesystem::path dir = scratch_dir("tool_bad");
  write_tool_vtp(dir / "taper.vtp", tool, t, {0});
  vtkSmartPointer<vtkPolyData> data = read_vtp(dir / "taper.vtp");
  EXPECT_EQ(data->GetNumberOfPolys(), static_cast<vtkIdType>(tool_triangle_count(tool)));

  EXPECT_THROW(write_tool_vtp(dir / "a.vtp", tool, t, {9}), core::InvalidInput);
  toolpath::Tool broken;
  broken.radius_mm = -1.0;
  EXPECT_THROW(write_tool_vtp(dir / "b.vtp", broken, t, {0}), core::InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.vtp"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace helicam::preview
