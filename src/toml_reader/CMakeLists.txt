# Internal library: located, typed reading of TOML tables for the job and machine file readers. Not a module
# of its own: no public headers; job and post link it PRIVATE.
add_library(helicam_toml_reader STATIC table_reader.cpp)
target_include_directories(helicam_toml_reader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(helicam_toml_reader PUBLIC helicam::core tomlplusplus::tomlplusplus PRIVATE fmt::fmt)
helicam_warnings(helicam_toml_reader)
