# HELICAM_SANITIZE=ON builds everything (libraries, programs, tests) with AddressSanitizer and
# UndefinedBehaviorSanitizer; the first undefined behaviour aborts the program, so a test that triggers one fails.
# Use its own build folder: scripts/test-sanitize.sh builds build-asan.
option(HELICAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(HELICAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# HELICAM_FUZZ=ON (clang only) adds the libFuzzer targets of tests/fuzz/ and instruments every library for them
# with coverage, AddressSanitizer and UndefinedBehaviorSanitizer. Use its own build folder: scripts/fuzz.sh
# builds build-fuzz.
option(HELICAM_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(HELICAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HELICAM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
