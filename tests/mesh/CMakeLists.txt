# Tests of module mesh.
helicam_test(mesh_tests
  SOURCES tri_mesh_test.cpp tessellate_test.cpp stl_test.cpp mesh_check_test.cpp
  DEPS helicam::mesh)
