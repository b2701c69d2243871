#pragma once
/// \file STEP files of part solids: AP214, millimetres, one named product per file, written atomically.

#include <filesystem>
#include <string>

#include "helicam/cad/part_solid.hpp"

namespace helicam::cad {

/// Writes the solid as a STEP AP214 file in millimetres whose product is called `name`. The file appears
/// complete or not at all (core::AtomicFile). Throws core::IoError naming the path when the directory is
/// missing or not writable or the translator fails; core::InvalidInput for an empty name.
void write_step(const PartSolid& solid, const std::filesystem::path& path, const std::string& name);

/// What a STEP file holds, as OCCT's reader sees it.
struct StepContents {
  std::string product_name;  ///< name of the first PRODUCT entity; empty when there is none
  int solids = 0;            ///< solids among the transferred shapes
  SolidReport report;        ///< checks and properties of the first solid (max_fit_error_mm = 0)
};

/// Reads a STEP file with OCCT's reader and measures its first solid like build_part_solid does.
/// Throws core::IoError naming the path when the file cannot be read or holds no solid.
StepContents read_step(const std::filesystem::path& path, const SolidOptions& options = {});

}  // namespace helicam::cad
