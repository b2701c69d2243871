# helicam_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per module: target helicam_<name>, alias helicam::<name>, public headers under
# include/helicam/<name>/. Warnings are on for every module; third-party headers are SYSTEM.
function(helicam_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  if(HELICAM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(helicam_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(helicam_${name} STATIC ${M_SOURCES})
  add_library(helicam::${name} ALIAS helicam_${name})
  target_include_directories(helicam_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(helicam_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  helicam_warnings(helicam_${name})
endfunction()
