# The fuzz targets (targets.hpp): the readers of user files, each fed the bytes of one file. libFuzzer programs
# run them (HELICAM_FUZZ=ON, clang; scripts/fuzz.sh), and fuzz_regression_tests replays the seed corpus
# corpus/<target>/ and every input that once crashed, regressions/<target>/, in the normal suite.
add_library(helicam_fuzz_targets STATIC targets.cpp)
target_link_libraries(helicam_fuzz_targets PUBLIC helicam::job helicam::post)
helicam_warnings(helicam_fuzz_targets)

if(HELICAM_BUILD_TESTS)
  helicam_test(fuzz_regression_tests
    SOURCES replay_test.cpp
    DEPS helicam_fuzz_targets)
endif()

if(HELICAM_FUZZ)
  function(helicam_fuzzer name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE helicam_fuzz_targets)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    helicam_warnings(${name})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  endfunction()
  helicam_fuzzer(fuzz_job_file job_file_fuzzer.cpp)
  helicam_fuzzer(fuzz_machine_file machine_file_fuzzer.cpp)
  helicam_fuzzer(fuzz_toolpath_file toolpath_file_fuzzer.cpp)
endif()
