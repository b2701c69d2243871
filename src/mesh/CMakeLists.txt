# Module mesh: TriMesh, tessellation from exact faces, STL, mesh checks (CGAL kept inside mesh_check.cpp).
find_package(CGAL REQUIRED)

helicam_module(mesh
  SOURCES tri_mesh.cpp tessellate.cpp stl.cpp mesh_check.cpp
  PUBLIC_DEPS helicam::surface
  PRIVATE_DEPS CGAL::CGAL fmt::fmt)
