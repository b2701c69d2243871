#include "helicam/preview/toolpath_preview.hpp"

#include "helicam/core/atomic_file.hpp"
#include "vtk_polydata.hpp"

namespace helicam::preview {

void write_toolpath_vtp(const std::filesystem::path& path, const toolpath::Toolpath& toolpath,
                        const ToolpathAnnotations& annotations, const PreviewOptions& options) {
  const vtkSmartPointer<vtkPolyData> data = detail::toolpath_polydata(toolpath, annotations, options);
  core::AtomicFile file(path);
  detail::write_vtp(data, file.temp_path(), path, options);
  file.commit();
}

}  // namespace helicam::preview
