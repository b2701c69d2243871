#include "helicam/preview/part_preview.hpp"

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>

#include "helicam/core/error.hpp"
#include "preview_test_support.hpp"

namespace helicam::preview {
namespace {

using testing::d2_cam;
using testing::read_vtp;
using testing::scratch_dir;

TEST(PartPreview, D2CamReadsBackWithItsFaces) {
  const mesh::TessellationResult& cam = d2_cam();
  const std::filesystem::path dir = scratch_dir("part");
  const std::filesystem::path file = dir / "cam.vtp";
  write_part_vtp(file, cam);
  ASSERT_TRUE(std::filesystem::exists(file));
  // Nothing but the target is left in the folder (the temporary was renamed onto it).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);

  vtkSmartPointer<vtkPolyData> data = read_vtp(file);
  ASSERT_EQ(data->GetNumberOfPoints(), static_cast<vtkIdType>(cam.mesh.vertices.size()));
  ASSERT_EQ(data->GetNumberOfPolys(), static_cast<vtkIdType>(cam.mesh.triangles.size()));
  vtkDataArray* kind = data->GetCellData()->GetArray("face_kind");
  vtkDataArray* flank = data->GetCellData()->GetArray("flank");
  ASSERT_NE(kind, nullptr);
  ASSERT_NE(flank, nullptr);
  EXPECT_EQ(kind->GetNumberOfComponents(), 1);
  EXPECT_EQ(kind->GetNumberOfTuples(), data->GetNumberOfCells());

  bool saw_flank = false, saw_plane = false;
  auto ids = vtkSmartPointer<vtkIdList>::New();
  int mismatches = 0;
  for (std::size_t t = 0; t < cam.mesh.triangles.size(); ++t) {
    const auto c = static_cast<vtkIdType>(t);
    const mesh::FaceRef& f = cam.triangle_faces[t];
    mismatches += static_cast<int>(kind->GetTuple1(c)) != static_cast<int>(f.kind);
    mismatches += static_cast<int>(flank->GetTuple1(c)) != (f.kind == mesh::FaceKind::Flank ? f.flank : -1);
    saw_flank = saw_flank || f.kind == mesh::FaceKind::Flank;
    saw_plane = saw_plane || f.kind == mesh::FaceKind::LowerPlane;
    if (t % 997 != 0) continue;
    data->GetCellPoints(c, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 3);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(ids->GetId(k), cam.mesh.triangles[t][static_cast<std::size_t>(k)]);
      double x[3];
      data->GetPoint(ids->GetId(k), x);
      const Eigen::Vector3d& v = cam.mesh.vertices[static_cast<std::size_t>(ids->GetId(k))];
      EXPECT_DOUBLE_EQ(x[0], v.x());
      EXPECT_DOUBLE_EQ(x[2], v.z());
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_TRUE(saw_flank);
  EXPECT_TRUE(saw_plane);
  std::filesystem::remove_all(dir);
}

TEST(PartPreview, AsciiMeshWithoutFacesHasNoFaceArrays) {
  mesh::TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::filesystem::path dir = scratch_dir("part_ascii");
  PreviewOptions o;
  o.binary = false;
  write_part_vtp(dir / "tet.vtp", m, {}, o);
  vtkSmartPointer<vtkPolyData> data = read_vtp(dir / "tet.vtp");
  EXPECT_EQ(data->GetNumberOfPoints(), 4);
  EXPECT_EQ(data->GetNumberOfPolys(), 4);
  EXPECT_EQ(data->GetCellData()->GetArray("face_kind"), nullptr);
  double x[3];
  data->GetPoint(3, x);
  EXPECT_DOUBLE_EQ(x[2], 1.0);
  std::filesystem::remove_all(dir);
}

TEST(PartPreview, BadInputAndMissingFolderAreTypedErrors) {
  mesh::TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  const std::filesystem::path dir = scratch_dir("part_bad");
  EXPECT_THROW(write_part_vtp(dir / "a.vtp", m, std::vector<mesh::FaceRef>(2)), core::InvalidInput);
  mesh::TriMesh broken = m;
  broken.triangles = {{0, 1, 5}};
  EXPECT_THROW(write_part_vtp(dir / "b.vtp", broken), core::InvalidInput);
  EXPECT_THROW(write_part_vtp(dir / "no_such_folder" / "c.vtp", m), core::IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.vtp"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace helicam::preview
