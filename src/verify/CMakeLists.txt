# Module verify: material-removal simulation on a height field and deviation from the exact surfaces.
helicam_module(verify
  SOURCES simulation.cpp grid_symmetry.cpp positions.cpp program_cut.cpp band.cpp
  PUBLIC_DEPS helicam::surface helicam::toolpath helicam::post
  PRIVATE_DEPS fmt::fmt)
