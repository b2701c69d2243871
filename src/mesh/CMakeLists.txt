# Module mesh: TriMesh, tessellation from exact faces, STL, mesh checks (CGAL kept inside).
