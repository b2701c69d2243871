# Tests of module verify.
helicam_test(verify_tests
  SOURCES simulation_test.cpp rough_simulation_test.cpp program_cut_test.cpp
  DEPS helicam::verify)
