#include "helicam/preview/part_preview.hpp"

#include "helicam/core/atomic_file.hpp"
#include "vtk_polydata.hpp"

namespace helicam::preview {

void write_part_vtp(const std::filesystem::path& path, const mesh::TriMesh& mesh,
                    const std::vector<mesh::FaceRef>& faces, const PreviewOptions& options) {
  detail::check_options(options);
  const vtkSmartPointer<vtkPolyData> data = detail::part_polydata(mesh, faces);
  core::AtomicFile file(path);
  detail::write_vtp(data, file.temp_path(), path, options);
  file.commit();
}

void write_part_vtp(const std::filesystem::path& path, const mesh::TessellationResult& tessellation,
                    const PreviewOptions& options) {
  write_part_vtp(path, tessellation.mesh, tessellation.triangle_faces, options);
}

}  // namespace helicam::preview
