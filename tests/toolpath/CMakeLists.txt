# Tests of module toolpath.
helicam_test(toolpath_tests
  SOURCES tool_test.cpp toolpath_test.cpp reachability_test.cpp strategy_test.cpp
          plan_test.cpp linking_test.cpp tool_axis_test.cpp drop_cutter_test.cpp rough_test.cpp
          plan_limits_test.cpp
  DEPS helicam::toolpath)
