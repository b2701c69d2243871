# Google Benchmark programs. Run: build/bench/helicam_bench (see bench/README.md).
find_package(benchmark REQUIRED)
add_executable(helicam_bench toolpath_bench.cpp)
target_link_libraries(helicam_bench PRIVATE helicam::collision helicam::toolpath helicam::mesh helicam::post
                                            helicam::verify benchmark::benchmark)
target_compile_definitions(helicam_bench PRIVATE HELICAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
helicam_warnings(helicam_bench)
