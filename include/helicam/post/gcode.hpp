#pragma once
/// \file G-code text from a machine program in the machine's dialect. Degrees appear only here. The
/// caller writes the text with core::write_file_atomically.

#include <cstddef>
#include <string>
#include <vector>

#include "helicam/post/machine.hpp"
#include "helicam/post/program.hpp"

namespace helicam::post {

/// What the header comment states.
struct ProgramHeader {
  std::string program = "helicam";  ///< program name (Klartext BEGIN PGM, Fanuc O-number comment)
  std::string job;
  std::string part;
  std::string tool;
  std::string tolerances;           ///< free text, e.g. "tip 0.001 mm, axis 0.0001 rad"
  std::string version;              ///< helicam version
};

struct Gcode {
  std::string text;
  std::vector<std::size_t> motion_items;  ///< program item index of every emitted motion line, in order
};

struct GcodeOptions {
  /// Most bytes of the text, >= 1: emission stops with core::InvalidInput (key "max_gcode_bytes") before the
  /// text grows past it.
  std::size_t max_bytes = 256'000'000;
};

/// The program text. Throws core::InvalidInput when it would exceed options.max_bytes.
Gcode emit_gcode(const MachineProgram& program, const Machine& machine, const ProgramHeader& header = {},
                 const GcodeOptions& options = {});

}  // namespace helicam::post
