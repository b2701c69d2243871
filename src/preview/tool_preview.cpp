#include "helicam/preview/tool_preview.hpp"

#include "helicam/core/atomic_file.hpp"
#include "vtk_polydata.hpp"

namespace helicam::preview {

void write_tool_vtp(const std::filesystem::path& path, const toolpath::Tool& tool,
                    const toolpath::Toolpath& toolpath, const std::vector<std::size_t>& poses,
                    const PreviewOptions& options) {
  const vtkSmartPointer<vtkPolyData> data = detail::tool_polydata(tool, toolpath, poses, options);
  core::AtomicFile file(path);
  detail::write_vtp(data, file.temp_path(), path, options);
  file.commit();
}

std::size_t tool_triangle_count(const toolpath::Tool& tool, const PreviewOptions& options) {
  return detail::tool_triangle_count_of(tool, options);
}

}  // namespace helicam::preview
