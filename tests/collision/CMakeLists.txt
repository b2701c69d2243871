# Tests of module collision.
helicam_test(collision_tests
  SOURCES gouge_checker_test.cpp ball_index_test.cpp check_toolpath_test.cpp end_shape_test.cpp groove_test.cpp response_test.cpp symmetry_test.cpp
  DEPS helicam::collision)
