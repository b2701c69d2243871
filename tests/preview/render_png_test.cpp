// Runs under Xvfb (ctest wraps it in xvfb-run): the picture has the requested size and is not blank.
#include "helicam/preview/render_png.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include "helicam/core/error.hpp"
#include "preview_test_support.hpp"

namespace helicam::preview {
namespace {

/// Copies a picture to $HELICAM_PREVIEW_KEEP (a folder) when set, to look at it.
void keep(const std::filesystem::path& png) {
  if (const char* dir = std::getenv("HELICAM_PREVIEW_KEEP")) {
    std::filesystem::copy_file(png, std::filesystem::path(dir) / png.filename(),
                               std::filesystem::copy_options::overwrite_existing);
  }
}

struct Picture {
  int width = 0, height = 0, components = 0;
  double variance = 0.0;  // of the grey level over all pixels [grey level^2, 0..255]
};

Picture read_png(const std::filesystem::path& file) {
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  Picture p;
  int dims[3];
  img->GetDimensions(dims);
  p.width = dims[0];
  p.height = dims[1];
  p.components = img->GetNumberOfScalarComponents();
  double sum = 0.0, sum2 = 0.0;
  const auto n = static_cast<double>(dims[0]) * dims[1];
  for (int y = 0; y < dims[1]; ++y) {
    for (int x = 0; x < dims[0]; ++x) {
      double grey = 0.0;
      for (int c = 0; c < std::min(3, p.components); ++c) grey += img->GetScalarComponentAsDouble(x, y, 0, c);
      grey /= std::min(3, p.components);
      sum += grey;
      sum2 += grey * grey;
    }
  }
  p.variance = sum2 / n - (sum / n) * (sum / n);
  return p;
}

JobPreview d2_job() {
  JobPreview job;
  job.parts.push_back({"cam", testing::d2_cam().mesh, {}});
  OperationPreview op;
  op.name = "finish";
  op.toolpath = testing::small_toolpath();
  op.tool = toolpath::Tool{};
  op.tool_poses = {4};
  job.operations.push_back(std::move(op));
  return job;
}

TEST(RenderPng, PictureOfTheRequestedSizeAndNotBlank) {
  ASSERT_TRUE(display_available()) << "run this program under xvfb-run -a -s \"-screen 0 1024x768x24\"";
  const std::filesystem::path dir = testing::scratch_dir("png");
  const JobPreview job = d2_job();
  RenderOptions o;
  o.width_px = 640;
  o.height_px = 400;
  o.color_by = "feed_kind";
  const RenderStats stats = render_png(dir / "finish.png", job, o);
  RecordProperty("render_seconds", std::to_string(stats.seconds));
  EXPECT_GT(stats.toolpath_points, 50u);
  keep(dir / "finish.png");
  const Picture p = read_png(dir / "finish.png");
  EXPECT_EQ(p.width, 640);
  EXPECT_EQ(p.height, 400);
  EXPECT_GE(p.components, 3);
  EXPECT_GT(p.variance, 100.0);
  std::filesystem::remove_all(dir);
}

TEST(RenderPng, ColourByPassWithoutRapidsAndOnlyAToolpath) {
  const std::filesystem::path dir = testing::scratch_dir("png2");
  JobPreview job = d2_job();
  job.parts.clear();
  RenderOptions o;
  o.width_px = 300;
  o.height_px = 500;
  o.color_by = "pass";
  o.show_rapids = false;
  o.operation = 0;
  o.elevation_rad = 3.14159265358979323846 / 2;  // straight down
  render_png(dir / "top.png", job, o);
  keep(dir / "top.png");
  const Picture p = read_png(dir / "top.png");
  EXPECT_EQ(p.width, 300);
  EXPECT_EQ(p.height, 500);
  EXPECT_GT(p.variance, 1.0);
  std::filesystem::remove_all(dir);
}

TEST(RenderPng, OnePicturePerOperation) {
  const std::filesystem::path dir = testing::scratch_dir("png_ops");
  JobPreview job = d2_job();
  job.operations.push_back(job.operations[0]);
  job.operations.back().name = "finish 2";
  job.operations.back().tool.reset();
  RenderOptions o;
  o.width_px = 200;
  o.height_px = 150;
  o.color_by = "contact_r_mm";
  const OperationPictures pics = render_operation_pngs(dir, "d2", job, o);
  ASSERT_EQ(pics.files.size(), 2u);
  EXPECT_EQ(pics.files[0], dir / "d2_finish.png");
  EXPECT_EQ(pics.files[1], dir / "d2_finish_2.png");
  for (const auto& f : pics.files) {
    const Picture p = read_png(f);
    EXPECT_EQ(p.width, 200);
    EXPECT_EQ(p.height, 150);
    EXPECT_GT(p.variance, 100.0);
  }
  std::filesystem::remove_all(dir);
}

TEST(RenderPng, UnknownColourArrayIsInvalidInput) {
  const std::filesystem::path dir = testing::scratch_dir("png3");
  RenderOptions o;
  o.color_by = "temperature";
  try {
    render_png(dir / "x.png", d2_job(), o);
    ADD_FAILURE() << "unknown array accepted";
  } catch (const core::InvalidInput& e) {
    const std::string what = core::format(e.diagnostics().front());
    EXPECT_NE(what.find("feed_kind"), std::string::npos) << what;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace helicam::preview

namespace helicam::preview {
namespace {

// The cost of a full-resolution picture (the D2 cam at the default 1 um tessellation, 1024 x 768); disabled
// by default, run with --gtest_also_run_disabled_tests. Records render_seconds and the triangle count.
TEST(RenderPng, DISABLED_TimeOfTheD2CamAtItsDefaultTessellation) {
  const mesh::TessellationResult cam = mesh::tessellate(surface::wave_generator_faces(test::d2()));
  JobPreview job;
  job.parts.push_back({"cam", cam.mesh, {}});
  OperationPreview op;
  op.name = "finish";
  op.toolpath = testing::small_toolpath();
  op.tool = toolpath::Tool{};
  op.tool_poses = {4};
  job.operations.push_back(std::move(op));
  const std::filesystem::path dir = testing::scratch_dir("png_full");
  const RenderStats stats = render_png(dir / "full.png", job);
  RecordProperty("triangles", std::to_string(cam.mesh.triangles.size()));
  RecordProperty("render_seconds", std::to_string(stats.seconds));
  EXPECT_GT(stats.seconds, 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace helicam::preview
