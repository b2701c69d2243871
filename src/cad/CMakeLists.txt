# Module cad: OpenCASCADE B-rep solids and STEP export (OCCT kept inside).
find_package(OpenCASCADE REQUIRED)  # no version: the config demands an exact match

helicam_module(cad
  SOURCES part_solid.cpp measure.cpp step_file.cpp carrier.cpp
  PUBLIC_DEPS helicam::surface helicam::mesh
  PRIVATE_DEPS fmt::fmt
    TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKShHealing TKPrim TKBO TKBool TKMesh
    TKXSBase TKSTEPBase TKSTEPAttr TKSTEP209 TKSTEP)
target_include_directories(helicam_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
