#include "helicam/preview/deviation_preview.hpp"

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include <fmt/format.h>

#include "helicam/core/atomic_file.hpp"
#include "helicam/core/error.hpp"

namespace helicam::preview {

void write_deviation_vti(const std::filesystem::path& path, const GridValues& g) {
  const std::size_t n = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  if (g.nx <= 0 || g.ny <= 0 || g.deviation_mm.size() != n || g.height_mm.size() != n || !(g.cell_mm > 0.0)) {
    throw core::InvalidInput({core::problem("grid", static_cast<double>(g.deviation_mm.size()),
                                            fmt::format("must hold nx * ny = {} values and a cell > 0", n))});
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(g.nx, g.ny, 1);
  image->SetOrigin(g.x0_mm, g.y0_mm, 0.0);
  image->SetSpacing(g.cell_mm, g.cell_mm, 1.0);
  vtkNew<vtkFloatArray> deviation;
  deviation->SetName("deviation_um");
  deviation->SetNumberOfTuples(static_cast<vtkIdType>(n));
  vtkNew<vtkFloatArray> height;
  height->SetName("height_mm");
  height->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) {
    deviation->SetValue(static_cast<vtkIdType>(i), 1000.0f * g.deviation_mm[i]);
    height->SetValue(static_cast<vtkIdType>(i), static_cast<float>(g.height_mm[i]));
  }
  image->GetPointData()->AddArray(deviation);
  image->GetPointData()->AddArray(height);
  image->GetPointData()->SetActiveScalars("deviation_um");
  core::AtomicFile file(path);
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetFileName(file.temp_path().c_str());
  writer->SetInputData(image);
  writer->SetDataModeToBinary();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1) throw core::IoError(fmt::format("{}: the VTK image writer failed", path.string()));
  file.commit();
}

}  // namespace helicam::preview
