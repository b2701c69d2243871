# Module post: canonical moves, machine files, kinematics, machine programs, G-code dialects.
helicam_module(post
  SOURCES moves.cpp machine.cpp kinematics.cpp program.cpp gcode.cpp
  PUBLIC_DEPS helicam::toolpath helicam::core
  PRIVATE_DEPS helicam_toml_reader fmt::fmt)
