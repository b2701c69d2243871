# The programs as LinuxCNC's motion controller executes them (tests/motion/README.md).
add_executable(helicam_motion_measure motion_measure.cpp)
target_link_libraries(helicam_motion_measure PRIVATE helicam::job CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
helicam_warnings(helicam_motion_measure)

# The D2 sample job, its gear operation narrowed to contact radii 30-31 mm so that planning takes seconds; the cam
# operation is the sample's. Its toolpaths are the fixture of the motion tests.
set(motion_job ${PROJECT_SOURCE_DIR}/samples/d2.toml)
set(motion_gear_set --set operation.gear_finish.r_min_mm=30 --set operation.gear_finish.r_max_mm=31)
set(motion_plan ${CMAKE_CURRENT_BINARY_DIR}/d2)
add_test(NAME motion_plan_d2 COMMAND $<TARGET_FILE:helicam> -q run ${motion_job} ${motion_gear_set} --out ${motion_plan})
set_tests_properties(motion_plan_d2 PROPERTIES FIXTURES_SETUP motion_d2 LABELS motion TIMEOUT 600)
# One program through LinuxCNC (tests/motion/motion.sh --check): it fails when a cutting move leaves the plan by
# more than the operation's gouge tolerance, a rapid comes closer to the part than its clearance, or the cycle
# time differs from helicam's estimate by more than 5 %.
function(helicam_motion_test name)
  cmake_parse_arguments(M "" "OPERATION;POSES;SPEEDUP;PLAN;FIXTURE;LABEL;TIMEOUT" "SET" ${ARGN})
  set(args --job ${motion_job} --operation ${M_OPERATION} ${M_SET} --toolpath ${M_PLAN}/${M_OPERATION}.toolpath.csv
      --speedup ${M_SPEEDUP} --out ${CMAKE_CURRENT_BINARY_DIR}/${name} --timeout ${M_TIMEOUT}
      --measure $<TARGET_FILE:helicam_motion_measure>)
  if(M_POSES)
    list(APPEND args --poses ${M_POSES})
  endif()
  list(APPEND args --check)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/motion.sh ${args})
  math(EXPR ctest_timeout "${M_TIMEOUT} + 120")
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${M_FIXTURE} RESOURCE_LOCK linuxcnc LABELS ${M_LABEL}
                       TIMEOUT ${ctest_timeout})
endfunction()

# In the suite (label motion): prefixes of more than 200 motion blocks each with the tool change, the approach,
# plunges, helix screws (G93), crest pivots (G2/G3), links (G94) and the retract: the cam's first 500 poses (230
# blocks, 3.6 min of machine time), the gear's first 1000 (212 blocks, 45 s). LinuxCNC at 4x real time
# (libfaketime).
helicam_motion_test(motion_cam_prefix OPERATION cam_finish POSES 500 SPEEDUP 4
                    PLAN ${motion_plan} FIXTURE motion_d2 LABEL motion TIMEOUT 300)
helicam_motion_test(motion_gear_prefix OPERATION gear_finish SET ${motion_gear_set} POSES 1000 SPEEDUP 4
                    PLAN ${motion_plan} FIXTURE motion_d2 LABEL motion TIMEOUT 240)
# The cam's roughing from the blank: its first 120 poses (124 blocks, 2.1 min of machine time: the approach above the
# blank, the helical ramp into the first layer, its rings of circles and helices, the steps between rings). A ring's
# circle is a block of C alone: with a tiny X Y Z part LinuxCNC ran it at C's top speed, 8x the programmed feed.
helicam_motion_test(motion_cam_rough_prefix OPERATION cam_rough POSES 120 SPEEDUP 4
                    PLAN ${motion_plan} FIXTURE motion_d2 LABEL motion TIMEOUT 240)
# Registered with -DHELICAM_MOTION_LONG=ON only. Label motion-long (`ctest -L motion-long`): the whole sample job
# planned (minutes), the whole cam program (804 blocks, 14.3 min of machine time, about 4 min at 4x) with its root
# passes, and the first 2 000 blocks of the sample's gear program. Label motion-whole (`ctest -L motion-whole`):
# the whole gear program (48 861 blocks, 162 min of machine time as estimated: about 41 min at 4x, plus the
# measurement of some 9.7 million samples). `ctest -L motion` matches all three labels (a regular expression);
# `-L '^motion$'` is the suite's.
option(HELICAM_MOTION_LONG "Register the long LinuxCNC motion tests (labels motion-long and motion-whole)" OFF)
if(HELICAM_MOTION_LONG)
  set(motion_plan_full ${CMAKE_CURRENT_BINARY_DIR}/d2-full)
  add_test(NAME motion_plan_d2_full COMMAND $<TARGET_FILE:helicam> -q run ${motion_job} --out ${motion_plan_full})
  set_tests_properties(motion_plan_d2_full PROPERTIES FIXTURES_SETUP motion_d2_full LABELS motion-long TIMEOUT 1800)
  helicam_motion_test(motion_cam_whole OPERATION cam_finish SPEEDUP 4
                      PLAN ${motion_plan_full} FIXTURE motion_d2_full LABEL motion-long TIMEOUT 1800)
  helicam_motion_test(motion_gear_2000 OPERATION gear_finish POSES 1941 SPEEDUP 4
                      PLAN ${motion_plan_full} FIXTURE motion_d2_full LABEL motion-long TIMEOUT 900)
  helicam_motion_test(motion_gear_whole OPERATION gear_finish SPEEDUP 4
                      PLAN ${motion_plan_full} FIXTURE motion_d2_full LABEL motion-whole TIMEOUT 5400)
endif()
